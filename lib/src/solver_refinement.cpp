// Iterative refinement shared by the direct solvers (solver_impl.hpp):
// cholmod (Cholesky of the pinned normal equations), spqr (QR of A) and
// petsc-mumps (LU of the pinned A) differ only in how one correction is
// computed from a residual.
#include <cmath>

#include "solver_impl.hpp"

namespace sphv::detail {

namespace {

/// A step that does not at least halve the previous one has reached the
/// rounding floor: refinement is no longer contracting.
constexpr double kContraction = 0.5;

}  // namespace

RefinementResult refine(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& times_A,
                        const Eigen::VectorXd& b, Eigen::VectorXd& q, const Refinement& how) {
  RefinementResult res;
  double previous_step = -1.0;
  for (int step = 0; step <= how.max_steps; ++step) {
    const Eigen::VectorXd dq = how.correction(b - times_A(q));
    q += dq;
    res.steps = step;
    const double qn = norm_without_mean(q);
    const double dn = norm_without_mean(dq);
    res.last_step = qn > 0.0 ? dn / qn : dn;
    res.last_measure = how.record(q);
    const bool settled = res.last_step <= kSettledStep ||
                         (previous_step >= 0.0 && dn > kContraction * previous_step);
    if (res.last_measure <= how.tolerance && settled) {
      res.converged = true;
      return res;
    }
    previous_step = dn;
  }
  return res;
}

}  // namespace sphv::detail
