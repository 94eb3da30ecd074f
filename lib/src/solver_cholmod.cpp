// cholmod: the normal equations A^T A q = A^T b by CHOLMOD's supernodal
// Cholesky factorisation, with the constant null space fixed by pinning.
//
// Why pinning is valid: the least-squares solutions are q* + c 1. Exactly one
// of them has q_k = 0. It satisfies every normal equation i != k with column
// k dropped, and the equation k holds automatically, because the normal
// equations sum to 1^T A^T (A q - b) = (A 1)^T (A q - b) = 0. So replacing
// row and column k of A^T A by the identity row (and (A^T b)_k by 0) gives a
// symmetric positive definite system whose solution is that least-squares
// solution. k is the unknown with the largest diagonal of A^T A.
//
// Forming A^T A squares the condition number, so a few steps of iterative
// refinement on the normal equations (reusing the factor, detail::refine)
// follow until the backward error meets the tolerance and the steps have
// settled; `iterations` counts those steps. A warm start refines from q0.
#include <Eigen/CholmodSupport>
#include <stdexcept>

#include "solver_impl.hpp"

namespace sphv {
namespace {

using ColMatrix = Eigen::SparseMatrix<double>;

class Factor : public Eigen::CholmodSupernodalLLT<ColMatrix, Eigen::Lower> {
 public:
  /// Entries of the numerical factor (supernodal: xsize values).
  std::size_t factor_values() const {
    return this->m_cholmodFactor != nullptr ? this->m_cholmodFactor->xsize : 0;
  }
};

class Cholmod final : public Solver {
 public:
  std::string_view name() const override { return "cholmod"; }
  bool calls_blas() const override { return true; }  // SuiteSparse's supernodal kernels
  ConvergenceMeasure measure() const override { return ConvergenceMeasure::NormalEquations; }

 protected:
  void do_compute(const SparseMatrixR& A, SolverReport& r) override {
    const ColMatrix Ac = A;
    ColMatrix M = Ac.transpose() * Ac;
    M.diagonal().maxCoeff(&pin_);
    const Eigen::Index k = pin_;
    M.prune([k](Eigen::Index row, Eigen::Index col, double) { return (row != k && col != k) || row == col; });
    M.coeffRef(k, k) = 1.0;
    M.makeCompressed();
    factor_ = std::make_unique<Factor>();
    factor_->compute(M);
    if (factor_->info() != Eigen::Success) {
      r.status = SolverStatus::NumericalIssue;
      r.message = "CHOLMOD could not factorise the pinned A^T A (not positive definite: is A's "
                  "rank below N-1?)";
      return;
    }
    r.memory_bytes = factor_->factor_values() * sizeof(double) + detail::sparse_copy_bytes(M);
    r.memory_method = "factor values (CHOLMOD xsize) + the pinned A^T A; CHOLMOD's own peak "
                      "counter (memory_usage) is " +
                      std::to_string(factor_->cholmod().memory_usage) + " bytes";
  }

  Outcome do_solve(const Eigen::VectorXd& b, Eigen::VectorXd& q, SolverReport& rep) override {
    const SparseMatrixR& A = *A_;
    detail::Refinement how;
    how.correction = [&](const Eigen::VectorXd& r) {
      Eigen::VectorXd rhs = A.transpose() * r;
      rhs[pin_] = 0.0;  // the pinned equation (file comment)
      Eigen::VectorXd dq = factor_->solve(rhs);
      if (factor_->info() != Eigen::Success) throw std::runtime_error("CHOLMOD solve failed");
      return dq;
    };
    how.record = [&](const Eigen::VectorXd& x) { return record(x, rep); };
    how.tolerance = options().tolerance;
    const detail::RefinementResult res = detail::refine([this](const Eigen::VectorXd& x) { return product(x); }, b, q, how);
    Outcome out;
    out.iterations = res.steps;
    if (!res.converged) {
      out.status = SolverStatus::NotConverged;
      out.message = "CHOLMOD: backward error " + detail::sci(res.last_measure) + " after " +
                    std::to_string(res.steps) + " refinement steps (last step |dq|/|q| = " +
                    detail::sci(res.last_step) + ")";
    }
    return out;
  }

 private:
  std::unique_ptr<Factor> factor_;
  Eigen::Index pin_ = 0;
};

}  // namespace

std::unique_ptr<Solver> detail::make_cholmod() { return std::make_unique<Cholmod>(); }

}  // namespace sphv
