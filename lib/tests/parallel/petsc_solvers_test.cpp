// The petsc-* solvers on 1 and 2 MPI ranks (this binary runs under mpiexec,
// see main.cpp): the same answers on every rank, right against the
// references of solver_test_systems.hpp, honest failures on the band rows
// with PETSc's reason, the options string, and the row distribution.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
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
    EXPECT_NE(r.message.find("left null vector's solve"), std::string::npos) << r.message;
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

/// This rank's rows of A (parallel_row_block), as the distributed assembly
/// hands them to Solver::compute_rows.
SparseMatrixR share_of(const SparseMatrixR& A, Eigen::Index* first) {
  const RowBlock b = parallel_row_block(static_cast<std::size_t>(A.rows()));
  *first = static_cast<Eigen::Index>(b.first);
  return A.middleRows(*first, static_cast<Eigen::Index>(b.count));
}

/// Distributed rows (Solver::compute_rows) give every PETSc solver and auto
/// the answer of the whole matrix: the same q to rounding (the base class's
/// products and norms are reduced over the ranks in a different order), the
/// same verdict, and the reference's q to kAgreement.
TEST(DistributedRows, EverySolverGivesTheWholeMatrixsAnswer) {
  const Case cases[] = {
      {"petsc-gmres-hypre", "periodic-jittered/brookshaw"}, {"petsc-gmres-gamg", "consistent/periodic"},
      {"petsc-cg-hypre", "periodic/brookshaw"},             {"petsc-mumps", "thesis/difference"},
      {"petsc-mumps", "jittered-3d/brookshaw"},             {"petsc-lsqr", "consistent/periodic"},
      {"auto", "thesis/difference"},                        {"auto", "periodic-jittered/brookshaw"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(std::string(c.solver) + " on " + c.system + " with " + std::to_string(parallel_size()) + " ranks");
    const test::System& s = test::test_system(c.system);
    Eigen::Index first = 0;
    const SparseMatrixR rows = share_of(s.A, &first);
    auto whole = make_solver(c.solver), shared = make_solver(c.solver);
    EXPECT_TRUE(shared->accepts_row_blocks());
    whole->compute(s.A);
    shared->compute_rows(rows, first);
    const Eigen::VectorXd qw = whole->solve(s.b), qs = shared->solve(s.b);
    const SolverReport& r = shared->report();
    EXPECT_TRUE(r.converged) << r.message;
    EXPECT_EQ(r.solver, whole->report().solver);
    EXPECT_LE(r.measured, kDefaultSolverTolerance);
    EXPECT_NEAR(r.matrix_norm, whole->report().matrix_norm, 1e-14 * whole->report().matrix_norm);
    // The residuals |A q - b| / |b| differ by at most |A| |qs - qw| / |b|
    // (triangle inequality, |A|_2 <= matrix_norm) plus the rounding of each
    // evaluation, |fl(A q - b) - (A q - b)| <= k u (|A| |q| + |b|) with k the
    // row length (<= 100 here) and u = 1.1e-16: 1.1e-14 each. On consistent systems
    // (thesis/difference) both residuals ARE rounding, ~1e-15, so a relative
    // comparison of the two says nothing (it failed at 2.4e-15 under ASan).
    const double nb = s.b.norm(), nA = whole->report().matrix_norm;
    EXPECT_LE(std::abs(r.residual - whole->report().residual) * nb,
              nA * (qs - qw).norm() + 2.2e-14 * (nA * qw.norm() + nb));
    EXPECT_LE(relative_error(qs, s), kAgreement);
    EXPECT_LE((qs - qw).norm(), 1e-8 * qw.norm());
    EXPECT_TRUE(same_on_every_rank(qs));
  }
}

/// A solver that needs the whole matrix refuses a rank's share (one rank's
/// share is the whole matrix, which it solves), and a block that is not the
/// rank's share is an error.
TEST(DistributedRows, SolversThatNeedTheWholeMatrixRefuseAShare) {
  const test::System& s = test::test_system("periodic/brookshaw");
  Eigen::Index first = 0;
  const SparseMatrixR rows = share_of(s.A, &first);
  for (const char* name : {"cholmod", "spqr", "cgnr", "gmres"}) {
    SCOPED_TRACE(name);
    auto solver = make_solver(name);
    EXPECT_FALSE(solver->accepts_row_blocks());
    solver->compute_rows(rows, first);
    solver->solve(s.b);
    if (parallel_size() == 1) {
      EXPECT_TRUE(solver->report().converged) << solver->report().message;
    } else {
      EXPECT_EQ(solver->info(), SolverStatus::InvalidInput);
      EXPECT_NE(solver->report().message.find("needs the whole matrix"), std::string::npos)
          << solver->report().message;
    }
  }
  if (parallel_size() > 1) {
    auto solver = make_solver("petsc-mumps");
    EXPECT_THROW(solver->compute_rows(s.A.middleRows(0, 3), 0), std::invalid_argument);
  }
}

/// What auto and petsc-cg-hypre read from the rows, counted over the ranks,
/// is what they read from the whole matrix: the same counts, the largest
/// same-sign ratio and asymmetry (maxima: exact), and gather_rows gives back
/// the whole matrix entry for entry.
TEST(DistributedRows, RowStructureAndGatherAreTheWholeMatrixs) {
  for (const char* name : {"thesis/difference", "periodic/brookshaw", "periodic-jittered/brookshaw",
                           "periodic/difference", "jittered-3d/brookshaw"}) {
    SCOPED_TRACE(name);
    const test::System& s = test::test_system(name);
    Eigen::Index first = 0;
    const SparseMatrixR rows = share_of(s.A, &first);
    const RowStructure w = inspect_rows(s.A), d = inspect_rows(rows, first);
    EXPECT_EQ(d.rows, w.rows);
    EXPECT_EQ(d.zero_diagonal, w.zero_diagonal);
    EXPECT_EQ(d.mixed_sign, w.mixed_sign);
    EXPECT_EQ(d.outweighed, w.outweighed);
    EXPECT_EQ(d.same_sign_ratio, w.same_sign_ratio);
    EXPECT_EQ(d.symmetric, w.symmetric);
    EXPECT_EQ(relative_asymmetry(rows, first), relative_asymmetry(s.A));
    const SparseMatrixR g = gather_rows(rows);
    ASSERT_EQ(g.rows(), s.A.rows());
    ASSERT_EQ(g.nonZeros(), s.A.nonZeros());
    EXPECT_EQ((g - s.A).norm(), 0.0);
  }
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
  const petsc::OwnedMat M = petsc::make_matrix(petsc::local_rows(s.A, range, {}, -1, false, 0));
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
  petsc::OwnedVec xv = petsc::to_petsc(x, range), yv = petsc::to_petsc(Eigen::VectorXd::Zero(n), range);
  ASSERT_EQ(MatMult(M, xv, yv), 0);
  const Eigen::VectorXd y = petsc::gather(yv), expected = s.A * x;
  EXPECT_LE((y - expected).norm(), 1e-14 * expected.norm());
}

}  // namespace
}  // namespace sphv
