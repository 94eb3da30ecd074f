// Solvers of the projection system A q = b (method.md §4; difference rows,
// banded 2D problems, h/dx = 2, support/projection_problem.hpp):
//
//   Solve/<name>/N   every solver of sphv's registry (solver_names()), by
//                    name: make_solver, compute(A), solve(b) -- all timed
//   Solve/eigen-ldlt-normal/N     peer: Eigen SimplicialLDLT of the pinned
//                    normal equations (the problem sphv's cholmod solves)
//   Solve/eigen-sparselu-projected/N  peer: Eigen SparseLU of A with b
//                    projected onto range(A) and one equation replaced by
//                    q_r = 0 (the problem the A-based solvers solve)
//
// Counters: iterations, converged (1/0; a solve that does not converge is
// reported as such, never hidden; the label is the solver's status name), residual |Aq - b|/|b|, normal_residual
// |A^T(Aq - b)|/|A^T b| (least-squares solutions have residual > 0, see
// solvers.hpp), setup_s / solve_s (compute / solve), nonzeros and
// peak_heap_bytes.
//
// Sizes are capped per solver (kMaxSize below) so that one solve stays
// within about kSolveBudgetSeconds on 2 cores; the README lists which solver
// reaches which N.
//
// Run: build/<dir>/benchmarks/bench_solvers --benchmark_filter='Solve/cholmod'
#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <algorithm>
#include <chrono>
#include <functional>
#include <map>
#include <string>

#include "support/bench_main.hpp"
#include "support/heap_meter.hpp"
#include "support/projection_problem.hpp"

namespace sphv::bench {
namespace {

constexpr int D = 2;

/// About how long one solve may take at the largest size a solver runs
/// (seconds, 2 cores): keeps the whole runner within its 15-minute budget.
constexpr double kSolveBudgetSeconds = 3.0;

/// Largest N per solver within kSolveBudgetSeconds, measured with
/// --sphv_max_n=99856 on this 2-core VM (README "Performance"):
///   cgnr, gauss-seidel-normal, bicgstab, gmres: 1024. They run up to their
///     default iteration caps (10 N iterations, 5000 sweeps) without reaching
///     the 1e-10 tolerance (bicgstab converges at 1024 after ~2600
///     iterations), so one solve at N = 10^4 takes minutes.
///   gauss-seidel, spqr, cg: 10^4. Gauss-Seidel on A diverges within a few
///     sweeps (A is not diagonally dominant, solvers.hpp), and its setup (the
///     left null vector, a sparse LU) dominates; SPQR needs ~1.9 GB and tens
///     of seconds at 10^5; cg refuses this non-symmetric A at once.
///   cholmod and the Eigen peers: 10^5 (a few seconds each). No solver runs
///     at 10^6: the direct factors would need tens of GB.
std::int64_t max_size(std::string_view solver) {
  static const std::map<std::string_view, std::int64_t> kMaxSize = {
      {"cgnr", 1024},          {"gauss-seidel", 10000}, {"gauss-seidel-normal", 1024},
      {"cholmod", 99856},      {"spqr", 10000},         {"bicgstab", 1024},
      {"gmres", 1024},         {"cg", 10000},           {"eigen-ldlt-normal", 99856},
      {"eigen-sparselu-projected", 99856},
  };
  const auto it = kMaxSize.find(solver);
  return it == kMaxSize.end() ? 1024 : it->second;
}

struct Solution {
  Eigen::VectorXd q;
  int iterations = 0;
  bool converged = false;
  std::string status;  ///< the solver's status name (JSON "label")
  double setup_s = 0.0, solve_s = 0.0;
};

using SolveFn = std::function<Solution(const SparseMatrixR&, const Eigen::VectorXd&)>;

double seconds_between(std::chrono::steady_clock::time_point a,
                       std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

Solution registry_solve(std::string_view name, const SparseMatrixR& A, const Eigen::VectorXd& b) {
  auto s = make_solver(name);
  s->compute(A);
  Solution out;
  out.q = s->solve(b);
  const SolverReport& r = s->report();
  out.iterations = r.iterations;
  out.converged = r.converged;
  out.status = std::string(status_name(r.status));
  out.setup_s = r.setup_seconds;
  out.solve_s = r.solve_seconds;
  return out;
}

/// Pinning of the least-squares problem, as sphv's cholmod does (see
/// solver_cholmod.cpp): row and column k of A^T A become the identity row,
/// (A^T b)_k = 0. The solution is the least-squares q with q_k = 0.
Solution eigen_ldlt_normal(const SparseMatrixR& A, const Eigen::VectorXd& b) {
  using ColMatrix = Eigen::SparseMatrix<double>;
  const auto t0 = std::chrono::steady_clock::now();
  const ColMatrix Ac = A;
  ColMatrix M = Ac.transpose() * Ac;
  Eigen::Index k = 0;
  M.diagonal().maxCoeff(&k);
  M.prune([k](Eigen::Index r, Eigen::Index c, double) { return (r != k && c != k) || r == c; });
  M.coeffRef(k, k) = 1.0;
  M.makeCompressed();
  Eigen::SimplicialLDLT<ColMatrix> ldlt(M);
  const auto t1 = std::chrono::steady_clock::now();
  Eigen::VectorXd rhs = Ac.transpose() * b;
  rhs[k] = 0.0;
  Solution out;
  out.q = ldlt.solve(rhs);
  out.converged = ldlt.info() == Eigen::Success;
  out.status = out.converged ? "success" : "numerical-issue";
  out.setup_s = seconds_between(t0, t1);
  out.solve_s = seconds_between(t1, std::chrono::steady_clock::now());
  return out;
}

/// A q = b' with b' = b - y (y.b)/(y.y), A^T y = 0, and equation r =
/// argmax |y_r| replaced by q_r = 0: it is implied by the others (their
/// combination with weights y is 0 = y.b'), so the system is non-singular
/// and its solution is the least-squares q with q_r = 0.
Solution eigen_sparselu_projected(const SparseMatrixR& A, const Eigen::VectorXd& b) {
  using ColMatrix = Eigen::SparseMatrix<double>;
  const auto t0 = std::chrono::steady_clock::now();
  const Eigen::VectorXd y = left_null_vector(A);
  Eigen::Index r = 0;
  y.cwiseAbs().maxCoeff(&r);
  SparseMatrixR M = A;
  M.prune([r](Eigen::Index row, Eigen::Index col, double) { return row != r || col == r; });
  M.coeffRef(r, r) = 1.0;
  M.makeCompressed();
  const ColMatrix Mc = M;
  Eigen::SparseLU<ColMatrix> lu(Mc);
  const auto t1 = std::chrono::steady_clock::now();
  Eigen::VectorXd rhs = b - y * (y.dot(b) / y.squaredNorm());
  rhs[r] = 0.0;
  Solution out;
  out.q = lu.solve(rhs);
  out.converged = lu.info() == Eigen::Success;
  out.status = out.converged ? "success" : "numerical-issue";
  out.setup_s = seconds_between(t0, t1);
  out.solve_s = seconds_between(t1, std::chrono::steady_clock::now());
  return out;
}

void run_solver(benchmark::State& state, const SolveFn& solve) {
  const auto n = state.range(0);
  const ProjectionProblem<D>& pp = projection_problem<D>(n);
  const SparseMatrixR& A = pp.system.A;
  const Eigen::VectorXd& b = pp.system.b;
  Solution sol;
  const double peak = peak_extra_heap_bytes([&] { sol = solve(A, b); });
  for (auto _ : state) {
    Solution s = solve(A, b);
    benchmark::DoNotOptimize(s.q.data());
  }
  const Eigen::VectorXd res = A * sol.q - b;
  const Eigen::VectorXd Atb = A.transpose() * b;
  state.SetComplexityN(n);
  state.SetLabel(sol.status);
  state.counters["iterations"] = sol.iterations;
  state.counters["converged"] = sol.converged ? 1.0 : 0.0;
  state.counters["residual"] = res.norm() / b.norm();
  state.counters["normal_residual"] = (A.transpose() * res).norm() / Atb.norm();
  state.counters["setup_s"] = sol.setup_s;
  state.counters["solve_s"] = sol.solve_s;
  state.counters["nonzeros"] = static_cast<double>(A.nonZeros());
  state.counters["peak_heap_bytes"] = peak;
}

void add(const Config& cfg, const std::string& name, SolveFn fn) {
  auto* b = benchmark::RegisterBenchmark(family_name(cfg, "Solve/" + name).c_str(),
                                         [fn](benchmark::State& s) { run_solver(s, fn); });
  std::vector<std::int64_t> sizes;
  const std::int64_t cap = cfg.max_n > 0 ? cfg.max_n : max_size(name);
  for (std::int64_t n : {1024, 10000, 99856, 1000000})
    if (n <= cap) sizes.push_back(n);
  configure(b, cfg, sizes, {256});
  b->Unit(benchmark::kSecond);
}

}  // namespace

void register_benchmarks(const Config& cfg) {
  for (std::string_view name : solver_names())
    add(cfg, std::string(name),
        [name](const SparseMatrixR& A, const Eigen::VectorXd& b) { return registry_solve(name, A, b); });
  add(cfg, "eigen-ldlt-normal", eigen_ldlt_normal);
  add(cfg, "eigen-sparselu-projected", eigen_sparselu_projected);
}

}  // namespace sphv::bench
