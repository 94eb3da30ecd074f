// petsc-lsqr: least squares by PETSc's KSPLSQR (Paige & Saunders 1982) on A
// itself, unpreconditioned. Mathematically the iterates of CGNR (cgnr), with
// the better-conditioned bidiagonalisation recurrences; like cgnr it
// converges at the rate set by cond(A) (no preconditioner), so it is for
// comparison and for systems no other method handles, not for speed. It
// needs no null-space treatment: started from q = 0 its iterates stay in
// range(A^T), and it converges to the minimum-norm least-squares solution.
//
// Its stopping test is sphv's normal-equations backward error
// |A^T r| / (|A|^2 |q| + |A^T b|), with LSQR's own estimate of |A^T r|
// (KSPLSQRGetNorms); the base class re-measures it on the gathered q.
#include "petsc_solver.hpp"

namespace sphv::petsc {
namespace {

class PetscLsqr final : public PetscSolver {
 public:
  std::string_view name() const override { return "petsc-lsqr"; }
  ConvergenceMeasure measure() const override { return ConvergenceMeasure::NormalEquations; }

 protected:
  void do_compute(const SparseMatrixR& A, SolverReport& r) override {
    if (!begin_compute(r)) return;
    range_ = row_range(static_cast<PetscInt>(unknowns()));
    A_petsc_ = make_matrix(local_rows(A, range_, {}, -1, false, first_row()));
    const int cap = detail::default_iterations(*this, unknowns(), detail::kCgnrIterationsPerUnknown);
    ksp_ = make_ksp(A_petsc_, KSPLSQR, [](PC pc) { SPHV_PETSC(PCSetType(pc, PCNONE)); }, cap);
    r.memory_bytes = static_cast<std::size_t>(matrix_bytes(A_petsc_));
    r.memory_method = "PETSc's local copy of A (MatGetInfo); LSQR's work vectors not counted";
  }

  double test_numerator(KSP ksp, double rnorm) const override {
    PetscReal arnorm = 0.0, anorm = 0.0;
    if (KSPLSQRGetNorms(ksp, &arnorm, &anorm) != 0) return rnorm;
    return arnorm;
  }

  Outcome do_solve(const Eigen::VectorXd& b, Eigen::VectorXd& q, SolverReport& rep) override {
    OwnedVec rhs = to_petsc(b, range_);
    return solve_with_restarts(ksp_, rhs, q, rep);
  }

 private:
  OwnedMat A_petsc_;
  OwnedKsp ksp_;
};

}  // namespace

std::unique_ptr<Solver> make_lsqr() { return std::make_unique<PetscLsqr>(); }

}  // namespace sphv::petsc
