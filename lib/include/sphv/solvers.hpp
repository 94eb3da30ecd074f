#pragma once
// Linear solvers for the projection system A q = b of docs/method.md §4 and
// §8, behind one interface in the Eigen manner: configure (tolerance,
// iterations), compute(A), solve(b) or solve_with_guess(b, q0), info(), and
// a report of what happened.
//
// What "solved" means. A is square, singular (A 1 = 0, rank N-1) and in
// general not symmetric, and b is in general NOT in the range of A: its
// component along the left null vector y (A^T y = 0) is typically 1e-3..1e-2
// of |b|. The thesis solves the normal equations A^T A q = A^T b (CGNR), i.e.
// it takes the least-squares solution, and so does every sphv solver:
//   - least-squares solvers (cgnr, gauss-seidel-normal, cholmod, spqr,
//     petsc-lsqr) work on the normal equations, directly or implicitly;
//   - solvers that work on A itself (gauss-seidel, bicgstab, gmres, cg and the
//     PETSc Krylov/AMG and MUMPS solvers) first replace b by its projection
//     onto range(A),  b' = b - y (y.b)/(y.y),  whose solutions are exactly the
//     least-squares solutions of A q = b (A q = b' <=> A^T A q = A^T b when
//     null(A^T) = span{y}).
//
// The convergence measure is a normwise BACKWARD ERROR (Higham, "Accuracy and
// Stability of Numerical Algorithms", 2nd ed., §7.1 and §20.7): the size of
// the smallest relative change to the data that makes q an exact solution.
//   NormalEquations:  |A^T (A q - b)| / (|A|^2 |q| + |A^T b|)
//   ProjectedSystem:  |A q - b'|      / (|A| |q|   + |b'|)
// with |.| the 2-norm, |A| := sqrt(|A|_1 |A|_inf) (an upper bound on |A|_2,
// cheap and exact to compute) and |q| the norm of q with its mean removed
// (the null space 1 carries no information: q and q + c 1 are one solution).
// A backward-stable solver reaches a few times the unit round-off on any
// matrix, at any size, which a residual relative to |b| or |A^T b| does not:
// that ratio grows with cond(A) and N (cholmod stalled at 5e-11 relative to
// |A^T b| at N = 10^5, while its backward error there is ~1e-16).
//
// What the measure does NOT give: the error of q. The forward error is
// bounded by cond x backward error, and cond(A^T A) = cond(A)^2 is 1e10 on the
// thesis's case (the smallest non-zero singular value of A is ~1e-5 of the
// largest). So an iterative solver that stops at a small backward error may
// still be far from the least-squares q (cgnr at 1e-10 on the thesis's case:
// see solver_description("cgnr")). project() therefore also compares q with a
// direct solution when one is affordable (ProjectionResult::direct_check).
//
// Every report also gives |A q - b| / |b| (docs/formats.md's "final
// residual"), which cannot fall below the least-squares floor
// |y.b| / (|y| |b|). The constant null space is left to the caller: each
// solver returns one least-squares solution and sphv::project() removes the
// fluid mean.
//
// The base class measures the backward error of the returned solution itself
// and never reports convergence that it does not confirm (a numerical outcome
// is a status, never a silent result).
//
// Parallel runs (docs/method.md §8.4): the PETSc solvers (registered when
// sphv is built with PETSc) run on every MPI rank of PETSC_COMM_WORLD. Each
// rank passes either the whole matrix to compute(), or only its own rows to
// compute_rows() (parallel_row_block(N): what sphv::project assembles on
// several ranks). Vectors (b, q, y) are whole on every rank; the base class
// reduces its products and norms over the ranks, so that every rank reaches
// the same verdict. Create one sphv::ParallelSession (parallel.hpp) in main().
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace sphv {

/// The projection matrix: row-major CSR, one row per unknown (docs/method.md §4).
using SparseMatrixR = Eigen::SparseMatrix<double, Eigen::RowMajor>;

enum class SolverStatus {
  Success,         ///< converged to the tolerance (measured, see above)
  NotConverged,    ///< ran out of iterations, stagnated or diverged
  NumericalIssue,  ///< breakdown, a failed factorisation or preconditioner
  InvalidInput,    ///< the matrix does not meet the solver's precondition (e.g. cg: not symmetric)
};
std::string_view status_name(SolverStatus s);

/// Which backward error a solver's convergence test uses (see the file comment).
enum class ConvergenceMeasure {
  NormalEquations,  ///< |A^T (A q - b)| / (|A|^2 |q| + |A^T b|)
  ProjectedSystem,  ///< |A q - b'| / (|A| |q| + |b'|), b' = b projected onto range(A)
};
std::string_view measure_name(ConvergenceMeasure m);

/// Default tolerance on the backward error. The direct solvers (cholmod,
/// spqr, petsc-mumps) reach 1e-17..1e-16 at N = 10^5, four orders below it;
/// the AMG-preconditioned Krylov solvers meet it in 10-20 iterations at
/// 10^5 on M-matrix rows (lib/tests/scale/solvers_scale_test.cpp: every
/// solver's default at N = 10^4 quick, 10^5 slow). The unpreconditioned
/// iterative solvers (cgnr, gauss-seidel*, petsc-lsqr) need O(cond(A))
/// iterations or more to get there: solver_description() says where they do.
inline constexpr double kDefaultSolverTolerance = 1e-12;

struct SolverOptions {
  double tolerance = kDefaultSolverTolerance;  ///< on the backward error (above)
  /// 0: the solver's own default (documented per solver in solver_description()).
  int max_iterations = 0;
  /// PETSc options database string for the PETSc solvers (e.g. "-ksp_monitor
  /// -pc_hypre_boomeramg_strong_threshold 0.5"); applied to the solver's main
  /// KSP only, after sphv's own settings, so it can override them. Ignored by
  /// the other solvers.
  std::string petsc_options;
};

struct SolverReport {
  std::string solver;
  SolverStatus status = SolverStatus::NotConverged;
  bool converged = false;
  std::string message;  ///< why it did not converge, or notes (empty when nothing to say)
  /// The solver library's own verdict where it has one, in its words (PETSc:
  /// the KSPConvergedReason name, e.g. "DIVERGED_PC_FAILED"); else empty.
  std::string backend_reason;
  /// `auto` only: which solver it ran and why (empty for the others).
  std::string selection;
  ConvergenceMeasure measure = ConvergenceMeasure::NormalEquations;
  double tolerance = kDefaultSolverTolerance;
  int iterations = 0;  ///< iterations, or refinement steps of a direct solver
  /// |A q_k - b| / |b| after each iteration k (iterative methods; for methods
  /// whose iterates sphv cannot see, only the values it can).
  std::vector<double> residual_history;
  /// The convergence measure after each iteration (same length as residual_history).
  std::vector<double> measure_history;
  double residual = 0.0;         ///< |A q - b| / |b| of the returned q
  double normal_residual = 0.0;  ///< |A^T (A q - b)| / |A^T b| of the returned q
  double measured = 0.0;         ///< the backward error (convergence measure) of the returned q
  double matrix_norm = 0.0;      ///< |A| = sqrt(|A|_1 |A|_inf) used by the measure
  /// solve_with_guess only: the guess already met the tolerance, nothing was solved.
  bool guess_accepted = false;
  double setup_seconds = 0.0;    ///< compute(A)
  double solve_seconds = 0.0;    ///< solve(b)
  /// The solver's own storage (factors, preconditioner, work vectors), an
  /// estimate from the sizes of its arrays; memory_method says how.
  std::size_t memory_bytes = 0;
  std::string memory_method;
  /// Growth of the process's peak resident set (getrusage ru_maxrss) over
  /// compute + solve: a lower bound, 0 when an earlier peak was higher.
  std::size_t peak_rss_growth_bytes = 0;
};

class Solver {
 public:
  virtual ~Solver() = default;
  virtual std::string_view name() const = 0;
  virtual ConvergenceMeasure measure() const = 0;

  Solver& setTolerance(double tol);
  Solver& setMaxIterations(int n);
  Solver& configure(const SolverOptions& o);
  const SolverOptions& options() const { return opt_; }

  /// Analyses / factorises A (square). Keeps a reference: A must outlive
  /// every solve. Calling it again replaces the factorisation.
  void compute(const SparseMatrixR& A);
  /// The same from this rank's rows of an N x N matrix: `rows` is rows
  /// [first_row, first_row + rows.rows()) with global columns (rows.cols() =
  /// N), and the ranks' rows must be parallel_row_block(N). The whole matrix
  /// (first_row 0, N rows) is compute(A). A solver that needs the whole
  /// matrix (accepts_row_blocks() false) refuses a share: InvalidInput.
  /// solve() then takes and returns whole vectors on every rank.
  void compute_rows(const SparseMatrixR& rows, Eigen::Index first_row);
  /// True for the solvers that work on a rank's share of the rows: the
  /// petsc-* solvers, and auto when sphv is built with PETSc.
  virtual bool accepts_row_blocks() const { return false; }
  /// One least-squares solution of A q = b (constant not fixed), from q = 0.
  /// Always returns a vector of size N; check info() / report().converged.
  Eigen::VectorXd solve(const Eigen::VectorXd& b);
  /// The same, starting from q0 (Eigen's solveWithGuess): iterative solvers
  /// iterate from q0, direct solvers refine from it. If q0 already meets the
  /// tolerance it is returned as is (report().guess_accepted, 0 iterations).
  Eigen::VectorXd solve_with_guess(const Eigen::VectorXd& b, const Eigen::VectorXd& q0);

  SolverStatus info() const { return report_.status; }
  const SolverReport& report() const { return report_; }

 protected:
  /// Result of one solver's own work, before the base class verifies it.
  struct Outcome {
    SolverStatus status = SolverStatus::Success;
    std::string message;
    std::string backend_reason;
    int iterations = 0;
    int restarts = 0;  ///< residual replacements (cgnr), restarts (Krylov)
  };
  /// Sets r.status (and r.message) to refuse a matrix; may add r.memory_bytes.
  virtual void do_compute(const SparseMatrixR& A, SolverReport& r) = 0;
  /// y with A^T y = 0 (ProjectedSystem solvers); default left_null_vector(A).
  virtual Eigen::VectorXd left_null(const SparseMatrixR& A);
  /// `b` is the right-hand side the solver works on (already projected onto
  /// range(A) for ProjectedSystem solvers); q holds the starting guess (zero
  /// or the caller's q0) on entry and the solution on return. Iterative
  /// solvers append to the histories with record().
  virtual Outcome do_solve(const Eigen::VectorXd& b, Eigen::VectorXd& q, SolverReport& r) = 0;
  /// True for a solver whose library calls the BLAS (SuiteSparse, PETSc):
  /// its do_compute and do_solve then run in a SerialBlasScope (sphv/blas.hpp),
  /// so that its q does not depend on the thread count.
  virtual bool calls_blas() const { return false; }
  /// False for a solver whose q must be judged as it is even when b = 0
  /// (make_given_solution); the others return q = 0 for b = 0 unsolved.
  virtual bool returns_zero_for_zero_rhs() const { return true; }

  /// Appends |A q - b0|/|b0| and the measure of q to the report's histories;
  /// returns the measure. b0 is the original right-hand side.
  double record(const Eigen::VectorXd& q, SolverReport& r) const;
  /// The backward error of q (the file comment's measure).
  double measure_of(const Eigen::VectorXd& q) const;
  /// The measure's denominator for a given |q| (iterative solvers use it with
  /// their recurrence residuals: measure = |residual| / denominator).
  double measure_denominator(double q_norm) const;
  /// |A| of the measure (valid after compute()).
  double matrix_norm() const { return A_norm_; }
  /// A q and A^T r, whole on every rank (A_ may hold this rank's rows only).
  Eigen::VectorXd product(const Eigen::VectorXd& q) const;
  Eigen::VectorXd transpose_product(const Eigen::VectorXd& r) const;
  /// A's diagonal, whole on every rank.
  Eigen::VectorXd whole_diagonal() const;
  /// The global index of A_'s first row (0 unless A_ is a rank's share), and N.
  Eigen::Index first_row() const { return first_row_; }
  Eigen::Index unknowns() const { return n_; }
  /// True when A_ holds only this rank's rows.
  bool distributed() const { return A_ != nullptr && A_->rows() != n_; }
  /// The left null vector another solver computed (auto hands on its delegate's).
  static const Eigen::VectorXd& left_null_of(const Solver& s) { return s.left_null_; }

  const SparseMatrixR* A_ = nullptr;

 private:
  Eigen::VectorXd run(const Eigen::VectorXd& b, Eigen::VectorXd q);
  void prepare_rhs(const Eigen::VectorXd& b);
  void verify(Outcome out, const Eigen::VectorXd& q);

  SolverOptions opt_;
  SolverReport report_;
  Eigen::VectorXd left_null_;  ///< y, A^T y = 0 (ProjectedSystem solvers)
  Eigen::VectorXd b0_, b_work_, Atb0_;
  double b0_norm_ = 0.0, b_work_norm_ = 0.0, Atb0_norm_ = 0.0, A_norm_ = 0.0;
  long rss_before_kb_ = 0;
  bool setup_ok_ = false;
  Eigen::Index first_row_ = 0, n_ = 0;
};

/// Names of every solver, in registry order: auto, cgnr, gauss-seidel,
/// gauss-seidel-normal, cholmod, spqr, bicgstab, gmres, cg, then the PETSc
/// solvers when sphv is built with PETSc (petsc-gmres-hypre, petsc-gmres-gamg,
/// petsc-cg-hypre, petsc-mumps, petsc-lsqr).
std::vector<std::string_view> solver_names();
/// One paragraph per solver for `sphv list solvers` and `--help`.
std::string_view solver_description(std::string_view name);
/// True for the solvers that factorise (their q is a direct solution).
bool is_direct_solver(std::string_view name);
/// A new solver by name; throws std::invalid_argument naming the known ones.
std::unique_ptr<Solver> make_solver(std::string_view name, const SolverOptions& opt = {});
/// A "solver" that returns q, a solution computed elsewhere (`sphv project
/// --solution`), so that the base class judges it like any solver: residuals,
/// the normal-equations backward error, converged when that is <= the
/// tolerance. compute() refuses (InvalidInput) a q of the wrong size. Not in
/// the registry; `name` is what its report calls it.
std::unique_ptr<Solver> make_given_solution(Eigen::VectorXd q, std::string name = "given");

/// sqrt(|A|_1 |A|_inf): an upper bound on |A|_2 (Hölder), at most sqrt(N)
/// times too large and within 2x for the stencil matrices of the projection.
double matrix_norm_bound(const SparseMatrixR& A);

/// The backward errors of the file comment, for any caller (tests, benchmarks).
double normal_equations_backward_error(const SparseMatrixR& A, const Eigen::VectorXd& b,
                                       const Eigen::VectorXd& q);

/// max |a_ij - a_ji| / max |a_ij| (0 for a symmetric matrix).
double relative_asymmetry(const SparseMatrixR& A);
/// The same from every rank's rows (Solver::compute_rows; collective).
double relative_asymmetry(const SparseMatrixR& rows, Eigen::Index first_row);
/// The whole matrix on every rank from every rank's rows (collective), e.g.
/// to check a distributed solve against a direct one.
SparseMatrixR gather_rows(const SparseMatrixR& rows);
/// Every rank's block of a vector, concatenated in rank order, on every
/// rank (collective; parallel.hpp's allgather for Eigen vectors).
Eigen::VectorXd gather_blocks(const Eigen::VectorXd& mine);
/// Element-wise sum over the ranks, in place (parallel.hpp's sum_over_ranks).
void sum_over_ranks(Eigen::VectorXd& v);
/// A counts as symmetric when relative_asymmetry(A) <= kSymmetryTolerance:
/// rounding in the assembly (products in different orders) is ~1e-16.
inline constexpr double kSymmetryTolerance = 1e-12;

// ---- `auto`: a solver chosen from the matrix (docs/method.md §8) ----------

/// What the selector sees in A's rows. A row is M-matrix-like when, after
/// multiplying it by the sign of its diagonal, the diagonal is positive and
/// every off-diagonal is <= 0 (Brookshaw rows; a graph Laplacian). Zero row
/// sums then make A a singular M-matrix, the matrices AMG is built for.
/// AMG also converges where a row's off-diagonals of the diagonal's sign are
/// small beside the diagonal (the mirror's MLS weights, the difference
/// Laplacian's wide stencil; docs/method.md §8.3): same_sign_ratio is the
/// largest sum_{j != i, a_ij a_ii > 0} |a_ij| / |a_ii| over the rows with a
/// non-zero diagonal, and `outweighed` counts the rows where it reaches 1.
struct RowStructure {
  Eigen::Index rows = 0;
  Eigen::Index zero_diagonal = 0;  ///< rows with a_ii = 0 (the thesis's band rows: a third)
  Eigen::Index mixed_sign = 0;     ///< rows with an off-diagonal of the diagonal's sign
  Eigen::Index outweighed = 0;     ///< rows whose same-sign off-diagonals sum to >= |a_ii|
  double same_sign_ratio = 0.0;    ///< the largest such sum / |a_ii| (0 for an M-matrix)
  bool symmetric = false;
  bool m_matrix_like() const { return rows > 0 && zero_diagonal == 0 && mixed_sign == 0; }
  /// Every diagonal non-zero and larger than its row's same-sign off-diagonals
  /// together: `auto` tries AMG on such rows (choose_solver).
  bool amg_suitable() const { return rows > 0 && zero_diagonal == 0 && outweighed == 0; }
};
/// With a rank's rows (first_row, as compute_rows): the structure of the
/// whole matrix, counted over every rank (collective).
RowStructure inspect_rows(const SparseMatrixR& A, Eigen::Index first_row = 0);

/// Up to this many unknowns `auto` factorises: CHOLMOD solves 2D systems of
/// this size in well under a second (0.3 s for 5 000 unknowns on a busy core).
inline constexpr Eigen::Index kAutoDirectUnknowns = 20000;
/// auto's AMG attempt stops here (unless SolverOptions::max_iterations says
/// otherwise) and hands over to the direct solver: where AMG works it needs
/// 5-40 iterations (docs/method.md §8.5), so more means it does not, and a
/// failure should cost little beside the factorisation that follows.
inline constexpr int kAutoAmgIterations = 200;

struct AutoPolicy {
  Eigen::Index direct_unknowns = kAutoDirectUnknowns;
};

struct SolverChoice {
  std::vector<std::string> candidates;  ///< the first choice, then the fallbacks in order
  std::string reason;
};
/// The selector behind `auto`:
///   N <= direct_unknowns                   -> a direct solver;
///   amg_suitable() rows and PETSc available -> AMG (petsc-cg-hypre if A is
///                                            symmetric, else petsc-gmres-gamg,
///                                            at most kAutoAmgIterations unless
///                                            the options set a cap), falling
///                                            back to a direct solver;
///   otherwise                              -> a direct solver.
/// The direct solver is cholmod for N <= direct_unknowns on one rank,
/// petsc-mumps otherwise (when sphv has PETSc).
SolverChoice choose_solver(const SparseMatrixR& A, const AutoPolicy& policy = {}, Eigen::Index first_row = 0);
/// The `auto` solver with a given policy (make_solver("auto") uses the default):
/// it runs the first candidate that converges and reports the attempts.
std::unique_ptr<Solver> make_auto_solver(const AutoPolicy& policy, const SolverOptions& opt = {});

/// A vector y with A^T y = 0 and y_k = 1 for the returned k (A has the
/// constant right null vector; rank N-1). Throws std::runtime_error if the
/// factorisation fails for every pivot tried. Used by ProjectedSystem solvers.
Eigen::VectorXd left_null_vector(const SparseMatrixR& A);

}  // namespace sphv
