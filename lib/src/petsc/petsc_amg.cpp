// petsc-gmres-hypre, petsc-gmres-gamg, petsc-cg-hypre: Krylov methods with
// algebraic multigrid, the solvers that scale (docs/method.md §8).
//
// The null space, as docs/method.md §8 found by trying: with MatSetNullSpace (and
// even MatSetTransposeNullSpace) GMRES + BoomerAMG reported CONVERGED_RTOL
// while q was off by 1e-2. What works, and what sphv does:
//   1. b is made consistent: b' = b - y (y.b)/(y.y) with A^T y = 0 (the base
//      class; y computed here, below);
//   2. one unknown k (the largest |a_kk|) is pinned: row k becomes the
//      identity row and b'_k = 0. The system is then non-singular, and its
//      solution solves A q = b' on every row (row k is implied by the others
//      through y, if y_k != 0; the Perron vector of an irreducible M-matrix
//      is positive);
//   3. FGMRES (right preconditioning: its residual is the true one) or CG.
// y comes from an AMG hierarchy of S' (the pinned S) applied transposed:
// S'^T u = -(row k of S)^T has u_k = 0 (sum the equations: the rows of S sum
// to zero), and so S^T (u + e_k) = 0. M^-1 S' and its transpose S'^T M^-T
// have the same spectrum, so this solve converges as the main one does. It
// is FGMRES on shells of S'^T and M^-T (petsc_transposed.hpp), not
// KSPSolveTranspose with GMRES, which applied the hierarchy twice per
// iteration (2D 99 856 on 2 ranks: 67 applications for the two solves'
// 20 + 23 iterations, 43 now). petsc-gmres-gamg uses its own hierarchy;
// BoomerAMG's transposed cycle breaks down at once (DIVERGED_BREAKDOWN:
// hypre's SolveT supports few smoothers), so petsc-gmres-hypre builds a
// GAMG hierarchy of S' for y alone. An AMG hierarchy of S^T itself (0.2.0's
// way) converged far worse: 1000 FGMRES iterations without reaching 1e-15
// at N = 10^6 (README, "At scale").
// Every row is multiplied by the sign of its diagonal first (S = D A,
// D = diag(sign a_ii)): the projection's Brookshaw rows have a negative
// diagonal, and AMG wants M-matrix rows (positive diagonal, non-positive
// off-diagonals). Row scaling changes neither the solution nor, in the
// 2-norm, the residual. y = D z with S^T z = 0, z_k = 1.
//
// petsc-cg-hypre needs a symmetric A with diagonals of one sign (then -A or
// A is positive semidefinite and y = 1): it refuses any other matrix, as cg
// does, and pins symmetrically (row and column k; column k may go because
// q_k = 0).
//
// On the thesis's band rows (a third with a zero diagonal) BoomerAMG returns
// NaN at setup and GAMG breaks down: the status is then numerical-issue with
// PETSc's KSPConvergedReason in backend_reason, never success.
#include <algorithm>
#include <cmath>

#include "petsc_solver.hpp"
#include "petsc_transposed.hpp"

namespace sphv::petsc {
namespace {

/// Backward error of the left null vector's solve (make_aux_ksp): a tenth
/// of the main solve's tolerance, and never below 1e-15.
/// Why it may be that loose: y's error becomes an inconsistency of b', a
/// floor under the main residual |A q - b'|. Both y's error (relative to
/// |y|, from its backward error) and the main measure's denominator
/// |A| |q| + |b'| (relative to |b'|) grow with cond(A), so a backward error
/// of y below the main tolerance keeps the floor below the main target; the
/// tenth is a margin. Should it not, the main solve cannot converge and says
/// so (the report never hides it), and the direct check measures q. At
/// 2D 99 856 (mirror, 0.1 jitter) y took 28 iterations at 1e-15 and 23 at
/// 1e-13, and q stayed 4.4e-10 from cholmod's.
/// The floor: 0.2.0's relative residual of 1e-14 could not be reached by
/// BoomerAMG + FGMRES at N = 10^6 (|S^T| |z| >> 1: the round-off floor) and
/// the setup never ended; 1e-15 as a backward error is reached at 10^7.
constexpr double kNullVectorToleranceFraction = 0.1;
constexpr double kNullVectorFloor = 1e-15;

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
    range_ = row_range(static_cast<PetscInt>(unknowns()));
    const Eigen::VectorXd d = whole_diagonal();
    if (!choose_signs(A, d, r)) return;
    d.cwiseAbs().maxCoeff(&pin_);
    const bool cg = method_ == Method::CgHypre;
    const auto pc = [this](PC p) { set_amg(p, method_); };
    S_ = make_matrix(local_rows(A, range_, sign_, static_cast<PetscInt>(pin_), cg, first_row()));
    if (cg) SPHV_PETSC(MatSetOption(S_, MAT_SYMMETRIC, PETSC_TRUE));
    const int cap = options().max_iterations > 0 ? options().max_iterations : kAmgDefaultIterations;
    ksp_ = make_ksp(S_, cg ? KSPCG : KSPFGMRES, pc, cap);
    if (cg) SPHV_PETSC(KSPSetNormType(ksp_, KSP_NORM_UNPRECONDITIONED));
    y_ = cg ? Eigen::VectorXd::Ones(unknowns()) : left_null_by_amg(A, r, cap);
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
  bool choose_signs(const SparseMatrixR& A, const Eigen::VectorXd& d, SolverReport& r) {
    sign_.assign(static_cast<std::size_t>(d.size()), 1.0);
    if (method_ != Method::CgHypre) {
      for (Eigen::Index i = 0; i < d.size(); ++i) sign_[static_cast<std::size_t>(i)] = d[i] < 0.0 ? -1.0 : 1.0;
      return true;
    }
    const double asym = relative_asymmetry(A, first_row());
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

  /// y = D z, S^T z = 0, z_k = 1, by GAMG on S' transposed (file comment).
  Eigen::VectorXd left_null_by_amg(const SparseMatrixR& A, SolverReport& r, int cap) {
    const Eigen::Index k = pin_;
    const Eigen::VectorXd g = minus_row(A, first_row(), k, sign_[static_cast<std::size_t>(k)]);  // -(row k of S)^T
    OwnedPc own;
    PC pc = nullptr;
    if (method_ == Method::FgmresGamg) {
      SPHV_PETSC(KSPGetPC(ksp_, &pc));
    } else {
      SPHV_PETSC(PCCreate(PETSC_COMM_WORLD, own.out()));
      SPHV_PETSC(PCSetType(own, PCGAMG));
      SPHV_PETSC(PCSetOperators(own, S_, S_));
      SPHV_PETSC(PCSetUp(own));
      pc = own;
    }
    const double tol = std::max(kNullVectorFloor, kNullVectorToleranceFraction * options().tolerance);
    OwnedMat St = transposed_operator(S_);
    OwnedPc Mt = transposed_preconditioner(pc);
    OwnedKsp ksp = make_aux_ksp(St, KSPFGMRES, Mt, tol, g.norm(), cap);
    OwnedVec rhs = to_petsc(g, range_);
    OwnedVec u = to_petsc(Eigen::VectorXd::Zero(unknowns()), range_);
    try {
      SPHV_PETSC(KSPSolve(ksp, rhs, u));
    } catch (const Error& e) {
      objects_undefined();
      throw Error(std::string(name_) + ": the left null vector's solve (A^T y = 0, GAMG transposed) " +
                  "failed: " + e.what() + " (the transposed solve applies the preconditioner's " +
                  "smoothers transposed; -mg_levels_* options must allow that)");
    }
    KSPConvergedReason reason = KSP_CONVERGED_ITERATING;
    SPHV_PETSC(KSPGetConvergedReason(ksp, &reason));
    if (reason < 0) {
      r.backend_reason = reason_name(reason);
      const std::string why =
          reason == KSP_DIVERGED_ITS
              ? " (it did not reach its backward error " + detail::sci(tol) + " in " +
                    std::to_string(cap) + " iterations)"
              : " (AMG needs M-matrix-like rows; the thesis's band rows have zero diagonals)";
      throw Error(std::string(name_) + ": the left null vector's solve (A^T y = 0, GAMG " +
                  "transposed) failed: PETSc KSP " + r.backend_reason + why);
    }
    Eigen::VectorXd z = gather(u);
    z[k] = 1.0;  // u_k is zero up to round-off
    Eigen::VectorXd y = z.cwiseProduct(signs());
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
