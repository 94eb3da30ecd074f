#pragma once
// Internals shared by the solvers (one solver_*.cpp each): the registry
// entries, the iteration defaults, the iterative refinement of the direct
// solvers. Internal to the library.
#include <cstdio>
#include <functional>
#include <memory>
#include <span>
#include <string>

#include "sphv/solvers.hpp"

namespace sphv::detail {

/// One registry entry: name, `sphv list solvers` text, factory.
struct SolverEntry {
  std::string_view name;
  std::string_view description;
  bool direct;  ///< factorises: its q is a direct solution (is_direct_solver)
  std::unique_ptr<Solver> (*make)();
};
/// The solvers built on Eigen and SuiteSparse (solver_registry.cpp).
std::span<const SolverEntry> core_solver_entries();
/// The PETSc solvers (petsc/petsc_registry.cpp), or none when sphv is built
/// without PETSc (solver_petsc_absent.cpp: CMake compiles one of the two).
std::span<const SolverEntry> petsc_solver_entries();

std::unique_ptr<Solver> make_auto();
std::unique_ptr<Solver> make_cgnr();
std::unique_ptr<Solver> make_gauss_seidel();
std::unique_ptr<Solver> make_gauss_seidel_normal();
std::unique_ptr<Solver> make_cholmod();
std::unique_ptr<Solver> make_spqr();
std::unique_ptr<Solver> make_bicgstab();
std::unique_ptr<Solver> make_gmres();
std::unique_ptr<Solver> make_cg();

/// Default iteration cap of the Krylov methods when SolverOptions gives 0:
/// kKrylovIterationsPerUnknown * N (at least kMinDefaultIterations). CG on
/// the normal equations needs about cond(A) iterations in floating point,
/// which for these matrices exceeds N on small sets.
inline constexpr int kKrylovIterationsPerUnknown = 10;
inline constexpr int kMinDefaultIterations = 1000;
/// CGNR's own default cap, kCgnrIterationsPerUnknown * N: in floating point
/// CG loses orthogonality and needs several N iterations on the thesis's
/// case (cond(A^T A) ~ 1e10) to reach a small backward error.
inline constexpr int kCgnrIterationsPerUnknown = 50;
/// Default number of sweeps of the Gauss–Seidel methods.
inline constexpr int kDefaultSweeps = 5000;
/// An iteration whose measure grows beyond kDivergenceFactor times its
/// initial value, or becomes non-finite, is reported as diverged.
inline constexpr double kDivergenceFactor = 1e8;

/// A residual for a message: 3 significant digits, exponent form.
inline std::string sci(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3e", x);
  return buf;
}

int default_iterations(const Solver& s, Eigen::Index n, int per_unknown = kKrylovIterationsPerUnknown);

/// The bytes of a compressed sparse matrix's values and inner indices, the
/// memory estimate of a solver's copy of A (or of A^T A).
template <typename SparseMatrix>
std::size_t sparse_copy_bytes(const SparseMatrix& M) {
  return static_cast<std::size_t>(M.nonZeros()) * (sizeof(double) + sizeof(typename SparseMatrix::StorageIndex));
}

/// |q - mean(q) 1|: the norm of q's component orthogonal to the null space.
double norm_without_mean(const Eigen::VectorXd& q);

/// Iterative refinement with a factorisation (cholmod, spqr, petsc-mumps):
/// q <- q + correction(b - A q), until the measure meets the tolerance and
/// the refinement has settled. A step "settles" when it is below
/// kSettledStep of |q|, or when it stops shrinking (at least halving): then
/// rounding, not the factorisation, limits q and more steps change nothing.
/// The measure alone would stop one step early, blind to q's near-null
/// modes, where the first correction is still ~1e-6 of q.
struct Refinement {
  /// dq from the residual r = b - A q (b is the solver's working rhs).
  std::function<Eigen::VectorXd(const Eigen::VectorXd& r)> correction;
  /// Records q in the report's histories and returns its measure.
  std::function<double(const Eigen::VectorXd& q)> record;
  double tolerance = kDefaultSolverTolerance;
  int max_steps = 5;  ///< refinement steps after the first solve
};
/// A correction this small relative to |q| is below anything the projection
/// needs (its accuracy target is 1e-6 relative).
inline constexpr double kSettledStep = 1e-10;
struct RefinementResult {
  bool converged = false;
  int steps = 0;                ///< refinement steps taken after the first solve
  double last_step = 0.0;       ///< |dq| / |q| of the last correction
  double last_measure = 0.0;
};
/// q holds the starting guess (zero or a warm start); throws what
/// `correction` throws.
/// `times_A` computes A q (Solver::product, whole on every rank).
RefinementResult refine(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& times_A,
                        const Eigen::VectorXd& b, Eigen::VectorXd& q, const Refinement& how);

/// relative_asymmetry of a matrix whose rows are distributed over the ranks
/// (the PETSc backend: the transpose is PETSc's; collective).
double distributed_relative_asymmetry(const SparseMatrixR& rows, Eigen::Index first_row);

}  // namespace sphv::detail
