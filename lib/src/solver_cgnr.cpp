// cgnr: conjugate gradients on the normal equations A^T A q = A^T b, the
// thesis's solver (docs/method.md §4), in the CGLS arrangement (A^T A is never
// formed; the residual r = b - A q is updated, which is numerically better
// than CG on an assembled A^T A). Unpreconditioned, as in the thesis.
//
// Its stopping rule bounds the backward error of the normal equations
// (solvers.hpp), NOT the error of q: the error can be up to cond(A)^2 times
// the backward error, and it is concentrated in q's near-null modes, which
// CG resolves last (solver_description("cgnr") gives the thesis's numbers).
// Starting from q = 0 keeps every iterate in range(A^T), the orthogonal
// complement of null(A) = span{1}: in exact arithmetic q has zero mean over
// ALL particles (the minimum-norm solution); rounding adds a small constant,
// and project() removes the fluid mean anyway (Eigen's
// LeastSquaresConjugateGradient, preconditioned, would not even be minimum-norm).
//
// A^T is stored as its own row-major matrix: Eigen computes A^T r from a
// row-major A as a serial scatter, and from a row-major A^T as a row-parallel
// gather (OpenMP). The two sum every entry of A^T r in the same order, from
// the same products, so the bits do not depend on the copy nor on the thread
// count; the copy costs A's memory once more.
#include <cmath>

#include "solver_impl.hpp"

namespace sphv {
namespace {

class Cgnr final : public Solver {
 public:
  std::string_view name() const override { return "cgnr"; }
  ConvergenceMeasure measure() const override { return ConvergenceMeasure::NormalEquations; }

 protected:
  void do_compute(const SparseMatrixR& A, SolverReport& r) override {
    At_ = A.transpose();
    r.memory_bytes = 4 * static_cast<std::size_t>(A.rows()) * sizeof(double) + detail::sparse_copy_bytes(At_);
    r.memory_method = "estimate: 4 work vectors of N doubles and the stored A^T (A^T A is not formed)";
  }

  Outcome do_solve(const Eigen::VectorXd& b, Eigen::VectorXd& q, SolverReport& rep) override {
    const SparseMatrixR& A = *A_;
    const int max_it = detail::default_iterations(*this, A.rows(), detail::kCgnrIterationsPerUnknown);
    const double tol = options().tolerance;
    const double b_norm = b.norm();
    Eigen::VectorXd r = b - A * q;  // q: zero or the caller's guess
    Eigen::VectorXd s = At_ * r;
    Eigen::VectorXd p = s;
    double gamma = s.squaredNorm();
    Outcome out;
    for (int k = 0; k < max_it; ++k) {
      const Eigen::VectorXd t = A * p;
      const double tt = t.squaredNorm();
      if (!(tt > 0.0)) {
        out.status = SolverStatus::NumericalIssue;
        out.message = "CGNR breakdown: A p = 0 at iteration " + std::to_string(k + 1);
        return out;
      }
      const double alpha = gamma / tt;
      q += alpha * p;
      r -= alpha * t;
      s = At_ * r;
      const double gamma_new = s.squaredNorm();
      out.iterations = k + 1;
      // Recurrence residuals (equal to the true ones in exact arithmetic; the
      // base class re-measures the returned q).
      rep.residual_history.push_back(r.norm() / b_norm);
      const double m = std::sqrt(gamma_new) / measure_denominator(detail::norm_without_mean(q));
      rep.measure_history.push_back(m);
      if (m <= tol) {
        // The recurrence residual drifts from the true one: confirm with
        // r = b - A q; if it misses, restart from the true residual
        // (residual replacement) and go on.
        r = b - A * q;
        s = At_ * r;
        if (measure_of(q) <= tol) return out;
        ++out.restarts;
        p = s;
        gamma = s.squaredNorm();
        continue;
      }
      if (!std::isfinite(m)) {
        out.status = SolverStatus::NumericalIssue;
        out.message = "CGNR produced a non-finite residual";
        return out;
      }
      p = s + (gamma_new / gamma) * p;
      gamma = gamma_new;
    }
    out.status = SolverStatus::NotConverged;
    out.message = "CGNR reached the iteration limit " + std::to_string(max_it) +
                  " with backward error " + detail::sci(rep.measure_history.back()) + " (" +
                  std::to_string(out.restarts) + " residual replacements)";
    return out;
  }

  SparseMatrixR At_;  ///< A^T, row-major (see the top of this file)
};

}  // namespace

std::unique_ptr<Solver> detail::make_cgnr() { return std::make_unique<Cgnr>(); }

}  // namespace sphv
