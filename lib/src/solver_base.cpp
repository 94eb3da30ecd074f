// The solver interface: timing, residual bookkeeping, the right-hand side's
// projection onto range(A), verification of every claimed convergence, and
// the registry by name (solvers.hpp).
#include <sys/resource.h>

#include <Eigen/SparseLU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "solver_impl.hpp"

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

struct Entry {
  std::string_view name, description;
  std::unique_ptr<Solver> (*make)();
};
const Entry kSolvers[] = {
    {"cgnr",
     "CG on the normal equations A^T A q = A^T b (CGLS form, unpreconditioned): the thesis's "
     "choice. Least squares; default cap 50 N iterations.",
     detail::make_cgnr},
    {"gauss-seidel",
     "Gauss-Seidel sweeps on A q = b' (b projected onto range(A)). A is not diagonally "
     "dominant: expect divergence or stagnation, reported as a status. Default 5000 sweeps.",
     detail::make_gauss_seidel},
    {"gauss-seidel-normal",
     "Gauss-Seidel on the normal equations A^T A q = A^T b, column by column without forming "
     "A^T A (converges for any A, slowly). Default 5000 sweeps.",
     detail::make_gauss_seidel_normal},
    {"cholmod",
     "CHOLMOD supernodal Cholesky of A^T A with one unknown pinned to zero (the constant null "
     "space), plus iterative refinement. Least squares.",
     detail::make_cholmod},
    {"spqr",
     "SuiteSparseQR rank-revealing least squares on A (rank N-1, basic solution), plus "
     "iterative refinement.",
     detail::make_spqr},
    {"bicgstab",
     "BiCGSTAB with an ILUT preconditioner on A q = b' (Eigen). Default cap 10 N iterations.",
     detail::make_bicgstab},
    {"gmres",
     "Restarted GMRES(30) with an ILUT preconditioner on A q = b' (Eigen unsupported). "
     "Default cap 10 N iterations.",
     detail::make_gmres},
    {"cg",
     "CG on -A q = -b' where A is symmetric (Brookshaw or difference rows without Neumann rows "
     "and with equal volumes m/rho on coupled pairs); refuses any other matrix.",
     detail::make_cg},
};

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
  return m == ConvergenceMeasure::NormalEquations ? "normal-equations |A^T(Aq-b)|/|A^T b|"
                                                  : "projected-system |Aq-b'|/|b'|";
}

std::vector<std::string_view> solver_names() {
  std::vector<std::string_view> n;
  for (const auto& e : kSolvers) n.push_back(e.name);
  return n;
}

std::string_view solver_description(std::string_view name) {
  for (const auto& e : kSolvers)
    if (e.name == name) return e.description;
  return {};
}

std::unique_ptr<Solver> make_solver(std::string_view name, const SolverOptions& opt) {
  for (const auto& e : kSolvers)
    if (e.name == name) {
      auto s = e.make();
      s->configure(opt);
      return s;
    }
  std::string known;
  for (const auto& e : kSolvers) known += (known.empty() ? "" : ", ") + std::string(e.name);
  throw std::invalid_argument("unknown solver '" + std::string(name) + "' (known: " + known + ")");
}

int detail::default_iterations(const Solver& s, Eigen::Index n, int per_unknown) {
  if (s.options().max_iterations > 0) return s.options().max_iterations;
  const long cap = std::max<long>(kMinDefaultIterations, per_unknown * static_cast<long>(n));
  return static_cast<int>(std::min<long>(cap, std::numeric_limits<int>::max()));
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
  return setMaxIterations(o.max_iterations);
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
  A_ = &A;
  report_ = SolverReport{};
  report_.solver = std::string(name());
  report_.measure = measure();
  report_.tolerance = opt_.tolerance;
  report_.status = SolverStatus::Success;
  rss_before_kb_ = peak_rss_kb();
  const auto t0 = std::chrono::steady_clock::now();
  left_null_.resize(0);
  try {
    do_compute(A, report_);
    if (report_.status == SolverStatus::Success && measure() == ConvergenceMeasure::ProjectedSystem) {
      left_null_ = left_null(A);
      report_.memory_bytes += static_cast<std::size_t>(left_null_.size()) * sizeof(double);
    }
  } catch (const std::exception& e) {
    report_.status = SolverStatus::NumericalIssue;
    report_.message = e.what();
  }
  report_.setup_seconds = seconds_since(t0);
  setup_ok_ = report_.status == SolverStatus::Success;
}

Eigen::VectorXd Solver::left_null(const SparseMatrixR& A) { return left_null_vector(A); }

double Solver::measure_of(const Eigen::VectorXd& q) const {
  const Eigen::VectorXd r = (*A_) * q - b0_;
  if (measure() == ConvergenceMeasure::NormalEquations) {
    const double n = (A_->transpose() * r).norm();
    return Atb0_norm_ > 0.0 ? n / Atb0_norm_ : n;
  }
  const double n = ((*A_) * q - b_work_).norm();
  return b_work_norm_ > 0.0 ? n / b_work_norm_ : n;
}

double Solver::record(const Eigen::VectorXd& q, SolverReport& r) const {
  const double res = ((*A_) * q - b0_).norm();
  r.residual_history.push_back(b0_norm_ > 0.0 ? res / b0_norm_ : res);
  const double m = measure_of(q);
  r.measure_history.push_back(m);
  return m;
}

Eigen::VectorXd Solver::solve(const Eigen::VectorXd& b) {
  if (A_ == nullptr) throw std::logic_error("Solver::solve called before compute");
  if (b.size() != A_->rows())
    throw std::invalid_argument("right-hand side has " + std::to_string(b.size()) +
                                " entries for a matrix with " + std::to_string(A_->rows()) +
                                " rows");
  const Eigen::Index n = A_->rows();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
  report_.residual_history.clear();
  report_.measure_history.clear();
  report_.iterations = 0;
  report_.converged = false;
  if (!setup_ok_) {  // compute() failed or refused: its status and message stand
    report_.residual = report_.normal_residual = report_.measured =
        std::numeric_limits<double>::quiet_NaN();  // nothing was solved
    return q;
  }
  b0_ = b;
  b0_norm_ = b.norm();
  Atb0_ = A_->transpose() * b;
  Atb0_norm_ = Atb0_.norm();
  b_work_ = b;
  if (left_null_.size() == n) b_work_ -= left_null_ * (left_null_.dot(b) / left_null_.squaredNorm());
  b_work_norm_ = b_work_.norm();

  const auto t0 = std::chrono::steady_clock::now();
  Outcome out;
  const bool trivial = (measure() == ConvergenceMeasure::NormalEquations) ? Atb0_norm_ == 0.0
                                                                          : b_work_norm_ == 0.0;
  report_.message.clear();
  if (!trivial) {
    try {
      out = do_solve(b_work_, q, report_);
    } catch (const std::exception& e) {
      out.status = SolverStatus::NumericalIssue;
      out.message = e.what();
    }
  }  // else q = 0 is a least-squares solution: A^T b = 0 (or b' = 0).
  report_.solve_seconds = seconds_since(t0);
  report_.iterations = out.iterations;
  if (!q.allFinite()) {
    out.status = out.status == SolverStatus::Success ? SolverStatus::NumericalIssue : out.status;
    out.message += (out.message.empty() ? "" : "; ") + std::string("solution is not finite");
  }
  const double res = q.allFinite() ? ((*A_) * q - b0_).norm() : std::numeric_limits<double>::infinity();
  report_.residual = b0_norm_ > 0.0 ? res / b0_norm_ : res;
  report_.normal_residual =
      q.allFinite() ? (Atb0_norm_ > 0.0 ? (A_->transpose() * ((*A_) * q - b0_)).norm() / Atb0_norm_
                                        : (A_->transpose() * ((*A_) * q - b0_)).norm())
                    : std::numeric_limits<double>::infinity();
  report_.measured = q.allFinite() ? measure_of(q) : std::numeric_limits<double>::infinity();
  // Never claim convergence that the returned q does not show.
  if (out.status == SolverStatus::Success && !(report_.measured <= opt_.tolerance)) {
    out.status = SolverStatus::NotConverged;
    out.message += (out.message.empty() ? "" : "; ") + std::string("the solver stopped with measured ") +
                   std::string(measure_name(measure())) + " = " + detail::sci(report_.measured) +
                   " above the tolerance";
  }
  report_.status = out.status;
  report_.converged = out.status == SolverStatus::Success;
  report_.message = out.message;
  const long grew = peak_rss_kb() - rss_before_kb_;
  report_.peak_rss_growth_bytes = grew > 0 ? static_cast<std::size_t>(grew) * 1024u : 0u;
  return q;
}

}  // namespace sphv
