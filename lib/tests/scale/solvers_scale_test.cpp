// Every solver's DEFAULT tolerance and iteration cap at the sizes users run
// (solvers.hpp: the backward error a solver can meet at any size): N = 10^4
// in the quick suite (SolversAt1e4, label unit), N = 10^5 in the slow one
// (SolversAt1e5, label slow). The systems (docs/method.md §4, §8), all
// Brookshaw rows, Wendland C2, a smooth w:
//   band      the thesis's formulation: jittered (0.1 dx) fluid, h = 2 dx,
//             boundary band of width h (Neumann rows, a fifth with a zero
//             diagonal): N = (n + 4)^2;
//   fluid     the same fluid without a band (an M-matrix, non-symmetric);
//   periodic  a periodic lattice, h = 3 dx (a symmetric M-matrix).
// What each solver must do there is a table; a registered solver missing
// from it fails. Measured on a loaded 2-core VM (load ~9), N = 10^4:
// cholmod 2 refinement steps, BE 2e-17, 1 s; petsc-mumps BE 8e-17, 1.3 s;
// bicgstab/gmres + ILUT 15/20 iterations; hypre 10 and GAMG 19 iterations
// on `fluid`; cgnr 7744 iterations on `fluid` but 327683 (231 s) on `band`;
// Gauss-Seidel diverges on `band` and stagnates at 6e-6 on `fluid`.
// N = 10^5, band: cholmod BE 1.6e-17 in 15 s, petsc-mumps 7e-17 in 5 s,
// gmres 263 iterations (60 s, mostly the left null vector's LU and ILUT),
// spqr 66 s and 2 GB.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "../projection_test_support.hpp"
#include "../solver_test_systems.hpp"
#include "sphv/parallel.hpp"

namespace sphv {
namespace {

enum class Kind { Band, Fluid, Periodic };

struct Big {
  SparseMatrixR A;
  Eigen::VectorXd b;
};

/// Fluid cells per side for about `n` unknowns.
int side_for(long n, Kind k) {
  const int s = static_cast<int>(std::lround(std::sqrt(static_cast<double>(n))));
  return k == Kind::Band ? s - 4 : s;
}

Big build(long n, Kind kind) {
  const int side = side_for(n, kind);
  Big big;
  if (kind == Kind::Periodic) {
    const test::Setup<2> s = test::periodic_set(side, 0.0);
    auto sys = assemble_projection(LaplacianFormula::Brookshaw, *s.d, std::span<const Vec<2>>(s.w));
    big.A = std::move(sys.A);
    big.b = std::move(sys.b);
    return big;
  }
  LayoutOptions opt;
  opt.dx = 1.0 / side;
  opt.jitter = 0.1;
  opt.seed = 3;
  const double h = 2.0 * opt.dx;
  opt.band_width = kind == Kind::Band ? h : 0.0;
  test::Setup<2> s(make_layout<2>(Box<2>{}, opt, Kernel<2>(KernelType::WendlandC2, h)), KernelType::WendlandC2, h);
  s.w.resize(s.ps.size());
  for (std::size_t i = 0; i < s.ps.size(); ++i) s.w[i] = test::smooth_velocity<2>(s.ps.x[i]);
  auto sys = assemble_projection(LaplacianFormula::Brookshaw, *s.d, std::span<const Vec<2>>(s.w));
  big.A = std::move(sys.A);
  big.b = std::move(sys.b);
  return big;
}

const Big& system(long n, Kind kind) {
  static std::map<std::pair<long, Kind>, Big> cache;
  auto it = cache.find({n, kind});
  if (it == cache.end()) it = cache.emplace(std::make_pair(n, kind), build(n, kind)).first;
  return it->second;
}

enum class Outcome { Converges, Refuses, Fails };

struct Expected {
  Kind kind;
  Outcome outcome;
  long largest = 100000;  ///< the largest N tested (10^4: too slow beyond, see why)
  const char* why = "";
};

/// What each solver does with its defaults, per size class (file comment).
const std::map<std::string, Expected>& table() {
  static const std::map<std::string, Expected> t = {
      {"auto", {Kind::Band, Outcome::Converges}},
      {"cholmod", {Kind::Band, Outcome::Converges}},
      {"spqr", {Kind::Band, Outcome::Converges}},
      {"petsc-mumps", {Kind::Band, Outcome::Converges}},
      {"bicgstab", {Kind::Band, Outcome::Converges, 10000,
                    "breaks down at 10^5 on the band system (NaN after 2138 iterations, 300 s), "
                    "reported as not-converged"}},
      {"gmres", {Kind::Band, Outcome::Converges}},
      {"cg", {Kind::Periodic, Outcome::Converges}},
      {"petsc-cg-hypre", {Kind::Periodic, Outcome::Converges}},
      {"petsc-gmres-hypre", {Kind::Fluid, Outcome::Converges}},
      {"petsc-gmres-gamg", {Kind::Fluid, Outcome::Converges}},
      {"cgnr", {Kind::Fluid, Outcome::Converges, 10000,
                "unpreconditioned, ~cond(A) iterations: it meets the default at 10^5 on `fluid` "
                "after 76495 iterations, 19 minutes (measured once; 327683 iterations at 10^4 "
                "on `band`), too long for the slow suite"}},
      {"petsc-lsqr", {Kind::Fluid, Outcome::Converges, 10000,
                      "as cgnr: 76552 iterations, 19 minutes at 10^5 (measured once)"}},
      {"gauss-seidel", {Kind::Fluid, Outcome::Fails, 10000,
                        "a rate of 1 - O(1/N) per sweep: stagnates at 6e-6 after 5000 sweeps at 10^4"}},
      {"gauss-seidel-normal", {Kind::Fluid, Outcome::Fails, 10000,
                               "cond(A)^2's rate: 1.7e-5 after 5000 sweeps at 10^4"}},
  };
  return t;
}

void check(const std::string& name, long n) {
  const auto it = table().find(name);
  ASSERT_NE(it, table().end()) << "solver " << name << " has no at-scale expectation";
  const Expected& e = it->second;
  if (n > e.largest) GTEST_SKIP() << name << " is not run at N = " << n << ": " << e.why;
  const Big& sys = system(n, e.kind);
  SCOPED_TRACE(name + " at N = " + std::to_string(sys.A.rows()));
  auto solver = make_solver(name);  // every default: tolerance, iterations
  solver->compute(sys.A);
  solver->solve(sys.b);
  const SolverReport& r = solver->report();
  std::cout << name << " N = " << sys.A.rows() << ": " << status_name(r.status) << ", " << r.iterations
            << " iterations, backward error " << r.measured << ", setup " << r.setup_seconds << " s, solve "
            << r.solve_seconds << " s " << r.selection << "\n";
  switch (e.outcome) {
    case Outcome::Converges:
      EXPECT_TRUE(r.converged) << status_name(r.status) << ": " << r.message;
      EXPECT_LE(r.measured, kDefaultSolverTolerance);
      break;
    case Outcome::Refuses:
      EXPECT_EQ(r.status, SolverStatus::InvalidInput);
      break;
    case Outcome::Fails:
      EXPECT_FALSE(r.converged) << "claims convergence: update the table (" << e.why << ")";
      EXPECT_FALSE(r.message.empty());
      break;
  }
}

std::vector<std::string> registered() {
  std::vector<std::string> v;
  for (auto n : solver_names()) v.emplace_back(n);
  return v;
}
std::string test_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string s = info.param;
  for (char& c : s)
    if (c == '-') c = '_';
  return s;
}

class SolversAt1e4 : public ::testing::TestWithParam<std::string> {};
TEST_P(SolversAt1e4, MeetTheirDefaults) { check(GetParam(), 10000); }
INSTANTIATE_TEST_SUITE_P(Registry, SolversAt1e4, ::testing::ValuesIn(registered()), test_name);

class SolversAt1e5 : public ::testing::TestWithParam<std::string> {};
TEST_P(SolversAt1e5, MeetTheirDefaults) { check(GetParam(), 100000); }
INSTANTIATE_TEST_SUITE_P(Registry, SolversAt1e5, ::testing::ValuesIn(registered()), test_name);

/// Auto at 10^5 makes the choices of docs/method.md §8: AMG on the M-matrix,
/// a direct solver on the band rows (AMG would fail there).
TEST(SolversAt1e5Auto, ChoosesAmgOnAnMMatrixAndDirectOnTheBand) {
  if (!petsc_available()) GTEST_SKIP() << "built without PETSc";
  for (const auto& [kind, expected] : {std::pair{Kind::Fluid, "petsc-gmres-gamg"}, std::pair{Kind::Band, "petsc-mumps"}}) {
    const Big& sys = system(100000, kind);
    auto solver = make_solver("auto");
    solver->compute(sys.A);
    solver->solve(sys.b);
    EXPECT_TRUE(solver->report().converged) << solver->report().message;
    EXPECT_EQ(solver->report().solver, expected) << solver->report().selection;
  }
}

}  // namespace
}  // namespace sphv
