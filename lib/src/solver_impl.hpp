#pragma once
// Factories of the individual solvers (one solver_*.cpp each), gathered by
// the registry in solver_base.cpp. Internal to the library.
#include <cstdio>
#include <memory>
#include <string>

#include "sphv/solvers.hpp"

namespace sphv::detail {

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
/// CG loses orthogonality and needs ~20 N iterations on the thesis's case to
/// reach a normal residual of 1e-12 (cond(A^T A) ~ 2e10).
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

}  // namespace sphv::detail
