// The petsc-* solvers on 1 and 2 MPI ranks (this binary runs under mpiexec,
// see main.cpp): the same answers on every rank, right against the
// references of solver_test_systems.hpp, honest failures on the band rows
// with PETSc's reason, the options string, and the row distribution.
#include <gtest/gtest.h>
#include <mpi.h>

#include <string>
#include <vector>

#include "../../src/petsc/petsc_util.hpp"
#include "../solver_test_systems.hpp"
#include "sphv/parallel.hpp"

namespace sphv {
namespace {

/// The agreement with the reference the serial tests require (solvers_test.cpp).
constexpr double kAgreement = 1e-6;

/// True when every rank holds the same bytes in v (rank 0's copy compared).
bool same_on_every_rank(const Eigen::VectorXd& v) {
  Eigen::VectorXd root = v;
  MPI_Bcast(root.data(), static_cast<int>(root.size()), MPI_DOUBLE, 0, PETSC_COMM_WORLD);
  int same = root == v ? 1 : 0, all = 0;
  MPI_Allreduce(&same, &all, 1, MPI_INT, MPI_MIN, PETSC_COMM_WORLD);
  return all == 1;
}

double relative_error(Eigen::VectorXd q, const test::System& s) {
  test::remove_mean(q, s.fluid);
  return (q - s.q_ref).norm() / s.q_ref.norm();
}

struct Case {
  const char* solver;
  const char* system;
};

TEST(PetscSolvers, SolveOnEveryRankAndAgreeWithTheReference) {
  const Case cases[] = {
      {"petsc-gmres-hypre", "periodic-jittered/brookshaw"}, {"petsc-gmres-hypre", "consistent/periodic-jittered"},
      {"petsc-gmres-gamg", "periodic-jittered/brookshaw"},  {"petsc-gmres-gamg", "consistent/periodic"},
      {"petsc-cg-hypre", "periodic/brookshaw"},             {"petsc-cg-hypre", "consistent/periodic"},
      {"petsc-mumps", "thesis/difference"},                 {"petsc-mumps", "jittered-3d/brookshaw"},
      {"petsc-mumps", "periodic-jittered/brookshaw"},       {"petsc-lsqr", "consistent/periodic"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(std::string(c.solver) + " on " + c.system + " with " + std::to_string(parallel_size()) + " ranks");
    const test::System& s = test::test_system(c.system);
    auto solver = make_solver(c.solver);
    solver->compute(s.A);
    const Eigen::VectorXd q = solver->solve(s.b);
    EXPECT_TRUE(solver->report().converged) << solver->report().message;
    EXPECT_LE(solver->report().measured, kDefaultSolverTolerance);
    EXPECT_LE(relative_error(q, s), kAgreement);
    EXPECT_TRUE(same_on_every_rank(q));
  }
}

/// AMG on the thesis's band rows (a fifth with zero diagonals) must fail with
/// PETSc's reason in words, never claim success (docs/method.md §8).
TEST(PetscSolvers, AmgOnTheBandRowsFailsWithPetscsReason) {
  for (const char* name : {"petsc-gmres-hypre", "petsc-gmres-gamg"})
    for (const char* system : {"thesis/difference", "thesis/brookshaw"}) {
      SCOPED_TRACE(std::string(name) + " on " + system);
      const test::System& s = test::test_system(system);
      auto solver = make_solver(name);
      solver->compute(s.A);
      solver->solve(s.b);
      const SolverReport& r = solver->report();
      EXPECT_FALSE(r.converged);
      EXPECT_NE(r.status, SolverStatus::Success);
      EXPECT_TRUE(r.backend_reason.rfind("DIVERGED_", 0) == 0) << "reason: '" << r.backend_reason << "'";
      EXPECT_NE(r.message.find(r.backend_reason), std::string::npos) << r.message;
    }
}

/// --petsc-options reaches the main KSP: a cap of one iteration makes the
/// solve fail (DIVERGED_ITS), a BoomerAMG option is read, a typo is
/// reported as unused, nonsense is refused, and nothing leaks into the next solver.
TEST(PetscSolvers, TheOptionsStringReachesTheKsp) {
  const test::System& s = test::test_system("periodic-jittered/brookshaw");
  auto run = [&](const std::string& options) {
    SolverOptions o;
    o.petsc_options = options;
    auto solver = make_solver("petsc-gmres-hypre", o);
    solver->compute(s.A);
    solver->solve(s.b);
    return solver->report();
  };
  const SolverReport capped = run("-ksp_max_it 1");
  EXPECT_FALSE(capped.converged);
  EXPECT_EQ(capped.backend_reason, "DIVERGED_ITS");
  const SolverReport tuned = run("-pc_hypre_boomeramg_strong_threshold 0.5");
  EXPECT_TRUE(tuned.converged) << tuned.message;
  EXPECT_EQ(tuned.message.find("never used"), std::string::npos) << tuned.message;
  const SolverReport typo = run("-ksp_max_itt 3");
  EXPECT_TRUE(typo.converged);
  EXPECT_NE(typo.message.find("-ksp_max_itt"), std::string::npos) << typo.message;
  const SolverReport bad = run("-ksp_type no-such-krylov-method");
  EXPECT_FALSE(bad.converged);
  EXPECT_NE(bad.message.find("no-such-krylov-method"), std::string::npos) << bad.message;
  const SolverReport after = run("");
  EXPECT_TRUE(after.converged) << "options leaked into the next solver: " << after.message;
}

/// A PETSc error inside a solve (here: SOR smoothers, which PETSc cannot
/// apply transposed on these rows, in petsc-gmres-gamg's transposed solve for
/// the left null vector) is a status with PETSc's message. The objects PETSc
/// left undefined are let go of, not destroyed (petsc_util.hpp): destroying
/// them crashed in VecDestroy. The next solver works as before. Under
/// LeakSanitizer the abandoned objects are ignored (verification/fuzz/lsan.supp).
TEST(PetscSolvers, AnErrorInsideASolveIsAStatusNotACrash) {
  const test::System& s = test::test_system("periodic-jittered/brookshaw");
  {
    SolverOptions o;
    o.petsc_options = "-mg_levels_ksp_type richardson -mg_levels_pc_type sor";
    auto solver = make_solver("petsc-gmres-gamg", o);
    solver->compute(s.A);
    solver->solve(s.b);
    const SolverReport& r = solver->report();
    EXPECT_FALSE(r.converged);
    EXPECT_EQ(r.status, SolverStatus::NumericalIssue);
    EXPECT_NE(r.message.find("KSPSolveTranspose"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("SOR"), std::string::npos) << r.message;
  }  // the solver and its PETSc objects go here
  auto next = make_solver("petsc-gmres-gamg");
  next->compute(s.A);
  const Eigen::VectorXd q = next->solve(s.b);
  EXPECT_TRUE(next->report().converged) << next->report().message;
  EXPECT_LE(relative_error(q, s), kAgreement);
}

/// auto's fallback: when AMG fails (here capped at one iteration) the
/// direct solver runs, and the report says so.
TEST(PetscSolvers, AutoFallsBackToADirectSolverWhenAmgFails) {
  const test::System& s = test::test_system("periodic-jittered/brookshaw");
  AutoPolicy policy;
  policy.direct_unknowns = 10;  // so that a 256-unknown system counts as large
  SolverOptions o;
  o.petsc_options = "-ksp_max_it 1";
  auto solver = make_auto_solver(policy, o);
  solver->compute(s.A);
  const Eigen::VectorXd q = solver->solve(s.b);
  const SolverReport& r = solver->report();
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_EQ(r.solver, "petsc-mumps");
  EXPECT_NE(r.selection.find("petsc-gmres-gamg did not converge"), std::string::npos) << r.selection;
  EXPECT_LE(relative_error(q, s), kAgreement);
}

/// The seam for distributed assembly (petsc_util.hpp): each rank's rows, as
/// LocalRows, make a PETSc matrix whose product is Eigen's.
TEST(PetscRows, LocalRowsMakeTheSameMatrix) {
  petsc::ensure_initialized();
  const test::System& s = test::test_system("jittered-2d/difference");
  const auto n = static_cast<PetscInt>(s.A.rows());
  const petsc::RowRange range = petsc::row_range(n);
  PetscInt total = 0;
  MPI_Allreduce(&range.local, &total, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD);
  EXPECT_EQ(total, n);
  const petsc::OwnedMat M = petsc::make_matrix(petsc::local_rows(s.A, range, {}, -1, false));
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
  petsc::OwnedVec xv = petsc::to_petsc(x, range), yv = petsc::to_petsc(Eigen::VectorXd::Zero(n), range);
  ASSERT_EQ(MatMult(M, xv, yv), 0);
  const Eigen::VectorXd y = petsc::gather(yv), expected = s.A * x;
  EXPECT_LE((y - expected).norm(), 1e-14 * expected.norm());
}

}  // namespace
}  // namespace sphv
