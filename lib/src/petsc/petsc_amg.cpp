// petsc-gmres-hypre, petsc-gmres-gamg, petsc-cg-hypre: Krylov methods with
// algebraic multigrid, the solvers that scale (docs/method.md §8).
//
// The null space, as docs/method.md §8 found by trying: with MatSetNullSpace (and
// even MatSetTransposeNullSpace) GMRES + BoomerAMG reported CONVERGED_RTOL
// while q was off by 1e-2. What works, and what sphv does:
//   1. b is made consistent: b' = b - y (y.b)/(y.y) with A^T y = 0 (the base
//      class; y computed here, below, with the same Krylov + AMG);
//   2. one unknown k (the largest |a_kk|) is pinned: row k becomes the
//      identity row and b'_k = 0. The system is then non-singular, and its
//      solution solves A q = b' on every row (row k is implied by the others
//      through y, if y_k != 0; the Perron vector of an irreducible M-matrix
//      is positive);
//   3. FGMRES (right preconditioning: its residual is the true one) or CG.
// Every row is multiplied by the sign of its diagonal first (S = D A,
// D = diag(sign a_ii)): the projection's Brookshaw rows have a negative
// diagonal, and AMG wants M-matrix rows (positive diagonal, non-positive
// off-diagonals). Row scaling changes neither the solution nor, in the
// 2-norm, the residual. y is computed from S^T z = 0 (z_k = 1 pinned the
// same way), y = D z.
//
// petsc-cg-hypre needs a symmetric A with diagonals of one sign (then -A or
// A is positive semidefinite and y = 1): it refuses any other matrix, as cg
// does, and pins symmetrically (row and column k; column k may go because
// q_k = 0).
//
// On the thesis's band rows (a third with a zero diagonal) BoomerAMG returns
// NaN at setup and GAMG breaks down: the status is then numerical-issue with
// PETSc's KSPConvergedReason in backend_reason, never success.
#include <cmath>

#include "petsc_solver.hpp"

namespace sphv::petsc {
namespace {

/// Backward error of the left null vector's pinned solve (make_aux_ksp):
/// its error becomes an inconsistency of b', which the main solve's backward
/// error then shows (the report never hides it). Until 0.2.0 this was a
/// relative residual of 1e-14, which BoomerAMG + FGMRES cannot reach at
/// N = 10^6 (|S^T| |z| >> 1: the round-off floor): the setup never ended.
constexpr double kNullVectorBackwardError = 1e-15;

enum class Method { FgmresHypre, FgmresGamg, CgHypre };

void set_amg(PC pc, Method m) {
  if (m == Method::FgmresGamg) {
    SPHV_PETSC(PCSetType(pc, PCGAMG));
  } else {
    SPHV_PETSC(PCSetType(pc, PCHYPRE));
    SPHV_PETSC(PCHYPRESetType(pc, "boomeramg"));
  }
}

class PetscAmg final : public PetscSolver {
 public:
  PetscAmg(std::string_view name, Method m) : name_(name), method_(m) {}
  std::string_view name() const override { return name_; }
  ConvergenceMeasure measure() const override { return ConvergenceMeasure::ProjectedSystem; }

 protected:
  void do_compute(const SparseMatrixR& A, SolverReport& r) override {
    if (!begin_compute(r)) return;
    range_ = row_range(static_cast<PetscInt>(A.rows()));
    if (!choose_signs(A, r)) return;
    A.diagonal().cwiseAbs().maxCoeff(&pin_);
    const bool cg = method_ == Method::CgHypre;
    const auto pc = [this](PC p) { set_amg(p, method_); };
    S_ = make_matrix(local_rows(A, range_, sign_, static_cast<PetscInt>(pin_), cg));
    if (cg) SPHV_PETSC(MatSetOption(S_, MAT_SYMMETRIC, PETSC_TRUE));
    const int cap = options().max_iterations > 0 ? options().max_iterations : kAmgDefaultIterations;
    ksp_ = make_ksp(S_, cg ? KSPCG : KSPFGMRES, pc, cap);
    if (cg) SPHV_PETSC(KSPSetNormType(ksp_, KSP_NORM_UNPRECONDITIONED));
    y_ = cg ? Eigen::VectorXd::Ones(A.rows()) : left_null_by_amg(A, r, cap);
    r.memory_bytes = static_cast<std::size_t>(matrix_bytes(S_));
    r.memory_method = "PETSc's local matrix storage (MatGetInfo) of the pinned system; hypre's and "
                      "GAMG's hierarchies are not counted (see peak_rss_growth_bytes)";
  }

  Eigen::VectorXd left_null(const SparseMatrixR&) override { return y_; }

  Outcome do_solve(const Eigen::VectorXd& b, Eigen::VectorXd& q, SolverReport& rep) override {
    Eigen::VectorXd c = sign_.empty() ? b : Eigen::VectorXd(b.cwiseProduct(signs()));
    c[pin_] = 0.0;
    OwnedVec rhs = to_petsc(c, range_);
    q.array() -= q[pin_];  // a guess consistent with the pinned row (the constant is free)
    return solve_with_restarts(ksp_, rhs, q, rep);
  }

 private:
  /// D = diag(sign a_ii) (FGMRES), or one global sign (CG: refuses otherwise).
  bool choose_signs(const SparseMatrixR& A, SolverReport& r) {
    const Eigen::VectorXd d = A.diagonal();
    sign_.assign(static_cast<std::size_t>(A.rows()), 1.0);
    if (method_ != Method::CgHypre) {
      for (Eigen::Index i = 0; i < d.size(); ++i) sign_[static_cast<std::size_t>(i)] = d[i] < 0.0 ? -1.0 : 1.0;
      return true;
    }
    const double asym = relative_asymmetry(A);
    const bool negative = (d.array() < 0.0).all(), positive = (d.array() > 0.0).all();
    if (asym > kSymmetryTolerance || !(negative || positive)) {
      r.status = SolverStatus::InvalidInput;
      r.message = std::string(name_) + " needs a symmetric matrix whose diagonal has one sign: " +
                  "max|a_ij - a_ji| / max|a_ij| = " + detail::sci(asym) +
                  (negative || positive ? "" : ", diagonal of both signs or zero") +
                  " (use petsc-gmres-hypre, petsc-mumps or cholmod)";
      return false;
    }
    if (negative) sign_.assign(sign_.size(), -1.0);
    return true;
  }

  Eigen::VectorXd signs() const { return Eigen::Map<const Eigen::VectorXd>(sign_.data(), sign_.size()); }

  /// y from S^T z = e_k (row k of S^T pinned), y = D z (file comment).
  Eigen::VectorXd left_null_by_amg(const SparseMatrixR& A, SolverReport& r, int cap) {
    OwnedMat S_full = make_matrix(local_rows(A, range_, sign_, -1, false));
    OwnedMat St;
    SPHV_PETSC(MatTranspose(S_full, MAT_INITIAL_MATRIX, St.out()));
    const PetscInt k = static_cast<PetscInt>(pin_);
    SPHV_PETSC(MatZeroRows(St, range_.owns(k) ? 1 : 0, &k, 1.0, nullptr, nullptr));
    OwnedKsp ksp = make_aux_ksp(St, KSPFGMRES, [this](PC p) { set_amg(p, method_); }, kNullVectorBackwardError,
                                 /*|e_k| =*/1.0, cap);
    Eigen::VectorXd e = Eigen::VectorXd::Zero(A.rows());
    e[pin_] = 1.0;
    OwnedVec rhs = to_petsc(e, range_);
    OwnedVec z = to_petsc(Eigen::VectorXd::Zero(A.rows()), range_);
    SPHV_PETSC(KSPSolve(ksp, rhs, z));
    KSPConvergedReason reason = KSP_CONVERGED_ITERATING;
    SPHV_PETSC(KSPGetConvergedReason(ksp, &reason));
    if (reason < 0) {
      r.backend_reason = reason_name(reason);
      const std::string why =
          reason == KSP_DIVERGED_ITS
              ? " (it did not reach its backward error " + detail::sci(kNullVectorBackwardError) + " in " +
                    std::to_string(cap) + " iterations: BoomerAMG converges far worse on A^T than on A)"
              : " (AMG needs M-matrix-like rows; the thesis's band rows have zero diagonals)";
      throw Error(std::string(name_) + ": the left null vector's solve (A^T y = 0, same Krylov + AMG) " +
                  "failed: PETSc KSP " + r.backend_reason + why);
    }
    Eigen::VectorXd y = gather(z).cwiseProduct(signs());
    if (!y.allFinite()) throw Error(std::string(name_) + ": the left null vector is not finite");
    return y;
  }

  std::string_view name_;
  Method method_;
  std::vector<double> sign_;
  Eigen::Index pin_ = 0;
  Eigen::VectorXd y_;
  OwnedMat S_;
  OwnedKsp ksp_;
};

}  // namespace

std::unique_ptr<Solver> make_gmres_hypre() { return std::make_unique<PetscAmg>("petsc-gmres-hypre", Method::FgmresHypre); }
std::unique_ptr<Solver> make_gmres_gamg() { return std::make_unique<PetscAmg>("petsc-gmres-gamg", Method::FgmresGamg); }
std::unique_ptr<Solver> make_cg_hypre() { return std::make_unique<PetscAmg>("petsc-cg-hypre", Method::CgHypre); }

}  // namespace sphv::petsc
