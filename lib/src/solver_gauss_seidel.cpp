// Gauss–Seidel, the thesis's other candidate (docs/method.md §4), in two forms:
//  - gauss-seidel: forward sweeps on A q = b' (b' = b projected onto
//    range(A), solvers.hpp). A is not diagonally dominant (poly6's lapW
//    changes sign, docs/method.md §6; Neumann rows are far from dominant), so
//    the sweeps are not guaranteed to converge: divergence and stagnation
//    are detected and reported as NotConverged.
//  - gauss-seidel-normal: Gauss–Seidel on A^T A q = A^T b without forming
//    A^T A: updating unknown j by delta = a_j . r / |a_j|^2 (a_j the j-th
//    column, r = b - A q) is exactly one Gauss–Seidel step on the normal
//    equations. It converges for any A (A^T A is positive semidefinite and
//    A^T b is in its range), but at the rate of cond(A)^2.
#include <cmath>

#include "solver_impl.hpp"

namespace sphv {
namespace {

/// A pivot |a_ii| (or column norm) below kZeroPivot times the largest is
/// treated as zero: the sweep cannot divide by it.
constexpr double kZeroPivot = 1e-14;

int sweeps(const Solver& s) {
  return s.options().max_iterations > 0 ? s.options().max_iterations : detail::kDefaultSweeps;
}

class GaussSeidel final : public Solver {
 public:
  std::string_view name() const override { return "gauss-seidel"; }
  ConvergenceMeasure measure() const override { return ConvergenceMeasure::ProjectedSystem; }

 protected:
  void do_compute(const SparseMatrixR& A, SolverReport& r) override {
    diag_ = A.diagonal();
    const double big = diag_.cwiseAbs().maxCoeff();
    for (Eigen::Index i = 0; i < diag_.size(); ++i)
      if (!(std::abs(diag_[i]) > kZeroPivot * big)) {
        r.status = SolverStatus::NumericalIssue;
        r.message = "Gauss-Seidel: zero diagonal entry a_ii at row " + std::to_string(i);
        return;
      }
    r.memory_bytes = 2 * static_cast<std::size_t>(A.rows()) * sizeof(double);
    r.memory_method = "estimate: diagonal and iterate, N doubles each (plus y, N doubles)";
  }

  Outcome do_solve(const Eigen::VectorXd& b, Eigen::VectorXd& q, SolverReport& rep) override {
    const SparseMatrixR& A = *A_;
    const int n_sweeps = sweeps(*this);
    Outcome out;
    double first = -1.0;
    for (int k = 0; k < n_sweeps; ++k) {
      for (Eigen::Index i = 0; i < A.rows(); ++i) {
        double s = b[i];
        for (SparseMatrixR::InnerIterator it(A, i); it; ++it)
          if (it.col() != i) s -= it.value() * q[it.col()];
        q[i] = s / diag_[i];
      }
      out.iterations = k + 1;
      const double m = record(q, rep);
      if (first < 0.0) first = m;
      if (m <= options().tolerance) return out;
      if (!std::isfinite(m) || m > detail::kDivergenceFactor * std::max(first, 1.0)) {
        out.status = SolverStatus::NotConverged;
        out.message = "Gauss-Seidel diverged (A is not diagonally dominant): residual " +
                      detail::sci(m) + " after " + std::to_string(k + 1) + " sweeps";
        return out;
      }
    }
    out.status = SolverStatus::NotConverged;
    out.message = "Gauss-Seidel stagnated: residual " + detail::sci(rep.measure_history.back()) +
                  " after " + std::to_string(n_sweeps) + " sweeps";
    return out;
  }

 private:
  Eigen::VectorXd diag_;
};

class GaussSeidelNormal final : public Solver {
 public:
  std::string_view name() const override { return "gauss-seidel-normal"; }
  ConvergenceMeasure measure() const override { return ConvergenceMeasure::NormalEquations; }

 protected:
  void do_compute(const SparseMatrixR& A, SolverReport& r) override {
    Ac_ = A;  // column access
    Ac_.makeCompressed();
    col_norm2_.resize(A.cols());
    for (Eigen::Index j = 0; j < A.cols(); ++j) col_norm2_[j] = Ac_.col(j).squaredNorm();
    r.memory_bytes = detail::sparse_copy_bytes(Ac_) + 3 * static_cast<std::size_t>(A.rows()) * sizeof(double);
    r.memory_method = "estimate: a column-major copy of A and 3 vectors of N doubles";
  }

  Outcome do_solve(const Eigen::VectorXd& b, Eigen::VectorXd& q, SolverReport& rep) override {
    const int n_sweeps = sweeps(*this);
    const double big = col_norm2_.maxCoeff();
    Eigen::VectorXd r = b - Ac_ * q;  // q: zero or the caller's guess
    Outcome out;
    for (int k = 0; k < n_sweeps; ++k) {
      for (Eigen::Index j = 0; j < Ac_.cols(); ++j) {
        if (!(col_norm2_[j] > kZeroPivot * big)) continue;  // an all-zero column: nothing to fit
        double dot = 0.0;
        for (Eigen::SparseMatrix<double>::InnerIterator it(Ac_, j); it; ++it)
          dot += it.value() * r[it.row()];
        const double delta = dot / col_norm2_[j];
        q[j] += delta;
        for (Eigen::SparseMatrix<double>::InnerIterator it(Ac_, j); it; ++it)
          r[it.row()] -= delta * it.value();
      }
      out.iterations = k + 1;
      if (record(q, rep) <= options().tolerance) return out;
    }
    out.status = SolverStatus::NotConverged;
    out.message = "Gauss-Seidel on the normal equations: residual " +
                  detail::sci(rep.measure_history.back()) + " after " +
                  std::to_string(n_sweeps) + " sweeps (rate set by cond(A)^2)";
    return out;
  }

 private:
  Eigen::SparseMatrix<double> Ac_;
  Eigen::VectorXd col_norm2_;
};

}  // namespace

std::unique_ptr<Solver> detail::make_gauss_seidel() { return std::make_unique<GaussSeidel>(); }
std::unique_ptr<Solver> detail::make_gauss_seidel_normal() {
  return std::make_unique<GaussSeidelNormal>();
}

}  // namespace sphv
