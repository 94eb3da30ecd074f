// spqr: least squares on A itself by SuiteSparseQR's rank-revealing QR
// (A has rank N-1). Its solve returns a basic solution (one unknown set to
// zero; Eigen 3.4.0's wrapper does not return the minimum-norm one), which is
// a least-squares solution; project() removes the fluid mean. The default
// ordering is kept: Eigen 3.4.0's SPQR segfaults with SPQR_ORDERING_FIXED.
// No normal equations are formed, so the accuracy is that of cond(A), not
// cond(A)^2; refinement steps (a least-squares solve of the residual,
// detail::refine) follow until the backward error meets the tolerance and
// the steps have settled.
#include <Eigen/SPQRSupport>
#include <stdexcept>

#include "solver_impl.hpp"

namespace sphv {
namespace {

using SpqrMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, SuiteSparse_long>;

class Spqr final : public Solver {
 public:
  std::string_view name() const override { return "spqr"; }
  bool calls_blas() const override { return true; }  // SuiteSparse's supernodal kernels
  ConvergenceMeasure measure() const override { return ConvergenceMeasure::NormalEquations; }

 protected:
  void do_compute(const SparseMatrixR& A, SolverReport& r) override {
    const SpqrMatrix Ac = A;
    qr_ = std::make_unique<Eigen::SPQR<SpqrMatrix>>();
    qr_->compute(Ac);
    if (qr_->info() != Eigen::Success) {
      r.status = SolverStatus::NumericalIssue;
      r.message = "SPQR factorisation failed";
      return;
    }
    const auto* cc = qr_->cholmodCommon();
    r.memory_bytes = cc->memory_usage;
    r.memory_method = "SuiteSparseQR's own peak counter (cholmod_common memory_usage)";
    const Eigen::Index rank = qr_->rank();
    r.message = "numerical rank " + std::to_string(rank) + " of " + std::to_string(A.rows());
  }

  Outcome do_solve(const Eigen::VectorXd& b, Eigen::VectorXd& q, SolverReport& rep) override {
    const SparseMatrixR& A = *A_;
    detail::Refinement how;
    how.correction = [&](const Eigen::VectorXd& r) {
      Eigen::VectorXd dq = qr_->solve(r);  // least squares: min |A dq - r|
      if (qr_->info() != Eigen::Success) throw std::runtime_error("SPQR solve failed");
      return dq;
    };
    how.record = [&](const Eigen::VectorXd& x) { return record(x, rep); };
    how.tolerance = options().tolerance;
    const detail::RefinementResult res = detail::refine([this](const Eigen::VectorXd& x) { return product(x); }, b, q, how);
    Outcome out;
    out.iterations = res.steps;
    out.message = "numerical rank " + std::to_string(qr_->rank()) + " of " + std::to_string(A.rows());
    if (!res.converged) {
      out.status = SolverStatus::NotConverged;
      out.message += "; backward error " + detail::sci(res.last_measure) + " after " +
                     std::to_string(res.steps) + " refinement steps (last step |dq|/|q| = " +
                     detail::sci(res.last_step) + ")";
    }
    return out;
  }

 private:
  std::unique_ptr<Eigen::SPQR<SpqrMatrix>> qr_;
};

}  // namespace

std::unique_ptr<Solver> detail::make_spqr() { return std::make_unique<Spqr>(); }

}  // namespace sphv
