#pragma once
// Flows with known answers for the time stepper (issue 7, method.md §5):
// their set-up, their exact or published solutions, and a runner that turns
// a run into figures. Used by `sphv simulate`, the harness's "flow" case kind
// (flow_cases.cpp) and the tests.
//
//   taylor-green  periodic unit square, u = U(-cos 2πx sin 2πy, sin 2πx cos 2πy).
//                 It solves Navier–Stokes with p = -(U²/4)(cos 4πx + cos 4πy) and
//                 the factor exp(-8π²νt) (each component is an eigenfunction of
//                 the Laplacian with eigenvalue -(2π)² - (2π)² = -8π²), so the
//                 kinetic energy decays as E(t) = E0 exp(-16π²νt). Figure: the
//                 relative error of the fitted decay rate.
//   poiseuille    channel 0 < y < 1, periodic in x, no-slip walls, body force F
//                 from rest; the series of Morris, Fox & Zhu 1997 (eq. 21):
//                 u(y,t) = F y(1-y)/(2ν) - Σ_n 4F/(νπ³(2n+1)³) sin((2n+1)πy) e^{-(2n+1)²π²νt}.
//                 F = 8ν gives u_max = 1 at steady state, Re = u_max L / ν.
//   cavity        unit square, lid y = 1 moving with u = 1, Re = 1/ν; steady
//                 centre-line profiles against Ghia, Ghia & Shin 1982.
//   thesis-block  method.md §4's case in time: 19 x 19 particles, h = 0.2,
//                 w = (0.5, 0) in the central 0.2 x 0.2 square, free-slip walls;
//                 no known answer beyond incompressibility: divergence and
//                 kinetic energy over time.
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sphv/time_stepper.hpp"

namespace sphv::flow {

/// The problems `sphv simulate` knows, in help order.
std::vector<std::string> problem_names();

/// Everything a run is made of; default_settings() fills the per-problem defaults.
struct FlowSettings {
  std::string problem;
  double re = 100.0;
  int n = 40;                    ///< particles per unit length (dx = 1/n)
  double t_end = 1.0;
  double h_ratio = 3.0;          ///< h / dx
  KernelType kernel = KernelType::WendlandC2;
  LaplacianFormula viscous_laplacian = LaplacianFormula::Brookshaw;
  LaplacianFormula projection_laplacian = LaplacianFormula::Brookshaw;
  std::string solver = "cholmod";
  double tolerance = kDefaultStepperTolerance;
  bool warm_start = true;
  Advection advection = Advection::Eulerian;
  bool shifting = false;
  ShiftingKind shifting_kind = ShiftingKind::Lind2012;
  std::optional<double> dt;
  /// One line describing the variant, e.g. "eulerian/brookshaw/cholmod".
  std::string variant() const;
};

/// The defaults of `problem` (throws std::invalid_argument for an unknown one):
/// Eulerian particles, cholmod, wendland-c2, h = 3 dx, and
/// taylor-green n 32, t_end 1, difference Laplacians; poiseuille Re 10, n 20,
/// t_end 5, difference Laplacians; cavity n 40, t_end 20, Brookshaw Laplacians; thesis-block: the thesis's method (Lagrangian, difference
/// Laplacians, cgnr, poly6, h = 0.2 on 19 x 19), 300 steps' worth.
FlowSettings default_settings(const std::string& problem);

struct FlowProblem {
  FlowDomain<2> domain;
  StepperOptions<2> options;
  std::function<Vec<2>(const Vec<2>&)> u0;
  double nu = 0.0;
  double body_force = 0.0;  ///< Poiseuille's F
};
FlowProblem make_problem(const FlowSettings& s);

// ---- known answers ---------------------------------------------------------

/// E(t)/E0 of the Taylor–Green vortex above: exp(-16 π² ν t).
double taylor_green_energy_ratio(double nu, double t);
/// Terms of the Poiseuille series summed: the n-th term is below
/// 4F/(νπ³(2n+1)³), so 200 terms leave less than 1e-7 F/ν.
inline constexpr int kPoiseuilleSeriesTerms = 200;
double poiseuille_velocity(double y, double t, double F, double nu);

/// A published profile: coordinate along the line and the velocity component.
struct Profile {
  std::vector<double> coord, value;
};
/// Reads a two-column CSV with a header (e.g. "y,u"), '#' comments allowed.
Profile read_profile(const std::filesystem::path& path);
/// Ghia et al.'s two Re = 100 tables (verification/data/ in the source tree,
/// or SPHV_GHIA_DIR); throws std::runtime_error naming the missing file.
std::filesystem::path ghia_file(const std::string& which);  // "u" or "v"

struct Deviation {
  double rms = 0.0, max = 0.0;
  std::size_t points = 0;
};
Deviation deviation(const std::vector<double>& computed, const std::vector<double>& reference);

// ---- running ---------------------------------------------------------------

/// Times at which the Poiseuille profile is compared (fractions of t_end).
inline constexpr double kPoiseuilleSampleFractions[] = {0.05, 0.1, 0.2, 0.5, 1.0};

struct FlowResult {
  FlowSettings settings;
  std::vector<StepDiagnostics> history;
  /// Figures by name, e.g. "decay_rate_rel_error", "ghia_u_rms".
  std::map<std::string, double> metrics;
  /// Tables written by the CLI: name -> (header, rows).
  std::map<std::string, std::pair<std::vector<std::string>, std::vector<std::vector<double>>>>
      tables;
  /// Why the run stopped before t_end (FlowError, SolveFailure), else empty.
  std::string failure;
  double wall_seconds = 0.0;
  long steps = 0;
  double rho0 = 0.0, dt = 0.0;
  std::size_t fluid_particles = 0, particles = 0;
};

/// Called after every step (progress bars, particle output).
using StepObserver = std::function<void(const TimeStepper<2>&, const StepDiagnostics&)>;

/// Runs the problem to t_end and computes its figures. Throws what the
/// stepper throws (SolveFailure, FlowError, std::invalid_argument).
FlowResult run_flow(const FlowSettings& s, const StepObserver& observe = {});

}  // namespace sphv::flow
