// Solvers of the projection system A q = b (docs/method.md §4, §8;
// support/projection_problem.hpp, h/dx = 2, jittered lattices):
//
//   Solve2D/<name>/N, Solve3D/<name>/N
//                   every solver of sphv's registry (solver_names(), the
//                   petsc-* ones included), by name, with its defaults:
//                   make_solver, compute(A), solve(b) -- all timed -- on the
//                   system the solver is for (the label says which):
//                     band      the thesis's system (difference rows, Neumann
//                               band): direct, least-squares and ILUT solvers;
//                     m-matrix  fluid-only Brookshaw rows (no band): the AMG
//                               solvers and Gauss-Seidel, which the band's zero
//                               diagonals defeat (docs/method.md §8).
//                   cg and petsc-cg-hypre need a symmetric A, which neither
//                   system is: they refuse at once (label invalid-input).
//   Solve2D/eigen-ldlt-normal/N, Solve2D/eigen-sparselu-projected/N
//                   peers on the band system: Eigen's SimplicialLDLT of the
//                   pinned normal equations (the problem sphv's cholmod
//                   solves) and SparseLU of A with b projected onto range(A)
//                   and one equation replaced by q_r = 0 (what the A-based
//                   solvers solve).
//
//   Solve2D/mirror-<solver>/N, Solve3D/mirror-<solver>/N, .../band-<solver>/N
//                   the whole projection solve at scale (support/mirror_problem.hpp:
//                   N FLUID particles, jitter 0.1, h/dx = 2, Wendland C2,
//                   Brookshaw rows): assembly + setup + solve, timed together,
//                   with the mirrored boundary (fluid unknowns only) or the
//                   thesis's band (Neumann rows; N + band unknowns) on the same
//                   particles. Extra counters assembly_s and unknowns.
//
// Counters: iterations, converged (1/0; a solve that does not converge is
// reported as such, never hidden; the label is "<system> <status>"),
// backward_error (solvers.hpp), residual |Aq - b|/|b|, normal_residual
// |A^T(Aq - b)|/|A^T b|, setup_s / solve_s (compute / solve), nonzeros,
// peak_heap_bytes (malloc only: PETSc's, hypre's and MUMPS's allocations
// through their own pools may be missed).
//
// Sizes are capped per solver (kMaxSize below) so that one solve stays
// within about kSolveBudgetSeconds on 2 cores; the README lists which solver
// reaches which N. PETSc runs on one rank here (no mpirun).
//
// Run: build/<dir>/benchmarks/bench_solvers --benchmark_filter='Solve2D/petsc'
#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <algorithm>
#include <chrono>
#include <functional>
#include <map>
#include <string>

#include "support/bench_main.hpp"
#include "support/heap_meter.hpp"
#include "support/mirror_problem.hpp"
#include "support/projection_problem.hpp"

namespace sphv::bench {
namespace {

/// About how long one solve may take at the largest size a solver runs
/// (seconds, 2 cores): keeps the whole runner within its 15-minute budget.
constexpr double kSolveBudgetSeconds = 3.0;

/// Largest N per solver and dimension within kSolveBudgetSeconds (2-core VM,
/// README "Performance"):
///   cgnr, petsc-lsqr, gauss-seidel-normal, bicgstab, gmres: 1024 (2D), 512
///     (3D). Unpreconditioned least squares needs ~cond(A) iterations
///     (327683 for cgnr at N = 10^4 on the band system); ILUT's setup and the
///     left null vector's LU dominate the Krylov-ILUT solvers beyond.
///   gauss-seidel, spqr, cg, petsc-cg-hypre: 10^4 (2D). Gauss-Seidel stops
///     at its 5000 sweeps; SPQR needs ~1.9 GB at 10^5; the cg solvers
///     refuse at once.
///   cholmod, petsc-mumps, the AMG solvers and the Eigen peers: 10^5 (2D),
///     32768 (3D, where factors fill in faster). No solver runs this
///     family at 10^6: the direct factors would need tens of GB, and AMG
///     fails on the band rows. The mirrored family below runs the AMG
///     solvers at 10^6 in 2D (10-15 s each).
std::int64_t max_size(std::string_view solver, int dim) {
  static const std::map<std::string_view, std::int64_t> k2 = {
      {"cholmod", 99856},          {"petsc-mumps", 99856},       {"petsc-gmres-hypre", 99856},
      {"petsc-gmres-gamg", 99856}, {"auto", 99856},              {"eigen-ldlt-normal", 99856},
      {"eigen-sparselu-projected", 99856},                       {"gauss-seidel", 10000},
      {"spqr", 10000},             {"cg", 10000},                {"petsc-cg-hypre", 10000},
  };
  static const std::map<std::string_view, std::int64_t> k3 = {
      {"cholmod", 32768},          {"petsc-mumps", 32768},       {"petsc-gmres-hypre", 32768},
      {"petsc-gmres-gamg", 32768}, {"auto", 32768},              {"gauss-seidel", 4096},
      {"spqr", 4096},              {"cg", 4096},                 {"petsc-cg-hypre", 4096},
  };
  const auto& k = dim == 2 ? k2 : k3;
  const auto it = k.find(solver);
  return it != k.end() ? it->second : (dim == 2 ? 1024 : 512);
}

/// The system a solver is for (file comment): the M-matrix for AMG and
/// Gauss-Seidel, the thesis's band system for everything else.
bool wants_m_matrix(std::string_view solver) {
  return solver == "petsc-gmres-hypre" || solver == "petsc-gmres-gamg" || solver == "gauss-seidel";
}

struct Solution {
  Eigen::VectorXd q;
  int iterations = 0;
  bool converged = false;
  std::string status;  ///< the solver's status name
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

template <int D>
void run_solver(benchmark::State& state, const SolveFn& solve, bool m_matrix) {
  const auto n = state.range(0);
  const ProjectionProblem<D>& pp =
      m_matrix ? projection_problem<D>(n, LaplacianFormula::Brookshaw, /*banded=*/false)
               : projection_problem<D>(n);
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
  state.SetLabel(std::string(m_matrix ? "m-matrix " : "band ") + sol.status);
  state.counters["iterations"] = sol.iterations;
  state.counters["converged"] = sol.converged ? 1.0 : 0.0;
  state.counters["backward_error"] = normal_equations_backward_error(A, b, sol.q);
  state.counters["residual"] = res.norm() / b.norm();
  state.counters["normal_residual"] = (A.transpose() * res).norm() / Atb.norm();
  state.counters["setup_s"] = sol.setup_s;
  state.counters["solve_s"] = sol.solve_s;
  state.counters["nonzeros"] = static_cast<double>(A.nonZeros());
  state.counters["peak_heap_bytes"] = peak;
}

template <int D>
void add(const Config& cfg, const std::string& name, SolveFn fn, bool m_matrix) {
  const std::string family = std::string(D == 2 ? "Solve2D/" : "Solve3D/") + name;
  auto* b = benchmark::RegisterBenchmark(family_name(cfg, family).c_str(), [fn, m_matrix](benchmark::State& s) {
    run_solver<D>(s, fn, m_matrix);
  });
  std::vector<std::int64_t> sizes;
  const std::int64_t cap = cfg.max_n > 0 ? cfg.max_n : max_size(name, D);
  const auto all = D == 2 ? std::vector<std::int64_t>{1024, 10000, 99856, 1000000}
                          : std::vector<std::int64_t>{512, 4096, 32768, 97336};
  for (std::int64_t n : all)
    if (n <= cap) sizes.push_back(n);
  // Smoke sizes: 16^2, and 8^3 (a 4^3 fluid block inside the 3D band).
  configure(b, cfg, sizes, {D == 2 ? 256 : 512});
  b->Unit(benchmark::kSecond);
}

template <int D>
void register_dimension(const Config& cfg) {
  for (std::string_view name : solver_names())
    add<D>(cfg, std::string(name),
           [name](const SparseMatrixR& A, const Eigen::VectorXd& b) { return registry_solve(name, A, b); },
           wants_m_matrix(name));
}

// ---- the projection at scale: mirror vs band (docs/method.md §8) -----------

/// Largest fluid N per "<boundary>-<solver>" family and dimension: AMG on the
/// mirror reaches 10^6 in 2D within about 10 s (the target of docs/method.md
/// §8's table); the direct solvers on either system stop at 10^5 (2D, N^1.5
/// fill-in) and 46^3 (3D); AMG in 3D at 46^3 here (10^6 in 3D, 31 s with
/// GAMG, with --sphv_max_n=1000000 or scripts/solver-table.sh).
std::int64_t scale_max_size(const std::string& family, int dim) {
  const bool amg = family.find("hypre") != std::string::npos || family.find("gamg") != std::string::npos;
  if (dim == 2) return amg && family.rfind("mirror-", 0) == 0 ? 1000000 : 99856;
  return 97336;
}

struct Projected {
  Solution sol;
  double assembly_s = 0.0;
  std::size_t unknowns = 0, nonzeros = 0;
  double backward_error = 0.0, residual = 0.0, normal_residual = 0.0;
};

template <int D>
Projected project_once(const MirrorProblem<D>& mp, BoundaryTreatment boundary, const std::string& solver,
                       bool measure) {
  const auto& d = mp.system.discretization();
  const auto t0 = std::chrono::steady_clock::now();
  const ProjectionScheme scheme = thesis_scheme(LaplacianFormula::Brookshaw);
  ProjectionSystem sys;
  if (boundary == BoundaryTreatment::Mirror) {
    const MirrorMap map = build_mirror_map(d, std::span<const double>(mp.mirror));
    sys = assemble_mirrored_projection(scheme, d, std::span<const Vec<D>>(mp.w), map);
  } else {
    sys = assemble_projection(scheme, d, std::span<const Vec<D>>(mp.w));
  }
  Projected p;
  p.assembly_s = seconds_between(t0, std::chrono::steady_clock::now());
  p.sol = registry_solve(solver, sys.A, sys.b);
  p.unknowns = static_cast<std::size_t>(sys.A.rows());
  p.nonzeros = static_cast<std::size_t>(sys.A.nonZeros());
  if (!measure) return p;  // the timed runs: assembly + setup + solve only
  p.backward_error = normal_equations_backward_error(sys.A, sys.b, p.sol.q);
  const Eigen::VectorXd res = sys.A * p.sol.q - sys.b;
  p.residual = res.norm() / sys.b.norm();
  p.normal_residual = (sys.A.transpose() * res).norm() / (sys.A.transpose() * sys.b).norm();
  return p;
}

template <int D>
void run_projection(benchmark::State& state, BoundaryTreatment boundary, const std::string& solver) {
  const MirrorProblem<D>& mp = mirror_problem<D>(state.range(0));
  Projected p;
  const double peak = peak_extra_heap_bytes([&] { p = project_once(mp, boundary, solver, true); });
  // The times reported are the last timed run's: the first call also pays
  // for PETSc's start-up (seconds) and the heap meter.
  Projected last = p;
  for (auto _ : state) {
    last = project_once(mp, boundary, solver, false);
    benchmark::DoNotOptimize(last.sol.q.data());
  }
  state.SetComplexityN(state.range(0));
  state.SetLabel(std::string(boundary_name(boundary)) + " " + p.sol.status);
  state.counters["iterations"] = p.sol.iterations;
  state.counters["converged"] = p.sol.converged ? 1.0 : 0.0;
  state.counters["backward_error"] = p.backward_error;
  state.counters["residual"] = p.residual;
  state.counters["normal_residual"] = p.normal_residual;
  state.counters["assembly_s"] = last.assembly_s;
  state.counters["setup_s"] = last.sol.setup_s;
  state.counters["solve_s"] = last.sol.solve_s;
  state.counters["unknowns"] = static_cast<double>(p.unknowns);
  state.counters["nonzeros"] = static_cast<double>(p.nonzeros);
  state.counters["peak_heap_bytes"] = peak;
}

template <int D>
void add_projection(const Config& cfg, BoundaryTreatment boundary, const std::string& solver) {
  const std::string name = std::string(boundary_name(boundary)) + "-" + solver;
  const std::string family = std::string(D == 2 ? "Solve2D/" : "Solve3D/") + name;
  auto* b = benchmark::RegisterBenchmark(family_name(cfg, family).c_str(),
                                         [boundary, solver](benchmark::State& s) {
                                           run_projection<D>(s, boundary, solver);
                                         });
  const std::int64_t cap = cfg.max_n > 0 ? cfg.max_n : scale_max_size(name, D);
  const auto all = D == 2 ? std::vector<std::int64_t>{10000, 99856, 1000000}
                          : std::vector<std::int64_t>{10648, 97336, 1000000};
  std::vector<std::int64_t> sizes;
  for (std::int64_t n : all)
    if (n <= cap) sizes.push_back(n);
  // Smoke: 32^2 and 8^3 fluid particles.
  configure(b, cfg, sizes, {D == 2 ? 1024 : 512});
  b->Unit(benchmark::kSecond);
}

template <int D>
void register_scale(const Config& cfg) {
  const auto names = solver_names();
  auto have = [&](std::string_view s) { return std::find(names.begin(), names.end(), s) != names.end(); };
  for (const char* s : {"petsc-gmres-hypre", "petsc-gmres-gamg", "petsc-mumps", "cholmod"})
    if (have(s)) add_projection<D>(cfg, BoundaryTreatment::Mirror, s);
  for (const char* s : {"cholmod", "petsc-mumps"})
    if (have(s)) add_projection<D>(cfg, BoundaryTreatment::Band, s);
}

}  // namespace

void register_benchmarks(const Config& cfg) {
  register_dimension<2>(cfg);
  register_dimension<3>(cfg);
  register_scale<2>(cfg);
  register_scale<3>(cfg);
  add<2>(cfg, "eigen-ldlt-normal", eigen_ldlt_normal, false);
  add<2>(cfg, "eigen-sparselu-projected", eigen_sparselu_projected, false);
}

}  // namespace sphv::bench
