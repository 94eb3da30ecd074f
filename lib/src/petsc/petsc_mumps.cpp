// petsc-mumps: distributed direct solution by MUMPS (through PETSc's PCLU).
//
// What is factorised, and why: the LU of the PINNED A (row k replaced by the
// identity row, k the largest |a_kk|), not a Cholesky of A^T A. A^T A squares
// the condition number (1e10 on the thesis's case) and is denser; the pinned
// A is non-singular whenever y_k != 0 (y the left null vector), and one
// factorisation serves both solves the least-squares problem needs:
//   - y, by a transpose solve with the same factors (MUMPS ICNTL(9)): with
//     A_p^T z = c, c_j = -a_kj (j != k), c_k = 0, the vector y = z with y_k
//     replaced by 1 satisfies A^T y = 0 (equation j != k is row j of the
//     transposed system; equation k follows from the others, since the
//     columns of A^T y sum to (A 1).y = 0);
//   - q, from A_p q = b'_p (b' = b projected onto range(A), b'_k = 0):
//     rows i != k are those of A q = b', row k is implied by them through y.
// Iterative refinement (detail::refine) on A q = b' follows, as for cholmod.
// MUMPS's own pivoting copes with the band rows' zero diagonals.
#include "petsc_solver.hpp"

namespace sphv::petsc {
namespace {

/// MUMPS's INFOG(22): memory effectively used by the factorisation, summed
/// over the ranks, in megabytes.
constexpr PetscInt kInfogTotalMegabytes = 22;
constexpr PetscInt kInfogStatus = 1;

class PetscMumps final : public PetscSolver {
 public:
  std::string_view name() const override { return "petsc-mumps"; }
  ConvergenceMeasure measure() const override { return ConvergenceMeasure::ProjectedSystem; }

 protected:
  void do_compute(const SparseMatrixR& A, SolverReport& r) override {
    if (!begin_compute(r)) return;
    range_ = row_range(static_cast<PetscInt>(unknowns()));
    whole_diagonal().cwiseAbs().maxCoeff(&pin_);
    Ap_ = make_matrix(local_rows(A, range_, {}, static_cast<PetscInt>(pin_), false, first_row()));
    ksp_ = make_ksp(Ap_, KSPPREONLY, [](PC pc) {
      SPHV_PETSC(PCSetType(pc, PCLU));
      SPHV_PETSC(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
    }, 1);
    PC pc = nullptr;
    Mat F = nullptr;
    SPHV_PETSC(KSPGetPC(ksp_, &pc));
    SPHV_PETSC(PCFactorGetMatrix(pc, &F));
    MatFactorError err = MAT_FACTOR_NOERROR;
    SPHV_PETSC(MatFactorGetError(F, &err));
    PetscInt status = 0, megabytes = 0;
    SPHV_PETSC(MatMumpsGetInfog(F, kInfogStatus, &status));
    SPHV_PETSC(MatMumpsGetInfog(F, kInfogTotalMegabytes, &megabytes));
    if (err != MAT_FACTOR_NOERROR || status < 0) {
      r.status = SolverStatus::NumericalIssue;
      r.message = "MUMPS could not factorise the pinned A (INFOG(1) = " + std::to_string(status) +
                  "; is A's rank below N-1, or y_k = 0 at the pinned row " + std::to_string(pin_) + "?)";
      return;
    }
    y_ = left_null_by_transpose(A);
    r.memory_bytes = static_cast<std::size_t>(megabytes) * 1000000u + static_cast<std::size_t>(matrix_bytes(Ap_));
    r.memory_method = "MUMPS INFOG(22) (factorisation, all ranks) + the pinned matrix (MatGetInfo)";
  }

  Eigen::VectorXd left_null(const SparseMatrixR&) override { return y_; }

  Outcome do_solve(const Eigen::VectorXd& b, Eigen::VectorXd& q, SolverReport& rep) override {
    detail::Refinement how;
    how.correction = [&](const Eigen::VectorXd& res) {
      Eigen::VectorXd rhs = res;
      rhs[pin_] = 0.0;  // the pinned row (file comment)
      OwnedVec rv = to_petsc(rhs, range_);
      OwnedVec dq = to_petsc(Eigen::VectorXd::Zero(rhs.size()), range_);
      const KspOutcome k = run_ksp(ksp_, rv, dq, 1.0);
      if (k.reason < 0) throw Error("MUMPS solve: PETSc KSP " + reason_name(k.reason));
      return gather(dq);
    };
    how.record = [&](const Eigen::VectorXd& x) { return record(x, rep); };
    how.tolerance = options().tolerance;
    const detail::RefinementResult res =
        detail::refine([this](const Eigen::VectorXd& x) { return product(x); }, b, q, how);
    Outcome out;
    out.iterations = res.steps;
    out.backend_reason = "MUMPS INFOG(1) = 0";
    if (!res.converged) {
      out.status = SolverStatus::NotConverged;
      out.message = "MUMPS: backward error " + detail::sci(res.last_measure) + " after " +
                    std::to_string(res.steps) + " refinement steps (last step |dq|/|q| = " +
                    detail::sci(res.last_step) + ")";
    }
    const std::string unused = unused_options_note();
    if (!unused.empty()) out.message += (out.message.empty() ? "" : "; ") + unused;
    return out;
  }

 private:
  Eigen::VectorXd left_null_by_transpose(const SparseMatrixR& A) {
    Eigen::VectorXd c = minus_row(A, first_row(), pin_, 1.0);  // -(row k of A)^T, c_k = 0
    c[pin_] = 0.0;
    OwnedVec cv = to_petsc(c, range_);
    OwnedVec z = to_petsc(Eigen::VectorXd::Zero(unknowns()), range_);
    {
      OptionsDb::Active active(*options_db_);
      try {
        SPHV_PETSC(KSPSolveTranspose(ksp_, cv, z));
      } catch (const Error&) {
        objects_undefined();  // petsc_util.hpp: never destroy what a failed solve left
        throw;
      }
    }
    Eigen::VectorXd y = gather(z);
    y[pin_] = 1.0;
    if (!y.allFinite()) throw Error("petsc-mumps: the left null vector is not finite");
    return y;
  }

  Eigen::Index pin_ = 0;
  Eigen::VectorXd y_;
  OwnedMat Ap_;
  OwnedKsp ksp_;
};

}  // namespace

std::unique_ptr<Solver> make_mumps() { return std::make_unique<PetscMumps>(); }

}  // namespace sphv::petsc
