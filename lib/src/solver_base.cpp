// The solver interface (solvers.hpp): timing, the backward error, the
// right-hand side's projection onto range(A), warm starts and the
// verification of every claimed convergence.
#include <sys/resource.h>

#include <Eigen/SparseLU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>

#include "solver_impl.hpp"
#include "sphv/blas.hpp"
#include "sphv/parallel.hpp"

namespace sphv {

namespace {

long peak_rss_kb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;  // kilobytes on Linux
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// How many diagonal pivots left_null_vector tries before giving up.
constexpr int kLeftNullPivotsTried = 4;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

void append(std::string& message, const std::string& more) {
  message += (message.empty() ? "" : "; ") + more;
}

}  // namespace

std::string_view status_name(SolverStatus s) {
  switch (s) {
    case SolverStatus::Success: return "success";
    case SolverStatus::NotConverged: return "not-converged";
    case SolverStatus::NumericalIssue: return "numerical-issue";
    case SolverStatus::InvalidInput: return "invalid-input";
  }
  return "unknown";
}

std::string_view measure_name(ConvergenceMeasure m) {
  return m == ConvergenceMeasure::NormalEquations
             ? "normal-equations backward error |A^T(Aq-b)|/(|A|^2|q|+|A^T b|)"
             : "projected-system backward error |Aq-b'|/(|A||q|+|b'|)";
}

namespace {

/// matrix_norm_bound of the whole matrix from this rank's rows (or all of them).
double norm_bound_of_rows(const SparseMatrixR& A, bool distributed) {
  Eigen::VectorXd col = Eigen::VectorXd::Zero(A.cols());
  double row_max = 0.0;
  for (Eigen::Index i = 0; i < A.outerSize(); ++i) {
    double row = 0.0;
    for (SparseMatrixR::InnerIterator it(A, i); it; ++it) {
      row += std::abs(it.value());
      col[it.col()] += std::abs(it.value());
    }
    row_max = std::max(row_max, row);
  }
  if (distributed) {
    sum_over_ranks(col);
    row_max = max_over_ranks(row_max);
  }
  const double col_max = col.size() > 0 ? col.maxCoeff() : 0.0;
  return std::sqrt(row_max * col_max);
}

}  // namespace

double matrix_norm_bound(const SparseMatrixR& A) { return norm_bound_of_rows(A, false); }

double relative_asymmetry(const SparseMatrixR& rows, Eigen::Index first_row) {
  if (first_row == 0 && rows.rows() == rows.cols()) return relative_asymmetry(rows);
  return detail::distributed_relative_asymmetry(rows, first_row);
}

Eigen::VectorXd gather_blocks(const Eigen::VectorXd& mine) {
  const std::vector<double> all = allgather(std::span<const double>(mine.data(), static_cast<std::size_t>(mine.size())));
  return Eigen::Map<const Eigen::VectorXd>(all.data(), static_cast<Eigen::Index>(all.size()));
}

void sum_over_ranks(Eigen::VectorXd& v) {
  sum_over_ranks(std::span<double>(v.data(), static_cast<std::size_t>(v.size())));
}

SparseMatrixR gather_rows(const SparseMatrixR& rows) {
  SparseMatrixR A = rows;
  A.makeCompressed();
  if (parallel_size() == 1) return A;
  std::vector<int> lengths(static_cast<std::size_t>(A.rows()));
  for (Eigen::Index i = 0; i < A.rows(); ++i)
    lengths[static_cast<std::size_t>(i)] = A.outerIndexPtr()[i + 1] - A.outerIndexPtr()[i];
  const std::vector<int> all_lengths = allgather(std::span<const int>(lengths));
  const std::vector<int> columns =
      allgather(std::span<const int>(A.innerIndexPtr(), static_cast<std::size_t>(A.nonZeros())));
  const std::vector<double> values =
      allgather(std::span<const double>(A.valuePtr(), static_cast<std::size_t>(A.nonZeros())));
  const auto n = static_cast<Eigen::Index>(all_lengths.size());
  if (n != A.cols())
    throw std::invalid_argument("gather_rows: the ranks hold " + std::to_string(n) + " rows of a matrix with " +
                                std::to_string(A.cols()) + " columns");
  SparseMatrixR whole(n, n);
  whole.resizeNonZeros(static_cast<Eigen::Index>(values.size()));
  whole.outerIndexPtr()[0] = 0;
  for (Eigen::Index i = 0; i < n; ++i)
    whole.outerIndexPtr()[i + 1] = whole.outerIndexPtr()[i] + all_lengths[static_cast<std::size_t>(i)];
  std::copy(columns.begin(), columns.end(), whole.innerIndexPtr());
  std::copy(values.begin(), values.end(), whole.valuePtr());
  return whole;
}

double detail::norm_without_mean(const Eigen::VectorXd& q) {
  if (q.size() == 0) return 0.0;
  return (q.array() - q.mean()).matrix().norm();
}

double normal_equations_backward_error(const SparseMatrixR& A, const Eigen::VectorXd& b,
                                       const Eigen::VectorXd& q) {
  const double nA = matrix_norm_bound(A);
  const double num = (A.transpose() * (A * q - b)).norm();
  const double den = nA * nA * detail::norm_without_mean(q) + (A.transpose() * b).norm();
  return den > 0.0 ? num / den : num;
}

Solver& Solver::setTolerance(double tol) {
  if (!(std::isfinite(tol) && tol > 0.0))
    throw std::invalid_argument("solver tolerance must be finite and positive, got " +
                                std::to_string(tol));
  opt_.tolerance = tol;
  return *this;
}

Solver& Solver::setMaxIterations(int n) {
  if (n < 0) throw std::invalid_argument("max iterations must be >= 0 (0: the solver's default)");
  opt_.max_iterations = n;
  return *this;
}

Solver& Solver::configure(const SolverOptions& o) {
  setTolerance(o.tolerance);
  setMaxIterations(o.max_iterations);
  opt_.petsc_options = o.petsc_options;
  return *this;
}

int detail::default_iterations(const Solver& s, Eigen::Index n, int per_unknown) {
  if (s.options().max_iterations > 0) return s.options().max_iterations;
  const long cap = std::max<long>(kMinDefaultIterations, per_unknown * static_cast<long>(n));
  return static_cast<int>(std::min<long>(cap, std::numeric_limits<int>::max()));
}

double relative_asymmetry(const SparseMatrixR& A) {
  const SparseMatrixR diff = A - SparseMatrixR(A.transpose());
  const double scale = A.nonZeros() > 0 ? A.coeffs().cwiseAbs().maxCoeff() : 0.0;
  const double asym = diff.nonZeros() > 0 ? diff.coeffs().cwiseAbs().maxCoeff() : 0.0;
  return scale > 0.0 ? asym / scale : 0.0;
}

Eigen::VectorXd left_null_vector(const SparseMatrixR& A) {
  const Eigen::Index n = A.rows();
  if (n == 0) return {};
  // A^T with equation k replaced by y_k = 1 is non-singular when y_k != 0;
  // equation k of A^T y = 0 then holds too, because the equations of A^T y
  // sum to (A 1) . y = 0. Pivots: the largest diagonal entries of A.
  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  const Eigen::VectorXd diag = A.diagonal().cwiseAbs();
  const int tries = static_cast<int>(std::min<Eigen::Index>(kLeftNullPivotsTried, n));
  std::partial_sort(order.begin(), order.begin() + tries, order.end(),
                    [&](Eigen::Index a, Eigen::Index b) { return diag[a] > diag[b]; });
  const Eigen::SparseMatrix<double> At = A.transpose();
  for (int t = 0; t < tries; ++t) {
    const Eigen::Index k = order[static_cast<std::size_t>(t)];
    Eigen::SparseMatrix<double> M = At;
    M.prune([k](Eigen::Index row, Eigen::Index col, double) { return row != k || col == k; });
    M.coeffRef(k, k) = 1.0;
    M.makeCompressed();
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
    lu.compute(M);
    if (lu.info() != Eigen::Success) continue;
    Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
    e[k] = 1.0;
    Eigen::VectorXd y = lu.solve(e);
    if (lu.info() == Eigen::Success && y.allFinite()) return y;
  }
  throw std::runtime_error("could not compute the left null vector of A (sparse LU failed for " +
                           std::to_string(tries) + " pivots): is A's rank N-1?");
}

void Solver::compute(const SparseMatrixR& A) {
  if (A.rows() != A.cols())
    throw std::invalid_argument("solver " + std::string(name()) + ": matrix is " +
                                std::to_string(A.rows()) + " x " + std::to_string(A.cols()) +
                                ", not square");
  compute_rows(A, 0);
}

void Solver::compute_rows(const SparseMatrixR& A, Eigen::Index first_row) {
  const bool whole = first_row == 0 && A.rows() == A.cols();
  if (!whole) {
    const RowBlock mine = parallel_row_block(static_cast<std::size_t>(A.cols()));
    if (static_cast<std::size_t>(first_row) != mine.first || static_cast<std::size_t>(A.rows()) != mine.count)
      throw std::invalid_argument("solver " + std::string(name()) + ": rows [" + std::to_string(first_row) +
                                  ", " + std::to_string(first_row + A.rows()) + ") of a " +
                                  std::to_string(A.cols()) + "-column matrix are not this rank's share [" +
                                  std::to_string(mine.first) + ", " + std::to_string(mine.first + mine.count) +
                                  ") (parallel_row_block)");
  }
  A_ = &A;
  first_row_ = first_row;
  n_ = A.cols();
  report_ = SolverReport{};
  report_.solver = std::string(name());
  report_.measure = measure();
  report_.tolerance = opt_.tolerance;
  report_.status = SolverStatus::Success;
  rss_before_kb_ = peak_rss_kb();
  const auto t0 = std::chrono::steady_clock::now();
  A_norm_ = norm_bound_of_rows(A, !whole);
  report_.matrix_norm = A_norm_;
  left_null_.resize(0);
  std::optional<SerialBlasScope> serial_blas;  // sphv/blas.hpp
  if (calls_blas()) serial_blas.emplace();
  try {
    if (!whole && !accepts_row_blocks()) {
      report_.status = SolverStatus::InvalidInput;
      report_.message = std::string(name()) + " needs the whole matrix on every rank, and was given rank " +
                        std::to_string(parallel_rank()) + "'s rows only (the petsc-* solvers and auto " +
                        "work on distributed rows)";
    } else {
      do_compute(A, report_);
    }
    if (report_.status == SolverStatus::Success && measure() == ConvergenceMeasure::ProjectedSystem) {
      left_null_ = left_null(A);
      report_.memory_bytes += static_cast<std::size_t>(left_null_.size()) * sizeof(double);
    }
  } catch (const std::exception& e) {
    report_.status = SolverStatus::NumericalIssue;
    report_.message = e.what();
  }
  serial_blas.reset();
  report_.measure = measure();  // auto's measure is its delegate's, known only now
  report_.setup_seconds = seconds_since(t0);
  setup_ok_ = report_.status == SolverStatus::Success;
}

Eigen::VectorXd Solver::left_null(const SparseMatrixR& A) {
  if (distributed()) throw std::logic_error(std::string(name()) + ": no left null vector of distributed rows");
  return left_null_vector(A);
}

Eigen::VectorXd Solver::product(const Eigen::VectorXd& q) const {
  const Eigen::VectorXd mine = (*A_) * q;
  return distributed() ? gather_blocks(mine) : mine;
}

Eigen::VectorXd Solver::transpose_product(const Eigen::VectorXd& r) const {
  if (!distributed()) return A_->transpose() * r;
  Eigen::VectorXd t = A_->transpose() * r.segment(first_row_, A_->rows());
  sum_over_ranks(t);
  return t;
}

Eigen::VectorXd Solver::whole_diagonal() const {
  Eigen::VectorXd d = Eigen::VectorXd::Zero(A_->rows());
  for (Eigen::Index i = 0; i < A_->rows(); ++i) d[i] = A_->coeff(i, first_row_ + i);
  return distributed() ? gather_blocks(d) : d;
}

double Solver::measure_denominator(double q_norm) const {
  return measure() == ConvergenceMeasure::NormalEquations ? A_norm_ * A_norm_ * q_norm + Atb0_norm_
                                                          : A_norm_ * q_norm + b_work_norm_;
}

double Solver::measure_of(const Eigen::VectorXd& q) const {
  const Eigen::VectorXd r = product(q) - b_work_;
  const double num = measure() == ConvergenceMeasure::NormalEquations ? transpose_product(r).norm()
                                                                      : r.norm();
  const double den = measure_denominator(detail::norm_without_mean(q));
  return den > 0.0 ? num / den : num;
}

double Solver::record(const Eigen::VectorXd& q, SolverReport& r) const {
  const double res = (product(q) - b0_).norm();
  r.residual_history.push_back(b0_norm_ > 0.0 ? res / b0_norm_ : res);
  const double m = measure_of(q);
  r.measure_history.push_back(m);
  return m;
}

void Solver::prepare_rhs(const Eigen::VectorXd& b) {
  if (b.size() != n_)
    throw std::invalid_argument("right-hand side has " + std::to_string(b.size()) +
                                " entries for a matrix with " + std::to_string(n_) + " rows");
  b0_ = b;
  b0_norm_ = b.norm();
  Atb0_ = transpose_product(b);
  Atb0_norm_ = Atb0_.norm();
  b_work_ = b;
  // NormalEquations solvers work on b itself: A^T b' = A^T b, so the measure
  // is the same with either; ProjectedSystem solvers need b'.
  if (left_null_.size() == b.size())
    b_work_ -= left_null_ * (left_null_.dot(b) / left_null_.squaredNorm());
  b_work_norm_ = b_work_.norm();
}

Eigen::VectorXd Solver::solve(const Eigen::VectorXd& b) {
  if (A_ == nullptr) throw std::logic_error("Solver::solve called before compute");
  return run(b, Eigen::VectorXd::Zero(n_));
}

Eigen::VectorXd Solver::solve_with_guess(const Eigen::VectorXd& b, const Eigen::VectorXd& q0) {
  if (A_ == nullptr) throw std::logic_error("Solver::solve_with_guess called before compute");
  if (q0.size() != n_)
    throw std::invalid_argument("initial guess has " + std::to_string(q0.size()) +
                                " entries for a matrix with " + std::to_string(n_) + " rows");
  if (!q0.allFinite()) throw std::invalid_argument("initial guess is not finite");
  return run(b, q0);
}

Eigen::VectorXd Solver::run(const Eigen::VectorXd& b, Eigen::VectorXd q) {
  report_.residual_history.clear();
  report_.measure_history.clear();
  report_.iterations = 0;
  report_.converged = false;
  report_.guess_accepted = false;
  if (!setup_ok_) {  // compute() failed or refused: its status and messages stand
    if (b.size() != n_) prepare_rhs(b);  // throws the size error
    report_.residual = report_.normal_residual = report_.measured = kNaN;  // nothing was solved
    return Eigen::VectorXd::Zero(n_);
  }
  prepare_rhs(b);
  report_.backend_reason.clear();
  const auto t0 = std::chrono::steady_clock::now();
  Outcome out;
  const bool guessed = !q.isZero(0.0);
  if (guessed && measure_of(q) <= opt_.tolerance) {
    report_.guess_accepted = true;  // the caller's q0 already is a solution
  } else if (returns_zero_for_zero_rhs() && (b_work_norm_ == 0.0 || Atb0_norm_ == 0.0)) {
    q.setZero();  // q = 0 is a least-squares solution: A^T b = 0 (or b' = 0)
  } else {
    try {
      std::optional<SerialBlasScope> serial_blas;  // sphv/blas.hpp
      if (calls_blas()) serial_blas.emplace();
      out = do_solve(b_work_, q, report_);
    } catch (const std::exception& e) {
      out.status = SolverStatus::NumericalIssue;
      out.message = e.what();
    }
  }
  report_.solve_seconds = seconds_since(t0);
  verify(std::move(out), q);
  return q;
}

void Solver::verify(Outcome out, const Eigen::VectorXd& q) {
  report_.measure = measure();
  report_.iterations = out.iterations;
  report_.backend_reason = out.backend_reason;
  const bool finite = q.allFinite();
  if (!finite) {
    out.status = out.status == SolverStatus::Success ? SolverStatus::NumericalIssue : out.status;
    append(out.message, "solution is not finite");
  }
  const Eigen::VectorXd r = finite ? Eigen::VectorXd(product(q) - b0_) : Eigen::VectorXd();
  report_.residual = finite ? (b0_norm_ > 0.0 ? r.norm() / b0_norm_ : r.norm()) : kInf;
  report_.normal_residual =
      finite ? (Atb0_norm_ > 0.0 ? transpose_product(r).norm() / Atb0_norm_ : 0.0) : kInf;
  report_.measured = finite ? measure_of(q) : kInf;
  // Never claim convergence that the returned q does not show.
  if (out.status == SolverStatus::Success && !(report_.measured <= opt_.tolerance)) {
    out.status = SolverStatus::NotConverged;
    append(out.message, "the solver stopped with measured " + std::string(measure_name(measure())) +
                            " = " + detail::sci(report_.measured) + " above the tolerance");
  }
  report_.status = out.status;
  report_.converged = out.status == SolverStatus::Success;
  report_.message = out.message;
  const long grew = peak_rss_kb() - rss_before_kb_;
  report_.peak_rss_growth_bytes = grew > 0 ? static_cast<std::size_t>(grew) * 1024u : 0u;
}

}  // namespace sphv
