#pragma once
// Linear solvers for the projection system A q = b of method.md §4, behind one
// interface in the Eigen manner: configure (tolerance, iterations),
// compute(A), solve(b), info(), and a report of what happened.
//
// What "solved" means. A is square, singular (A 1 = 0, rank N-1) and not
// symmetric, and b is in general NOT in the range of A: its component along
// the left null vector y (A^T y = 0) is typically 1e-3..1e-2 of |b| (it is
// zero only for special, symmetric data such as the thesis's case). The
// thesis solves the normal equations A^T A q = A^T b (CGNR), i.e. it takes
// the least-squares solution, and so does every sphv solver:
//   - least-squares solvers (cgnr, gauss-seidel-normal, cholmod, spqr)
//     converge when the normal-equation residual
//        |A^T (A q - b)| / |A^T b|  <=  tolerance;
//   - solvers that work on A itself (gauss-seidel, bicgstab, gmres, cg)
//     first replace b by its projection onto range(A),
//        b' = b - y (y.b)/(y.y),
//     whose solutions are exactly the least-squares solutions of A q = b
//     (A q = b' <=> A^T A q = A^T b when null(A^T) = span{y}), and converge when
//        |A q - b'| / |b'|  <=  tolerance.
//     y is computed in compute(A) by a sparse LU factorisation of A^T with
//     one equation replaced by y_k = 1 (counted in setup time and memory).
// Every report also gives |A q - b| / |b| (interfaces.md's "final residual"),
// which cannot fall below the least-squares floor |y.b| / (|y| |b|).
// The constant null space is left to the caller: each solver returns one
// least-squares solution and sphv::project() removes the fluid mean.
//
// The base class measures the true residuals of the returned solution and
// never reports convergence that they do not confirm (style: a numerical
// outcome is a status, never a silent result).
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace sphv {

/// The projection matrix: row-major CSR, one row per particle (method.md §4).
using SparseMatrixR = Eigen::SparseMatrix<double, Eigen::RowMajor>;

enum class SolverStatus {
  Success,         ///< converged to the tolerance (measured, see above)
  NotConverged,    ///< ran out of iterations, stagnated or diverged
  NumericalIssue,  ///< breakdown or a factorisation failed
  InvalidInput,    ///< the matrix does not meet the solver's precondition (e.g. cg: not symmetric)
};
std::string_view status_name(SolverStatus s);

/// Which residual a solver's convergence test uses (see the file comment).
enum class ConvergenceMeasure {
  NormalEquations,  ///< |A^T (A q - b)| / |A^T b|
  ProjectedSystem,  ///< |A q - b'| / |b'|, b' = b projected onto range(A)
};
std::string_view measure_name(ConvergenceMeasure m);

/// Default tolerance on the convergence measure. The near-null modes of A
/// (smallest non-zero singular value ~1e-5 of the largest on the thesis's
/// case) make q sensitive: with the normal-equation measure q's error can be
/// cond(A)^2 times the measure. On the thesis's case CGNR stopped at 1e-8
/// differs from the least-squares q by 25-50% (v by 1-2%), at 1e-12 by
/// 1.5e-6 (2-norm), at 1e-13 by 5e-8. Lower is not reachable in general: the
/// normal residual of SPQR's least-squares solution floors at ~2e-13 for
/// N ~ 2000 (it grows with cond(A)). 1e-12 is the compromise; the
/// cross-check and the thesis's case pass --tol 1e-13 to CGNR.
inline constexpr double kDefaultSolverTolerance = 1e-12;

struct SolverOptions {
  double tolerance = kDefaultSolverTolerance;
  /// 0: the solver's own default (documented per solver in solver_description()).
  int max_iterations = 0;
};

struct SolverReport {
  std::string solver;
  SolverStatus status = SolverStatus::NotConverged;
  bool converged = false;
  std::string message;  ///< why it did not converge, or notes (empty when nothing to say)
  ConvergenceMeasure measure = ConvergenceMeasure::NormalEquations;
  double tolerance = kDefaultSolverTolerance;
  int iterations = 0;  ///< iterations, or refinement steps of a direct solver
  /// |A q_k - b| / |b| after each iteration k (iterative methods; for methods
  /// whose iterates sphv cannot see, only the final value).
  std::vector<double> residual_history;
  /// The convergence measure after each iteration (same length as residual_history).
  std::vector<double> measure_history;
  double residual = 0.0;         ///< |A q - b| / |b| of the returned q
  double normal_residual = 0.0;  ///< |A^T (A q - b)| / |A^T b| of the returned q
  double measured = 0.0;         ///< the convergence measure of the returned q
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

  /// Analyses / factorises A (square). Keeps a reference: A must outlive solve().
  void compute(const SparseMatrixR& A);
  /// One least-squares solution of A q = b (constant not fixed). Always
  /// returns a vector of size N; check info() / report().converged.
  Eigen::VectorXd solve(const Eigen::VectorXd& b);

  SolverStatus info() const { return report_.status; }
  const SolverReport& report() const { return report_; }

 protected:
  /// Result of one solver's own work, before the base class verifies it.
  struct Outcome {
    SolverStatus status = SolverStatus::Success;
    std::string message;
    int iterations = 0;
    int restarts = 0;  ///< residual replacements (cgnr)
  };
  /// Sets r.status (and r.message) to refuse a matrix; may add r.memory_bytes.
  virtual void do_compute(const SparseMatrixR& A, SolverReport& r) = 0;
  /// y with A^T y = 0 (ProjectedSystem solvers); default left_null_vector(A).
  virtual Eigen::VectorXd left_null(const SparseMatrixR& A);
  /// `b` is the right-hand side the solver works on (already projected onto
  /// range(A) for ProjectedSystem solvers). Iterative solvers append to the
  /// histories with record().
  virtual Outcome do_solve(const Eigen::VectorXd& b, Eigen::VectorXd& q, SolverReport& r) = 0;

  /// Appends |A q - b0|/|b0| and the measure of q to the report's histories;
  /// returns the measure. b0 is the original right-hand side.
  double record(const Eigen::VectorXd& q, SolverReport& r) const;
  double measure_of(const Eigen::VectorXd& q) const;

  const SparseMatrixR* A_ = nullptr;

 private:
  SolverOptions opt_;
  SolverReport report_;
  Eigen::VectorXd left_null_;  ///< y, A^T y = 0 (ProjectedSystem solvers)
  Eigen::VectorXd b0_, b_work_, Atb0_;
  double b0_norm_ = 0.0, b_work_norm_ = 0.0, Atb0_norm_ = 0.0;
  long rss_before_kb_ = 0;
  bool setup_ok_ = false;
};

/// Names of every solver, in registry order: cgnr, gauss-seidel,
/// gauss-seidel-normal, cholmod, spqr, bicgstab, gmres, cg.
std::vector<std::string_view> solver_names();
/// One line per solver for `sphv list solvers`.
std::string_view solver_description(std::string_view name);
/// A new solver by name; throws std::invalid_argument naming the known ones.
std::unique_ptr<Solver> make_solver(std::string_view name, const SolverOptions& opt = {});

/// A vector y with A^T y = 0 and y_k = 1 for the returned k (A has the
/// constant right null vector; rank N-1). Throws std::runtime_error if the
/// factorisation fails for every pivot tried. Used by ProjectedSystem solvers.
Eigen::VectorXd left_null_vector(const SparseMatrixR& A);

}  // namespace sphv
