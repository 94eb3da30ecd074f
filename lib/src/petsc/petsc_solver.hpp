#pragma once
// What the petsc-* solvers share (internal): PETSc start-up, the user's
// options database, a KSP whose convergence test is sphv's backward error
// (solvers.hpp), and the solve-verify-restart loop.
//
// Why sphv's own test: PETSc's default test compares the (often
// preconditioned) residual with |b|; docs/method.md §8 records GMRES +
// BoomerAMG reporting CONVERGED_RTOL while q was off by 1e-2. Here the KSP
// stops on the unpreconditioned residual against the backward error's
// denominator (|A| |q| + |b'|, or |A|^2 |q| + |A^T b| for LSQR), and the
// base class then re-measures the true backward error of the gathered q;
// when that misses, the KSP restarts from q with a proportionally tighter
// target, at most kMaxRestarts times. PETSc's -ksp_rtol / -ksp_atol are not
// used (set to 0); -ksp_max_it, -ksp_type, -pc_* ... from the options string
// apply as usual.
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "../solver_impl.hpp"
#include "petsc_util.hpp"

namespace sphv::petsc {

/// Restarts of the KSP from its last iterate when the true backward error
/// misses the tolerance the KSP's own test saw met.
inline constexpr int kMaxRestarts = 4;
/// A restart aims this factor below what the true backward error missed by,
/// so that one restart usually suffices.
inline constexpr double kRestartMargin = 2.0;
/// Default iteration cap of the AMG-preconditioned Krylov solvers (they need
/// 5-40 iterations where AMG works, docs/method.md §8; more means it does not).
inline constexpr int kAmgDefaultIterations = 1000;

/// sphv's KSP convergence test (the file comment); ctx is the solver's TestContext.
PetscErrorCode backward_error_test(KSP ksp, PetscInt it, PetscReal rnorm, KSPConvergedReason* reason,
                                   void* ctx);
PetscErrorCode aux_backward_error_test(KSP ksp, PetscInt it, PetscReal rnorm, KSPConvergedReason* reason,
                                       void* ctx);

class PetscSolver : public Solver {
 public:
  bool accepts_row_blocks() const override { return true; }
  bool calls_blas() const override { return true; }  // MUMPS, hypre and PETSc's dense kernels

 protected:
  /// PETSc up, the options string parsed; false (and r set to InvalidInput)
  /// when PETSc cannot parse the options.
  bool begin_compute(SolverReport& r);
  /// The solver's main KSP on `op`: sphv's convergence test, the user's
  /// options applied (KSPSetFromOptions), set up (the preconditioner is built
  /// here; a failure shows in the first solve's reason).
  OwnedKsp make_ksp(Mat op, KSPType type, const std::function<void(PC)>& set_pc, int max_iterations);
  /// An auxiliary KSP (the left null vector) around `shared`, a preconditioner
  /// already set up for `op` (used, not copied: the main KSP's own for GAMG, a
  /// GAMG hierarchy built for it under BoomerAMG), with
  /// right preconditioning, so that its residual is the true one. Options
  /// prefix "sphv_aux_", so that the user's options (meant for the main KSP)
  /// do not apply to it. It stops at a normwise backward error, |op x - rhs|
  /// <= tol (|op| |x| + |rhs|) with |op| = matrix_norm(): a relative residual
  /// alone cannot be met once |op| |x| is large (round-off floor), and then
  /// never stops. Solve with KSPSolve or KSPSolveTranspose.
  OwnedKsp make_aux_ksp(Mat op, KSPType type, PC shared, double tol, double rhs_norm, int max_iterations);

  /// The backward-error test's numerator for a KSP's reported residual norm
  /// (identity; LSQR replaces it by its |A^T r| estimate).
  virtual double test_numerator(KSP ksp, double rnorm) const;

  struct KspOutcome {
    KSPConvergedReason reason = KSP_CONVERGED_ITERATING;
    int iterations = 0;
  };
  /// KSPSolve with the user's options active; `target` scales the tolerance.
  KspOutcome run_ksp(KSP ksp, Vec rhs, Vec x, double target);

  /// The solve-verify-restart loop of the file comment: `solve_once(target,
  /// q)` runs the KSP from q and returns its outcome with q updated.
  Outcome solve_with_restarts(Eigen::VectorXd& q, SolverReport& rep,
                              const std::function<KspOutcome(double, Eigen::VectorXd&)>& solve_once);
  /// The same loop around run_ksp(ksp, rhs, ...) from q, on the rows of range_.
  Outcome solve_with_restarts(KSP ksp, Vec rhs, Eigen::VectorXd& q, SolverReport& rep);

  /// The note for unused options, "" when all were read.
  std::string unused_options_note() const;

  RowRange range_;
  std::unique_ptr<OptionsDb> options_db_;

 private:
  friend PetscErrorCode backward_error_test(KSP, PetscInt, PetscReal, KSPConvergedReason*, void*);
  struct TestContext {
    const PetscSolver* solver = nullptr;
    void* default_ctx = nullptr;
    double target = 1.0;  ///< tolerance multiplier (restarts tighten it)
    PetscInt n = 0;
  };
  std::vector<std::unique_ptr<TestContext>> contexts_;
  /// make_aux_ksp's test: PETSc's default (NaN, divergence) plus the backward error.
  struct AuxContext {
    void* default_ctx = nullptr;
    double tol = 0.0, op_norm = 0.0, rhs_norm = 0.0;
  };
  std::vector<std::unique_ptr<AuxContext>> aux_contexts_;
  friend PetscErrorCode aux_backward_error_test(KSP, PetscInt, PetscReal, KSPConvergedReason*, void*);
  TestContext* current_ = nullptr;

 public:
  ~PetscSolver() override;
};

}  // namespace sphv::petsc
