// The solvers' q does not depend on the OpenMP thread count, bit for bit
// (style: deterministic results). Two things could break it and are
// checked here on a 3D system large enough to reach both:
//  - cgnr's products with A and A^T run row-parallel in Eigen above 20 000
//    non-zeros (solver_cgnr.cpp: A^T is stored for that);
//  - SPQR and CHOLMOD call the system's BLAS, and OpenBLAS's threaded
//    level-3 routines round differently at different thread counts
//    (sphv/blas.hpp: the solvers run it on one thread, SerialBlasScope).
//    Without that, with OpenBLAS installed, spqr's and cholmod's q differed
//    between 1 and 2 threads.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <string>

#include "projection_test_support.hpp"
#include "sphv/blas.hpp"
#include "sphv/solvers.hpp"

namespace sphv {
namespace {

/// A 3D jittered set with its band, 10 x 10 x 10 cells: large enough for
/// Eigen's parallel sparse products (TheSystemReachesTheParallelPaths) and
/// for OpenBLAS's threads (without SerialBlasScope its spqr and cholmod q
/// differed between 1 and 2 threads).
const SparseMatrixR& large_3d_system(Eigen::VectorXd& b) {
  static Eigen::VectorXd rhs;
  static const SparseMatrixR A = [] {
    const auto s = test::jittered_case<3>(KernelType::WendlandC2, 10);
    auto sys = assemble_projection(LaplacianFormula::Difference, *s.d, std::span<const Vec<3>>(s.w));
    rhs = sys.b;
    return std::move(sys.A);
  }();
  b = rhs;
  return A;
}

Eigen::VectorXd solve_on(int threads, const std::string& solver, const SolverOptions& opt) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  Eigen::VectorXd b;
  const SparseMatrixR& A = large_3d_system(b);
  auto s = make_solver(solver, opt);
  s->compute(A);
  Eigen::VectorXd q = s->solve(b);
  omp_set_num_threads(saved);
  return q;
}

bool same_bits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), static_cast<std::size_t>(a.size()) * sizeof(double)) == 0;
}

TEST(SolverThreads, TheSystemReachesTheParallelPaths) {
  Eigen::VectorXd b;
  const SparseMatrixR& A = large_3d_system(b);
  EXPECT_GT(A.nonZeros(), 20000) << "below Eigen's threshold for a parallel sparse product";
  EXPECT_GT(A.rows(), 1500);
}

TEST(SolverThreads, EverySolverOfTheStudyGivesTheSameBitsOnOneAndTwoThreads) {
  // cgnr: 300 iterations are enough to exercise every product (q need not
  // converge for its bits to be compared).
  SolverOptions cgnr_opt;
  cgnr_opt.max_iterations = 300;
  for (const auto& [name, opt] : {std::pair<std::string, SolverOptions>{"cgnr", cgnr_opt},
                                  std::pair<std::string, SolverOptions>{"spqr", {}},
                                  std::pair<std::string, SolverOptions>{"cholmod", {}}}) {
    const Eigen::VectorXd q1 = solve_on(1, name, opt);
    const Eigen::VectorXd q2 = solve_on(2, name, opt);
    ASSERT_GT(q1.norm(), 0.0) << name;
    EXPECT_TRUE(same_bits(q1, q2)) << name << ": q differs between 1 and 2 threads by "
                                   << (q1 - q2).cwiseAbs().maxCoeff() << " (blas " << blas_library() << ")";
  }
}

TEST(SolverThreads, ABlasSolverLeavesTheCallersThreadCount) {
  // OpenBLAS's OpenMP build sets omp_set_num_threads when told its thread
  // count: a solver must not leave sphv's own loops on one thread after it.
  const int saved = omp_get_max_threads();
  omp_set_num_threads(2);
  {
    const SerialBlasScope serial;
    EXPECT_EQ(omp_get_max_threads(), 1);
  }
  EXPECT_EQ(omp_get_max_threads(), 2);
  Eigen::VectorXd b;
  const SparseMatrixR& A = large_3d_system(b);
  for (const char* name : {"spqr", "cholmod"}) {
    auto s = make_solver(name);
    s->compute(A);
    EXPECT_EQ(omp_get_max_threads(), 2) << name << " compute";
    (void)s->solve(b);
    EXPECT_EQ(omp_get_max_threads(), 2) << name << " solve";
  }
  omp_set_num_threads(saved);
}

TEST(SolverThreads, TheBlasInUseIsAFileOnThisMachine) {
  // SuiteSparse links the BLAS, so one is loaded in every sphv process.
  const std::string blas = blas_library();
  ASSERT_FALSE(blas.empty());
  EXPECT_TRUE(std::filesystem::exists(blas)) << blas;
  EXPECT_NE(blas.find("blas"), std::string::npos) << blas;
}

}  // namespace
}  // namespace sphv
