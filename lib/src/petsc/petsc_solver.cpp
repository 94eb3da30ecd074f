// What the petsc-* solvers share (petsc_solver.hpp).
#include "petsc_solver.hpp"

#include <cmath>

namespace sphv::petsc {

namespace {

/// PETSc's default test (with rtol = atol = 0 it only flags NaN and
/// divergence); then, past iteration 0, the 2-norm and sum of the current
/// iterate. Returns false when the caller has nothing more to test:
/// iteration 0 is the guess, which the base class has already tested
/// (solve_with_guess), and LSQR's norm estimates do not exist yet there.
PetscErrorCode iterate_norms(KSP ksp, PetscInt it, PetscReal rnorm, KSPConvergedReason* reason, void* default_ctx,
                             PetscReal* norm, PetscScalar* sum, bool* test) {
  *test = false;
  PetscCall(KSPConvergedDefault(ksp, it, rnorm, reason, default_ctx));
  if (*reason != KSP_CONVERGED_ITERATING || it == 0) return 0;
  Vec x = nullptr;
  PetscCall(KSPBuildSolution(ksp, nullptr, &x));
  PetscCall(VecSum(x, sum));
  PetscCall(VecNorm(x, NORM_2, norm));
  *test = true;
  return 0;
}

}  // namespace

PetscErrorCode backward_error_test(KSP ksp, PetscInt it, PetscReal rnorm, KSPConvergedReason* reason,
                                   void* p) {
  auto* c = static_cast<PetscSolver::TestContext*>(p);
  PetscScalar sum = 0.0;
  PetscReal norm = 0.0;
  bool test = false;
  PetscCall(iterate_norms(ksp, it, rnorm, reason, c->default_ctx, &norm, &sum, &test));
  if (!test) return 0;
  const double mean_free = std::sqrt(std::max(0.0, norm * norm - sum * sum / static_cast<double>(c->n)));
  const double num = c->solver->test_numerator(ksp, rnorm);
  if (num <= c->target * c->solver->options().tolerance * c->solver->measure_denominator(mean_free))
    *reason = KSP_CONVERGED_ATOL;
  return 0;
}

PetscErrorCode aux_backward_error_test(KSP ksp, PetscInt it, PetscReal rnorm, KSPConvergedReason* reason,
                                       void* p) {
  auto* c = static_cast<PetscSolver::AuxContext*>(p);
  PetscScalar sum = 0.0;
  PetscReal norm = 0.0;
  bool test = false;
  PetscCall(iterate_norms(ksp, it, rnorm, reason, c->default_ctx, &norm, &sum, &test));
  if (!test) return 0;
  if (rnorm <= c->tol * (c->op_norm * norm + c->rhs_norm)) *reason = KSP_CONVERGED_ATOL;
  return 0;
}

PetscSolver::~PetscSolver() {
  if (PetscFinalizeCalled) return;
  for (auto& c : contexts_)
    if (c->default_ctx) KSPConvergedDefaultDestroy(c->default_ctx);
  for (auto& c : aux_contexts_)
    if (c->default_ctx) KSPConvergedDefaultDestroy(c->default_ctx);
}

bool PetscSolver::begin_compute(SolverReport& r) {
  ensure_initialized();
  contexts_.clear();
  try {
    options_db_ = std::make_unique<OptionsDb>(options().petsc_options);
  } catch (const Error& e) {
    r.status = SolverStatus::InvalidInput;
    r.message = std::string("--petsc-options: ") + e.what();
    return false;
  }
  return true;
}

double PetscSolver::test_numerator(KSP, double rnorm) const { return rnorm; }

OwnedKsp PetscSolver::make_ksp(Mat op, KSPType type, const std::function<void(PC)>& set_pc,
                               int max_iterations) {
  OwnedKsp ksp;
  SPHV_PETSC(KSPCreate(PETSC_COMM_WORLD, ksp.out()));
  SPHV_PETSC(KSPSetOperators(ksp, op, op));
  SPHV_PETSC(KSPSetType(ksp, type));
  PC pc = nullptr;
  SPHV_PETSC(KSPGetPC(ksp, &pc));
  set_pc(pc);
  SPHV_PETSC(KSPSetTolerances(ksp, 0.0, 0.0, PETSC_DEFAULT, max_iterations));
  auto ctx = std::make_unique<TestContext>();
  ctx->solver = this;
  SPHV_PETSC(MatGetSize(op, &ctx->n, nullptr));
  SPHV_PETSC(KSPConvergedDefaultCreate(&ctx->default_ctx));
  SPHV_PETSC(KSPSetConvergenceTest(ksp, backward_error_test, ctx.get(), nullptr));
  current_ = ctx.get();
  contexts_.push_back(std::move(ctx));
  {
    OptionsDb::Active active(*options_db_);
    SPHV_PETSC(KSPSetFromOptions(ksp));
    SPHV_PETSC(KSPSetUp(ksp));
  }
  return ksp;
}

OwnedKsp PetscSolver::make_aux_ksp(Mat op, KSPType type, PC shared, double tol, double rhs_norm,
                                   int max_iterations) {
  OwnedKsp ksp;
  SPHV_PETSC(KSPCreate(PETSC_COMM_WORLD, ksp.out()));
  SPHV_PETSC(KSPSetOptionsPrefix(ksp, "sphv_aux_"));
  SPHV_PETSC(KSPSetPC(ksp, shared));
  SPHV_PETSC(KSPSetOperators(ksp, op, op));  // the PC's own: it is not rebuilt
  SPHV_PETSC(KSPSetType(ksp, type));
  SPHV_PETSC(KSPSetPCSide(ksp, PC_RIGHT));
  SPHV_PETSC(KSPSetTolerances(ksp, 0.0, 0.0, PETSC_DEFAULT, max_iterations));
  SPHV_PETSC(KSPSetNormType(ksp, KSP_NORM_UNPRECONDITIONED));
  auto ctx = std::make_unique<AuxContext>();
  ctx->tol = tol;
  ctx->op_norm = matrix_norm();
  ctx->rhs_norm = rhs_norm;
  SPHV_PETSC(KSPConvergedDefaultCreate(&ctx->default_ctx));
  SPHV_PETSC(KSPSetConvergenceTest(ksp, aux_backward_error_test, ctx.get(), nullptr));
  aux_contexts_.push_back(std::move(ctx));
  SPHV_PETSC(KSPSetUp(ksp));
  return ksp;
}

PetscSolver::KspOutcome PetscSolver::run_ksp(KSP ksp, Vec rhs, Vec x, double target) {
  current_->target = target;
  PetscBool nonzero = PETSC_FALSE;
  PetscReal norm = 0.0;
  SPHV_PETSC(VecNorm(x, NORM_2, &norm));
  nonzero = norm > 0.0 ? PETSC_TRUE : PETSC_FALSE;
  SPHV_PETSC(KSPSetInitialGuessNonzero(ksp, nonzero));
  {
    OptionsDb::Active active(*options_db_);
    try {
      SPHV_PETSC(KSPSolve(ksp, rhs, x));
    } catch (const Error&) {
      objects_undefined();
      throw;
    }
  }
  KspOutcome o;
  PetscInt its = 0;
  SPHV_PETSC(KSPGetConvergedReason(ksp, &o.reason));
  SPHV_PETSC(KSPGetIterationNumber(ksp, &its));
  o.iterations = static_cast<int>(its);
  return o;
}

Solver::Outcome PetscSolver::solve_with_restarts(KSP ksp, Vec rhs, Eigen::VectorXd& q, SolverReport& rep) {
  return solve_with_restarts(q, rep, [&](double target, Eigen::VectorXd& x) {
    OwnedVec xv = to_petsc(x, range_);
    const KspOutcome k = run_ksp(ksp, rhs, xv, target);
    x = gather(xv);
    return k;
  });
}

Solver::Outcome PetscSolver::solve_with_restarts(
    Eigen::VectorXd& q, SolverReport& rep,
    const std::function<KspOutcome(double, Eigen::VectorXd&)>& solve_once) {
  Outcome out;
  double target = 1.0;
  for (int restart = 0; restart <= kMaxRestarts; ++restart) {
    const KspOutcome k = solve_once(target, q);
    out.iterations += k.iterations;
    out.backend_reason = reason_name(k.reason);
    const double m = record(q, rep);
    if (k.reason < 0) {
      out.status = k.reason == KSP_DIVERGED_ITS ? SolverStatus::NotConverged : SolverStatus::NumericalIssue;
      out.message = std::string(name()) + ": PETSc KSP " + out.backend_reason + " after " +
                    std::to_string(out.iterations) + " iterations (backward error " + detail::sci(m) + ")";
      break;
    }
    if (m <= options().tolerance) break;
    // The KSP's residual met its target but the true backward error did not
    // (rounding in the recurrences, the pinned row): tighten and go on.
    target *= options().tolerance / m / kRestartMargin;
    out.restarts = restart + 1;
    if (restart == kMaxRestarts) {
      out.status = SolverStatus::NotConverged;
      out.message = std::string(name()) + ": backward error " + detail::sci(m) + " after " +
                    std::to_string(out.restarts) + " restarts (PETSc KSP " + out.backend_reason + ")";
    }
  }
  const std::string unused = unused_options_note();
  if (!unused.empty()) out.message += (out.message.empty() ? "" : "; ") + unused;
  return out;
}

std::string PetscSolver::unused_options_note() const {
  const std::string u = options_db_ ? options_db_->unused() : std::string();
  return u.empty() ? u : "PETSc options never used (misspelt, or not for this solver): " + u;
}

}  // namespace sphv::petsc
