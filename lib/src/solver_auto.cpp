// auto: a solver chosen from the matrix (solvers.hpp, docs/method.md §8).
// Direct factorisations are exact and fast while N is small; AMG is what
// scales, but only on rows whose diagonal dominates the couplings of its own
// sign (the thesis's band rows, a third with a zero diagonal and others with
// a diagonal 5e-4 or less of their same-sign couplings, make BoomerAMG return NaN at
// setup and GAMG break down); the unpreconditioned and ILUT Krylov solvers
// stall on these matrices at the sizes users run. So: direct when small, AMG
// when the rows allow it, direct otherwise, and a direct fallback whenever
// the first choice does not converge, so that `auto` never returns an
// unconverged status that another solver could have avoided.
//
// Which rows allow AMG (RowStructure::amg_suitable): every diagonal larger
// than the sum of its row's off-diagonals of the same sign. Strict M-matrix
// rows were 0.2's rule; it kept AMG off the mirrored boundary, whose linear
// MLS weights give 1-25 % of the rows small positive couplings. Measured
// (docs/method.md §8.3): GAMG and BoomerAMG converge on every test and
// mirror system where the largest ratio is at most 0.54 (periodic difference
// rows 0.45, mirror Brookshaw 2D/3D 1e-3/3e-3, 0.02 at 0.3 jitter, mirror
// difference 0.12/0.54) and fail on every band system, where it is 2e3 or
// more. The threshold 1 sits in that gap; the fallback covers the rest.
//
// Which AMG: on symmetric rows petsc-cg-hypre (y = 1, nothing to solve for
// it; 7 iterations). On the others petsc-gmres-gamg: both GMRES solvers need
// the left null vector y from a transposed AMG solve, and BoomerAMG has no
// usable transposed cycle, so petsc-gmres-hypre builds a second (GAMG)
// hierarchy for y alone. At 2D N = 10^6 (mirror, Brookshaw rows) -gamg took
// 10.3 s and -hypre 14.6 s; -gamg was the faster at every N measured
// (README, "At 10^6 and 10^7 particles"; docs/method.md §8.5).
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "solver_impl.hpp"
#include "sphv/parallel.hpp"

namespace sphv {

namespace {

/// An off-diagonal of the diagonal's sign smaller than this fraction of the
/// diagonal is rounding (a kernel gradient that vanishes at r = h), not a
/// positive coupling.
constexpr double kSignSlack = 1e-14;
/// A diagonal below this fraction of its row's largest entry is zero: the
/// band rows' a_ii = -sum_j a_ij cancels exactly in exact arithmetic (a
/// centred difference across the particle, docs/method.md §8) and leaves
/// rounding, ~1e-16 of the row.
constexpr double kZeroDiagonal = 1e-12;

/// CHOLMOD is the reference for small systems on one rank; MUMPS factorises
/// the pinned A (not A^T A: less fill, 3x faster at N = 10^5, 250 MB
/// instead of 450 MB) and distributes over the ranks.
std::string direct_solver(Eigen::Index n, const AutoPolicy& policy) {
  if (!petsc_available()) return "cholmod";
  return parallel_size() > 1 || n > policy.direct_unknowns ? "petsc-mumps" : "cholmod";
}

std::string count(Eigen::Index n) { return std::to_string(static_cast<long long>(n)); }

class AutoSolver final : public Solver {
 public:
  explicit AutoSolver(AutoPolicy policy) : policy_(policy) {}
  std::string_view name() const override { return "auto"; }
  ConvergenceMeasure measure() const override {
    return delegate_ ? delegate_->measure() : ConvergenceMeasure::NormalEquations;
  }
  /// On several ranks every candidate is a petsc-* solver (direct_solver).
  bool accepts_row_blocks() const override { return petsc_available(); }

 protected:
  void do_compute(const SparseMatrixR& A, SolverReport& r) override {
    choice_ = choose_solver(A, policy_, first_row());
    next_ = 0;
    attempts_.clear();
    if (!start_next(A)) {
      r.status = delegate_ ? delegate_->info() : SolverStatus::NumericalIssue;
      r.message = "auto: no candidate could be set up (" + attempts_ + ")";
    }
    describe(r);
  }

  Eigen::VectorXd left_null(const SparseMatrixR&) override { return left_null_of(*delegate_); }

  Outcome do_solve(const Eigen::VectorXd& b, Eigen::VectorXd& q, SolverReport& rep) override {
    const Eigen::VectorXd q0 = q;
    while (true) {
      q = delegate_->solve_with_guess(b, q0);
      const SolverReport& d = delegate_->report();
      if (d.converged || next_ >= choice_.candidates.size()) break;
      attempts_ += (attempts_.empty() ? "" : "; ") + d.solver + " did not converge (" +
                   std::string(status_name(d.status)) + ": " + d.message + ")";
      if (!start_next(*A_)) break;
    }
    const SolverReport& d = delegate_->report();
    describe(rep);
    rep.residual_history = d.residual_history;
    rep.measure_history = d.measure_history;
    Outcome out;
    out.status = d.status;
    out.message = d.message;
    out.backend_reason = d.backend_reason;
    out.iterations = d.iterations;
    return out;
  }

 private:
  /// Sets up the next candidate that accepts A; false when none is left.
  bool start_next(const SparseMatrixR& A) {
    while (next_ < choice_.candidates.size()) {
      const std::string& name = choice_.candidates[next_++];
      SolverOptions o = options();
      // Every candidate but the last (the direct fallback) is AMG.
      if (name != choice_.candidates.back() && o.max_iterations <= 0) o.max_iterations = kAutoAmgIterations;
      delegate_ = make_solver(name, o);
      delegate_->compute_rows(A, first_row());
      if (delegate_->info() == SolverStatus::Success) return true;
      attempts_ += (attempts_.empty() ? "" : "; ") + std::string(delegate_->name()) +
                   " refused the matrix (" + delegate_->report().message + ")";
    }
    return false;
  }

  void describe(SolverReport& r) const {
    r.solver = std::string(delegate_->name());
    r.selection = "auto chose " + choice_.candidates.front() + ": " + choice_.reason;
    if (!attempts_.empty()) r.selection += "; then " + attempts_ + "; ran " + r.solver;
    r.memory_bytes = delegate_->report().memory_bytes;
    r.memory_method = delegate_->report().memory_method;
  }

  AutoPolicy policy_;
  SolverChoice choice_;
  std::size_t next_ = 0;
  std::string attempts_;
  std::unique_ptr<Solver> delegate_;
};

}  // namespace

RowStructure inspect_rows(const SparseMatrixR& A, Eigen::Index first_row) {
  RowStructure s;
  s.rows = A.cols();
  for (Eigen::Index i = 0; i < A.outerSize(); ++i) {
    double diag = 0.0, row_max = 0.0;
    const Eigen::Index global = first_row + i;
    for (SparseMatrixR::InnerIterator it(A, i); it; ++it) {
      if (it.col() == global) diag = it.value();
      row_max = std::max(row_max, std::abs(it.value()));
    }
    if (!(std::abs(diag) > kZeroDiagonal * row_max)) {
      ++s.zero_diagonal;
      continue;
    }
    double same_sign = 0.0;
    for (SparseMatrixR::InnerIterator it(A, i); it; ++it)
      if (it.col() != global && it.value() * diag > kSignSlack * diag * diag) same_sign += std::abs(it.value());
    const double ratio = same_sign / std::abs(diag);
    s.mixed_sign += same_sign > 0.0 ? 1 : 0;
    s.outweighed += ratio >= 1.0 ? 1 : 0;
    s.same_sign_ratio = std::max(s.same_sign_ratio, ratio);
  }
  if (A.rows() != A.cols()) {  // a rank's rows: count over every rank (exact in doubles below 2^53)
    double counts[] = {static_cast<double>(s.zero_diagonal), static_cast<double>(s.mixed_sign),
                       static_cast<double>(s.outweighed)};
    sum_over_ranks(counts);
    s.zero_diagonal = static_cast<Eigen::Index>(counts[0]);
    s.mixed_sign = static_cast<Eigen::Index>(counts[1]);
    s.outweighed = static_cast<Eigen::Index>(counts[2]);
    s.same_sign_ratio = max_over_ranks(s.same_sign_ratio);
  }
  s.symmetric = relative_asymmetry(A, first_row) <= kSymmetryTolerance;
  return s;
}

SolverChoice choose_solver(const SparseMatrixR& A, const AutoPolicy& policy, Eigen::Index first_row) {
  SolverChoice c;
  const Eigen::Index n = A.cols();
  const std::string direct = direct_solver(n, policy);
  if (n <= policy.direct_unknowns) {
    c.candidates = {direct};
    c.reason = "N = " + count(n) + " <= " + count(policy.direct_unknowns) +
               " unknowns: a direct factorisation is exact and fast";
    return c;
  }
  const RowStructure rows = inspect_rows(A, first_row);
  const std::string what =
      rows.m_matrix_like()
          ? "every row is M-matrix-like (positive diagonal after a sign flip, non-positive off-diagonals" +
                std::string(rows.symmetric ? ", symmetric)" : ")")
          : "no diagonal is zero and none is outweighed by its row's off-diagonals of the same sign (" +
                count(rows.mixed_sign) + " rows have some; their sum is at most " +
                detail::sci(rows.same_sign_ratio) + " of the diagonal" +
                (rows.symmetric ? "; symmetric)" : ")");
  if (rows.amg_suitable() && petsc_available()) {
    c.candidates = {rows.symmetric ? "petsc-cg-hypre" : "petsc-gmres-gamg", direct};
    c.reason = "N = " + count(n) + " and " + what + ": algebraic multigrid, " + direct + " if it fails";
    return c;
  }
  c.candidates = {direct};
  if (rows.amg_suitable()) {
    c.reason = "N = " + count(n) + " and " + what + ", but sphv is built without PETSc (no AMG)";
  } else {
    c.reason = "N = " + count(n) + ": " + count(rows.zero_diagonal) + " rows with a zero diagonal and " +
               count(rows.outweighed) + " whose off-diagonals of the diagonal's sign outweigh it (largest " +
               "ratio " + detail::sci(rows.same_sign_ratio) + "; AMG fails on such rows, docs/method.md §8)";
  }
  return c;
}

std::unique_ptr<Solver> make_auto_solver(const AutoPolicy& policy, const SolverOptions& opt) {
  auto s = std::make_unique<AutoSolver>(policy);
  s->configure(opt);
  return s;
}

std::unique_ptr<Solver> detail::make_auto() { return std::make_unique<AutoSolver>(AutoPolicy{}); }

}  // namespace sphv
