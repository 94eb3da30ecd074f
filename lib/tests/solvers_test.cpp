// Every solver of the registry through one checking function (Eigen's test
// style), driven by a table of what each solver must do on which system
// (solver_test_systems.hpp). A registered solver missing from the table
// fails the test: a new solver cannot go untested.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>

#include "solver_test_systems.hpp"
#include "sphv/parallel.hpp"

namespace sphv {
namespace {

using test::System;

/// Agreement required with the reference solution: the projection's
/// accuracy target (1e-6 relative, 2-norm).
constexpr double kAgreement = 1e-6;

/// What one solver must do. Systems in none of the lists are still solved:
/// the report must be consistent, and a claimed convergence must agree with
/// the reference within kAgreement.
struct Expectation {
  /// Tolerance the tests solve to. The default where that implies
  /// kAgreement; tighter for the unpreconditioned least-squares methods,
  /// whose backward error does not bound q's error (solvers.hpp): cgnr at
  /// 1e-13 is 4e-6 off on the thesis's case, at 1e-15 2e-7.
  double tolerance = kDefaultSolverTolerance;
  std::set<std::string> converges;  ///< must converge and agree with q_ref
  std::set<std::string> refuses;    ///< compute() must refuse: InvalidInput
  std::set<std::string> fails;      ///< must not claim success, and must say why
  int max_iterations = 0;
};

const std::set<std::string> kBand = {"thesis/difference",      "thesis/brookshaw",
                                     "jittered-2d/difference", "jittered-2d/brookshaw",
                                     "jittered-3d/difference", "jittered-3d/brookshaw"};
const std::set<std::string> kMMatrix = {"periodic/brookshaw", "periodic-jittered/brookshaw",
                                        "consistent/periodic", "consistent/periodic-jittered"};
const std::set<std::string> kSymmetric = {"periodic/brookshaw", "consistent/periodic"};

/// Symmetric, non-zero diagonals, off-diagonals of both signs: not an M-matrix.
const std::set<std::string> kMixedSigns = {"periodic/difference"};

std::set<std::string> all_systems() {
  std::set<std::string> s = kBand;
  s.insert(kMMatrix.begin(), kMMatrix.end());
  s.insert(kMixedSigns.begin(), kMixedSigns.end());
  return s;
}
std::set<std::string> minus(std::set<std::string> a, const std::set<std::string>& b) {
  for (const auto& x : b) a.erase(x);
  return a;
}

/// Sweeps the Gauss-Seidel tests allow on the systems they need not solve.
constexpr int kTestSweeps = 200;

const std::map<std::string, Expectation>& expectations() {
  static const std::map<std::string, Expectation> table = [] {
    std::map<std::string, Expectation> t;
    t["auto"] = {kDefaultSolverTolerance, all_systems(), {}, {}};
    t["cgnr"] = {1e-15, all_systems(), {}, {}};
    t["cholmod"] = {kDefaultSolverTolerance, all_systems(), {}, {}};
    t["spqr"] = {kDefaultSolverTolerance, all_systems(), {}, {}};
    t["petsc-mumps"] = {kDefaultSolverTolerance, all_systems(), {}, {}};
    t["petsc-lsqr"] = {1e-15, all_systems(), {}, {}};
    // Gauss-Seidel on A converges on M-matrix rows (weakly diagonally
    // dominant, irreducible) with b' consistent; the band rows have zero
    // diagonals (thesis, jittered), refused at compute().
    t["gauss-seidel"] = {kDefaultSolverTolerance, kMMatrix, {}, kBand};
    // On the normal equations it converges for any A, at cond(A)^2's rate:
    // the small consistent M-matrix systems within the default 5000 sweeps.
    t["gauss-seidel-normal"] = {kDefaultSolverTolerance, {"consistent/periodic", "consistent/periodic-jittered"}, {}, {}};
    t["bicgstab"] = {kDefaultSolverTolerance, kMMatrix, {}, {}};
    t["gmres"] = {kDefaultSolverTolerance, kMMatrix, {}, {}};
    t["cg"] = {kDefaultSolverTolerance, kSymmetric, minus(minus(all_systems(), kSymmetric), kMixedSigns), {}};
    // AMG fails (never success) on the band rows.
    // The periodic difference rows are no M-matrix, but each diagonal outweighs
    // its row's same-sign couplings (auto's rule, solver_auto.cpp): AMG converges.
    std::set<std::string> amg = kMMatrix;
    amg.insert(kMixedSigns.begin(), kMixedSigns.end());
    std::set<std::string> symmetric_amg = kSymmetric;
    symmetric_amg.insert(kMixedSigns.begin(), kMixedSigns.end());
    t["petsc-gmres-hypre"] = {kDefaultSolverTolerance, amg, {}, kBand};
    t["petsc-gmres-gamg"] = {kDefaultSolverTolerance, amg, {}, kBand};
    t["petsc-cg-hypre"] = {kDefaultSolverTolerance, symmetric_amg, minus(all_systems(), symmetric_amg), {}};
    return t;
  }();
  return table;
}

/// Systems where the warm-start checks re-solve from a perturbed guess (two
/// are enough; each re-solve costs cgnr thousands of iterations).
const std::set<std::string> kWarmResolve = {"thesis/brookshaw", "consistent/periodic-jittered"};
/// A 1 = 0 holds to rounding only: a shift by c changes A q by ~1e-16 |A| c,
/// which a tolerance below this is not above.
constexpr double kShiftCheckTolerance = 1e-13;

/// solve_with_guess after a converged solve q: from q itself nothing is
/// solved (guess_accepted, 0 iterations, q returned as is); from q shifted
/// by a constant (the null space) likewise; a guess that misses converges
/// again, to the same tolerance.
void check_warm_start(Solver& solver, const System& sys, const Eigen::VectorXd& q) {
  Eigen::VectorXd again = solver.solve_with_guess(sys.b, q);
  EXPECT_TRUE(solver.report().guess_accepted);
  EXPECT_TRUE(solver.report().converged);
  EXPECT_EQ(solver.report().iterations, 0);
  EXPECT_EQ(again, q);
  const double scale = q.cwiseAbs().maxCoeff();
  if (solver.options().tolerance >= kShiftCheckTolerance) {
    solver.solve_with_guess(sys.b, (q.array() + scale).matrix());
    EXPECT_TRUE(solver.report().guess_accepted) << "a constant shift is no error (A 1 = 0)";
  }
  if (!kWarmResolve.count(sys.name)) return;
  const Eigen::VectorXd off = q + 1e-3 * scale * Eigen::VectorXd::LinSpaced(q.size(), -1.0, 1.0);
  solver.solve_with_guess(sys.b, off);
  EXPECT_FALSE(solver.report().guess_accepted);
  EXPECT_TRUE(solver.report().converged) << solver.report().message;
  EXPECT_LE(solver.report().measured, solver.options().tolerance);
}

/// The shared check: a consistent report on every system, the right answer
/// whenever converged, and the table's expectation.
void check_solver(const std::string& name, const Expectation& e, const System& sys) {
  SCOPED_TRACE(name + " on " + sys.name);
  const bool must_converge = e.converges.count(sys.name) > 0;
  const bool must_refuse = e.refuses.count(sys.name) > 0;
  const bool must_fail = e.fails.count(sys.name) > 0;
  auto solver = make_solver(name);
  const int cap = must_converge || e.max_iterations > 0 ? e.max_iterations
                  : (name.rfind("gauss-seidel", 0) == 0 ? kTestSweeps : 0);
  solver->setTolerance(e.tolerance).setMaxIterations(cap);
  solver->compute(sys.A);
  Eigen::VectorXd q = solver->solve(sys.b);
  const SolverReport& r = solver->report();
  ASSERT_EQ(q.size(), sys.b.size());
  EXPECT_FALSE(r.solver.empty());
  if (name != "auto") {
    EXPECT_EQ(r.solver, name);
  }
  EXPECT_EQ(r.converged, r.status == SolverStatus::Success);
  EXPECT_EQ(r.converged, solver->info() == SolverStatus::Success);
  EXPECT_EQ(r.residual_history.size(), r.measure_history.size());
  EXPECT_GE(r.iterations, 0);
  EXPECT_GE(r.setup_seconds, 0.0);
  EXPECT_GE(r.solve_seconds, 0.0);
  if (must_converge) {
    EXPECT_TRUE(r.converged) << status_name(r.status) << ": " << r.message;
  }
  if (must_refuse) {
    EXPECT_EQ(r.status, SolverStatus::InvalidInput) << r.message;
  }
  if (must_fail) {
    EXPECT_FALSE(r.converged) << "claimed success on " << sys.name;
  }
  if (!r.converged) {
    EXPECT_FALSE(r.message.empty()) << "a failure must say why";
    return;
  }
  EXPECT_LE(r.measured, e.tolerance);
  EXPECT_FALSE(r.memory_method.empty());
  // The base class's measurement is the truth: recompute it here.
  const Eigen::VectorXd res = sys.A * q - sys.b;
  EXPECT_NEAR(r.residual, res.norm() / sys.b.norm(), 1e-12);
  EXPECT_NEAR(r.normal_residual, (sys.A.transpose() * res).norm() / (sys.A.transpose() * sys.b).norm(),
              1e-12);
  check_warm_start(*solver, sys, q);
  test::remove_mean(q, sys.fluid);
  EXPECT_LE((q - sys.q_ref).norm(), kAgreement * sys.q_ref.norm())
      << "relative difference " << (q - sys.q_ref).norm() / sys.q_ref.norm();
}

/// The table covers every registered solver (and names no system that does not exist).
TEST(Solvers, EveryRegisteredSolverHasExpectations) {
  for (auto n : solver_names()) {
    EXPECT_TRUE(expectations().count(std::string(n))) << "solver " << n << " has no expectations in solvers_test.cpp";
    EXPECT_FALSE(solver_description(n).empty()) << n;
  }
  for (const auto& [name, e] : expectations())
    for (const auto* list : {&e.converges, &e.refuses, &e.fails})
      for (const auto& s : *list) EXPECT_NO_THROW(test::test_system(s)) << name << ": " << s;
  EXPECT_THROW(make_solver("no-such-solver"), std::invalid_argument);
  EXPECT_THROW(make_solver("cgnr")->setTolerance(0.0), std::invalid_argument);
}

class EverySolver : public ::testing::TestWithParam<std::string> {};

TEST_P(EverySolver, MeetsItsExpectationsOnEverySystem) {
  const std::string name = GetParam();
  const auto it = expectations().find(name);
  ASSERT_NE(it, expectations().end()) << name << " has no expectations";
  for (const auto& s : test::test_systems()) check_solver(name, it->second, s);
}

std::vector<std::string> registered() {
  std::vector<std::string> v;
  for (auto n : solver_names()) v.emplace_back(n);
  return v;
}

INSTANTIATE_TEST_SUITE_P(Registry, EverySolver, ::testing::ValuesIn(registered()),
                         [](const auto& info) {
                           std::string s = info.param;
                           std::replace(s.begin(), s.end(), '-', '_');
                           return s;
                         });

/// The matrices the tests rely on are what their names say.
TEST(SolverTestSystems, HaveTheStatedStructure) {
  for (const auto& name : kSymmetric) EXPECT_LE(relative_asymmetry(test::test_system(name).A), 1e-14) << name;
  EXPECT_GT(relative_asymmetry(test::test_system("periodic-jittered/brookshaw").A), 1e-6);
  for (const auto& name : kMMatrix) EXPECT_TRUE(inspect_rows(test::test_system(name).A).m_matrix_like()) << name;
  for (const auto& name : kBand) EXPECT_FALSE(inspect_rows(test::test_system(name).A).m_matrix_like()) << name;
  for (const auto& name : kMMatrix) EXPECT_EQ(inspect_rows(test::test_system(name).A).same_sign_ratio, 0.0) << name;
  const RowStructure mixed = inspect_rows(test::test_system("periodic/difference").A);
  EXPECT_TRUE(mixed.symmetric);
  EXPECT_EQ(mixed.zero_diagonal, 0);
  EXPECT_GT(mixed.mixed_sign, 0);
  // Not an M-matrix, yet every diagonal outweighs its row's same-sign
  // off-diagonals (0.445 measured): AMG converges here (PetscSolvers tests).
  EXPECT_GT(mixed.same_sign_ratio, 0.1);
  EXPECT_LT(mixed.same_sign_ratio, 1.0);
  EXPECT_TRUE(mixed.amg_suitable());
  // Every band system has rows AMG cannot take: zero diagonals, or (jittered
  // sets) diagonals far below their same-sign couplings (ratio 2e3 and more).
  for (const auto& name : kBand) {
    const RowStructure band = inspect_rows(test::test_system(name).A);
    EXPECT_FALSE(band.amg_suitable()) << name;
    EXPECT_GT(band.zero_diagonal + band.outweighed, 0) << name;
  }
  EXPECT_GT(inspect_rows(test::test_system("jittered-2d/difference").A).same_sign_ratio, 100.0);
  // The band's Neumann rows: a fifth to a third with a zero diagonal
  // (docs/method.md §8; 80 of the thesis case's 368 band rows at h/dx = 3.8).
  const System& thesis = test::test_system("thesis/difference");
  const RowStructure rows = inspect_rows(thesis.A);
  const auto band = static_cast<long>(std::count(thesis.fluid.begin(), thesis.fluid.end(), 0));
  EXPECT_GE(rows.zero_diagonal * 5, band) << "of " << band << " band rows";
  EXPECT_LT(rows.zero_diagonal, band / 2) << "of " << band << " band rows";
}

/// cgnr's documented limitation (solver_description, `sphv project --help`):
/// at the default tolerance it reports convergence on the thesis's case with
/// Brookshaw rows while its q is far from the least-squares q.
TEST(Solvers, CgnrAtTheDefaultToleranceIsConvergedButInaccurate) {
  const System& s = test::test_system("thesis/brookshaw");
  auto cgnr = make_solver("cgnr");
  cgnr->compute(s.A);
  Eigen::VectorXd q = cgnr->solve(s.b);
  ASSERT_TRUE(cgnr->report().converged) << cgnr->report().message;
  test::remove_mean(q, s.fluid);
  const double max_rel = (q - s.q_ref).cwiseAbs().maxCoeff() / s.q_ref.cwiseAbs().maxCoeff();
  // Where CG stops on this ill-conditioned system (smallest singular value ~1e-5 of the
  // largest) depends on rounding in A: entries changed in their last bits (sphv 0.2's
  // per-loop kernel dispatch) moved this error from 20% to 2.6%. The documented fact is the
  // order of magnitude: converged, yet q is off by percents, far above what a 1e-12
  // tolerance suggests (crosscheck.projection solves at 1e-15 instead).
  EXPECT_GT(max_rel, 1e-2) << "the documented percent-level error has changed: update solver_description(\"cgnr\")";
  EXPECT_LT(max_rel, 0.3) << "the documented percent-level error has changed: update solver_description(\"cgnr\")";
}

/// Each branch of auto's selector (solvers.hpp choose_solver), and the
/// solver it then runs: small -> cholmod; large with M-matrix-like rows, or
/// rows whose diagonals outweigh their same-sign couplings -> AMG (CG for
/// symmetric rows); large band rows -> a direct solver.
TEST(AutoSolver, ChoosesByTheSizeAndTheRowsAndSaysWhy) {
  AutoPolicy small_limit;
  small_limit.direct_unknowns = 10;  // every test system counts as large
  struct Branch {
    const char* system;
    AutoPolicy policy;
    std::string solver, reason;
  };
  const bool petsc = petsc_available();
  const Branch branches[] = {
      {"thesis/difference", AutoPolicy{}, "cholmod", "direct factorisation"},
      {"periodic-jittered/brookshaw", AutoPolicy{}, "cholmod", "direct factorisation"},
      {"periodic-jittered/brookshaw", small_limit, petsc ? "petsc-gmres-gamg" : "cholmod",
       petsc ? "M-matrix-like" : "without PETSc"},
      {"periodic/brookshaw", small_limit, petsc ? "petsc-cg-hypre" : "cholmod",
       petsc ? "symmetric" : "without PETSc"},
      {"thesis/difference", small_limit, petsc ? "petsc-mumps" : "cholmod", "zero diagonal"},
      {"jittered-2d/difference", small_limit, petsc ? "petsc-mumps" : "cholmod", "outweigh it"},
      {"periodic/difference", small_limit, petsc ? "petsc-cg-hypre" : "cholmod",
       petsc ? "none is outweighed" : "without PETSc"},
  };
  for (const Branch& b : branches) {
    SCOPED_TRACE(std::string(b.system) + " with direct_unknowns " + std::to_string(b.policy.direct_unknowns));
    const System& sys = test::test_system(b.system);
    const SolverChoice c = choose_solver(sys.A, b.policy);
    ASSERT_FALSE(c.candidates.empty());
    EXPECT_EQ(c.candidates.front(), b.solver);
    EXPECT_NE(c.reason.find(b.reason), std::string::npos) << c.reason;
    auto solver = make_auto_solver(b.policy);
    solver->compute(sys.A);
    Eigen::VectorXd q = solver->solve(sys.b);
    EXPECT_TRUE(solver->report().converged) << solver->report().message;
    EXPECT_EQ(solver->report().solver, b.solver);
    EXPECT_NE(solver->report().selection.find(c.reason), std::string::npos) << solver->report().selection;
    test::remove_mean(q, sys.fluid);
    EXPECT_LE((q - sys.q_ref).norm(), kAgreement * sys.q_ref.norm());
  }
}

}  // namespace
}  // namespace sphv
