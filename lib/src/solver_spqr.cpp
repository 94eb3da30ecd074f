// spqr: least squares on A itself by SuiteSparseQR's rank-revealing QR
// (A has rank N-1). Its solve returns a basic solution (one unknown set to
// zero, design.md), which is a least-squares solution; project() removes the
// fluid mean. The default ordering is kept: Eigen 3.4.0's SPQR segfaults
// with SPQR_ORDERING_FIXED (design.md). No normal equations are formed, so
// the accuracy is that of cond(A), not cond(A)^2; refinement steps (a
// least-squares solve of the residual) are taken only if the normal residual
// misses the tolerance.
#include <Eigen/SPQRSupport>

#include "solver_impl.hpp"

namespace sphv {
namespace {

constexpr int kMaxRefinementSteps = 5;
/// A refinement step this small relative to q changes nothing that matters
/// (the projection's accuracy target is 1e-6 relative).
constexpr double kSettledStep = 1e-10;

using SpqrMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, SuiteSparse_long>;

class Spqr final : public Solver {
 public:
  std::string_view name() const override { return "spqr"; }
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
    Outcome out;
    out.message = "numerical rank " + std::to_string(qr_->rank()) + " of " + std::to_string(A.rows());
    Eigen::VectorXd r = b;
    for (int step = 0; step <= kMaxRefinementSteps; ++step) {
      const Eigen::VectorXd dq = qr_->solve(r);
      if (qr_->info() != Eigen::Success) {
        out.status = SolverStatus::NumericalIssue;
        out.message = "SPQR solve failed";
        return out;
      }
      q += dq;
      out.iterations = step;
      // Stop when the measure meets the tolerance AND refinement has settled
      // (the last correction is below kSettledStep of q): the measure alone
      // is blind to q's near-null modes, where one step still corrects ~1e-6.
      if (record(q, rep) <= options().tolerance && dq.norm() <= kSettledStep * q.norm()) return out;
      r = b - A * q;
    }
    out.status = SolverStatus::NotConverged;
    out.message += "; normal residual " + detail::sci(rep.measure_history.back()) + " after " +
                   std::to_string(kMaxRefinementSteps) + " refinement steps";
    return out;
  }

 private:
  std::unique_ptr<Eigen::SPQR<SpqrMatrix>> qr_;
};

}  // namespace

std::unique_ptr<Solver> detail::make_spqr() { return std::make_unique<Spqr>(); }

}  // namespace sphv
