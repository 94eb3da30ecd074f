// Flows with known answers (flow_problems.hpp).
#include "harness/flow_problems.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace sphv::flow {

namespace {
constexpr double kPi = std::numbers::pi;
/// Lid speed, Taylor–Green amplitude, Poiseuille centre-line speed: the velocity scale U = 1.
constexpr double kUnitSpeed = 1.0;
/// The thesis's block moves with 0.5 (method.md §4).
constexpr double kThesisBlockSpeed = 0.5;
/// Points on the written centre-line profiles.
constexpr int kProfilePoints = 101;
}  // namespace

std::vector<std::string> problem_names() {
  return {"taylor-green", "poiseuille", "cavity", "thesis-block"};
}

std::string FlowSettings::variant() const {
  std::string s = fmt::format("{}/visc-{}/proj-{}/{}/{}", advection == Advection::Eulerian
                                                              ? "eulerian"
                                                              : "lagrangian",
                              formula_name(viscous_laplacian), formula_name(projection_laplacian),
                              solver, kernel_name(kernel));
  if (shifting) s += shifting_kind == ShiftingKind::Lind2012 ? "/shift-lind" : "/shift-xu";
  return s;
}

FlowSettings default_settings(const std::string& problem) {
  FlowSettings s;
  s.problem = problem;
  // Periodic problems use the thesis's difference Laplacian (second order on
  // a lattice: 0.9% decay-rate error at n = 32, against 6% for Brookshaw's,
  // whose eta^2 = 0.01 h^2 lowers the Laplacian by 5.5% at h = 3 dx; README
  // "Flows"). The cavity needs Brookshaw's: with walls the difference
  // Laplacian's explicit viscous step grows without bound at the lid corners.
  if (problem == "taylor-green") {
    s.re = 100.0;
    s.n = 32;
    s.t_end = 1.0;
    s.viscous_laplacian = s.projection_laplacian = LaplacianFormula::Difference;
  } else if (problem == "poiseuille") {
    s.re = 10.0;
    s.n = 20;
    s.t_end = 5.0;
    s.viscous_laplacian = s.projection_laplacian = LaplacianFormula::Difference;
  } else if (problem == "cavity") {
    // Measured (README "Flows"): n = 40 reaches Ghia within 0.01 RMS by
    // t = 20 in about 30 s on one core; the flow is steady to 1e-4 by then.
    s.re = 100.0;
    s.n = 40;
    s.t_end = 20.0;
  } else if (problem == "thesis-block") {
    // The thesis's own method and geometry (method.md §4-5).
    s.re = 100.0;
    s.n = 19;
    s.h_ratio = 0.2 * 19.0;
    s.kernel = KernelType::Poly6;
    s.viscous_laplacian = LaplacianFormula::Difference;
    s.projection_laplacian = LaplacianFormula::Difference;
    s.solver = "cgnr";
    s.advection = Advection::Lagrangian;
    s.t_end = 8.0;  // about 300 steps at the CFL limit
    // Unpreconditioned CGNR stalls near 1e-7 on the disordered thesis matrix
    // (measured: step 4 missed 1e-8 after 10 N iterations); 1e-6 is still far
    // below the O(1e-2) divergence the SPH operators leave.
    s.tolerance = 1e-6;
  } else {
    std::string known;
    for (const auto& p : problem_names()) known += (known.empty() ? "" : ", ") + p;
    throw std::invalid_argument("unknown flow problem '" + problem + "' (known: " + known + ")");
  }
  return s;
}

FlowProblem make_problem(const FlowSettings& s) {
  if (!(s.re > 0.0 && std::isfinite(s.re))) throw std::invalid_argument("--re must be > 0");
  if (s.n < 4) throw std::invalid_argument("--n must be at least 4");
  if (!(s.t_end > 0.0 && std::isfinite(s.t_end))) throw std::invalid_argument("--t-end must be > 0");
  if (!(s.h_ratio >= 1.0 && s.h_ratio <= 8.0))
    throw std::invalid_argument("h / dx must lie in [1, 8]");
  FlowProblem p;
  StepperOptions<2>& o = p.options;
  o.kernel = s.kernel;
  o.dx = 1.0 / s.n;
  o.h = s.h_ratio * o.dx;
  o.viscous_laplacian = s.viscous_laplacian;
  o.projection.laplacian = s.projection_laplacian;
  o.projection.solver = s.solver;
  o.projection.solver_options.tolerance = s.tolerance;
  o.warm_start = s.warm_start;
  o.advection = s.advection;
  o.shifting.enabled = s.shifting;
  o.shifting.kind = s.shifting_kind;
  o.dt = s.dt;
  o.reference_speed = kUnitSpeed;
  FlowDomain<2>& d = p.domain;
  const double U = kUnitSpeed;
  if (s.problem == "taylor-green") {
    p.nu = U * 1.0 / s.re;
    d.periodic = {true, true};
    p.u0 = [U](const Vec<2>& x) {
      return Vec<2>(-U * std::cos(2 * kPi * x[0]) * std::sin(2 * kPi * x[1]),
                    U * std::sin(2 * kPi * x[0]) * std::cos(2 * kPi * x[1]));
    };
  } else if (s.problem == "poiseuille") {
    p.nu = U * 1.0 / s.re;
    p.body_force = 8.0 * p.nu * U;  // u_max = F L^2 / (8 nu) = U
    // x period: at least 2h (neighbour search) and half the width, whole spacings.
    const int nx = std::max(s.n / 2, static_cast<int>(std::ceil(2.0 * s.h_ratio)) + 1);
    d.box.hi = Vec<2>(nx * o.dx, 1.0);
    d.periodic = {true, false};
    o.body_force = Vec<2>(p.body_force, 0.0);
    p.u0 = [](const Vec<2>&) { return Vec<2>::Zero().eval(); };
  } else if (s.problem == "cavity") {
    p.nu = U * 1.0 / s.re;
    d.wall_velocity[3] = Vec<2>(U, 0.0);  // face 3: y = 1, the lid
    p.u0 = [](const Vec<2>&) { return Vec<2>::Zero().eval(); };
  } else if (s.problem == "thesis-block") {
    const double Ub = kThesisBlockSpeed;
    p.nu = Ub * 1.0 / s.re;
    o.reference_speed = Ub;
    d.wall = {WallCondition::FreeSlip, WallCondition::FreeSlip, WallCondition::FreeSlip,
              WallCondition::FreeSlip};
    p.u0 = [Ub](const Vec<2>& x) {
      const bool in = std::abs(x[0] - 0.5) < 0.1 && std::abs(x[1] - 0.5) < 0.1;
      return in ? Vec<2>(Ub, 0.0) : Vec<2>(0.0, 0.0);
    };
  } else {
    default_settings(s.problem);  // throws the unknown-problem message
  }
  o.nu = p.nu;
  return p;
}

double taylor_green_energy_ratio(double nu, double t) { return std::exp(-16.0 * kPi * kPi * nu * t); }

double poiseuille_velocity(double y, double t, double F, double nu) {
  double u = F / (2.0 * nu) * y * (1.0 - y);
  for (int n = 0; n < kPoiseuilleSeriesTerms; ++n) {
    const double k = 2.0 * n + 1.0;
    u -= 4.0 * F / (nu * kPi * kPi * kPi * k * k * k) * std::sin(k * kPi * y) *
         std::exp(-k * k * kPi * kPi * nu * t);
  }
  return u;
}

Profile read_profile(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read reference profile " + path.string());
  Profile p;
  std::string line;
  bool header = false;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      header = true;
      continue;
    }
    std::istringstream s(line);
    double a = 0.0, b = 0.0;
    char comma = 0;
    if (!(s >> a >> comma >> b) || comma != ',')
      throw std::runtime_error(fmt::format("{}:{}: expected two numbers 'a,b'", path.string(), lineno));
    p.coord.push_back(a);
    p.value.push_back(b);
  }
  if (p.coord.empty()) throw std::runtime_error(path.string() + ": no data rows");
  return p;
}

std::filesystem::path ghia_file(const std::string& which) {
  const char* env = std::getenv("SPHV_GHIA_DIR");
  const std::filesystem::path dir = env ? std::filesystem::path(env)
                                        : std::filesystem::path(SPHV_SOURCE_DIR) / "verification" / "data";
  const std::string name = which == "u" ? "ghia1982_re100_u_vertical_centreline.csv"
                                        : "ghia1982_re100_v_horizontal_centreline.csv";
  const auto path = dir / name;
  if (!std::filesystem::exists(path))
    throw std::runtime_error("Ghia et al.'s table " + path.string() +
                             " not found (set SPHV_GHIA_DIR to the folder holding it)");
  return path;
}

Deviation deviation(const std::vector<double>& c, const std::vector<double>& r) {
  if (c.size() != r.size() || c.empty())
    throw std::invalid_argument("deviation: profiles of different or zero length");
  Deviation d;
  double s = 0.0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const double e = c[i] - r[i];
    s += e * e;
    d.max = std::max(d.max, std::abs(e));
  }
  d.points = c.size();
  d.rms = std::sqrt(s / static_cast<double>(c.size()));
  return d;
}

namespace {

std::vector<double> component(const std::vector<Vec<2>>& v, int k) {
  std::vector<double> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = v[i][k];
  return out;
}

void cavity_figures(const TimeStepper<2>& ts, FlowResult& r) {
  // Ghia's points (their coordinates, our interpolated velocity).
  for (const std::string which : {"u", "v"}) {
    const Profile g = read_profile(ghia_file(which));
    std::vector<Vec<2>> pts;
    for (double c : g.coord) pts.push_back(which == "u" ? Vec<2>(0.5, c) : Vec<2>(c, 0.5));
    const auto got = component(ts.sample_velocity(pts), which == "u" ? 0 : 1);
    const Deviation dev = deviation(got, g.value);
    r.metrics["ghia_" + which + "_rms"] = dev.rms;
    r.metrics["ghia_" + which + "_max"] = dev.max;
    auto& t = r.tables["ghia_" + which];
    t.first = {which == "u" ? "y" : "x", "ghia", "sphv", "deviation"};
    for (std::size_t i = 0; i < got.size(); ++i)
      t.second.push_back({g.coord[i], g.value[i], got[i], got[i] - g.value[i]});
  }
  // The full centre lines (interfaces: centreline_u.csv y,u; centreline_v.csv x,v).
  std::vector<Vec<2>> pu, pv;
  for (int i = 0; i < kProfilePoints; ++i) {
    const double c = static_cast<double>(i) / (kProfilePoints - 1);
    pu.push_back(Vec<2>(0.5, c));
    pv.push_back(Vec<2>(c, 0.5));
  }
  const auto su = ts.sample_velocity(pu), sv = ts.sample_velocity(pv);
  auto& tu = r.tables["centreline_u"];
  tu.first = {"y", "u"};
  auto& tv = r.tables["centreline_v"];
  tv.first = {"x", "v"};
  for (int i = 0; i < kProfilePoints; ++i) {
    tu.second.push_back({pu[static_cast<std::size_t>(i)][1], su[static_cast<std::size_t>(i)][0]});
    tv.second.push_back({pv[static_cast<std::size_t>(i)][0], sv[static_cast<std::size_t>(i)][1]});
  }
}

}  // namespace

FlowResult run_flow(const FlowSettings& s, const StepObserver& observe) {
  const FlowProblem p = make_problem(s);
  TimeStepper<2> ts(p.domain, p.options, p.u0);
  FlowResult r;
  r.settings = s;
  r.rho0 = ts.rho0();
  r.dt = ts.dt();
  r.fluid_particles = ts.fluid_count();
  r.particles = ts.particles().size();
  const double E0 = ts.kinetic_energy();
  const auto t0 = std::chrono::steady_clock::now();

  // Poiseuille: profiles at fixed fractions of t_end.
  std::vector<double> sample_times;
  for (double f : kPoiseuilleSampleFractions) sample_times.push_back(f * s.t_end);
  std::size_t next_sample = 0;
  auto& prof = r.tables["profiles"];
  double worst_rms = 0.0, worst_max = 0.0;

  // Stop when the next step would pass t_end by more than half a step.
  const double dt = ts.dt();
  while (ts.time() + 0.5 * dt < s.t_end) {
    StepDiagnostics d;
    try {
      d = ts.step();
    } catch (const FlowError& e) {
      r.failure = e.what();
      break;
    } catch (const SolveFailure& e) {
      r.failure = e.what();
      break;
    }
    r.history.push_back(d);
    if (observe) observe(ts, d);
    if (s.problem == "poiseuille") {
      while (next_sample < sample_times.size() && ts.time() + 0.5 * dt >= sample_times[next_sample]) {
        const double lx = p.domain.box.hi[0];
        std::vector<Vec<2>> pts;
        for (int j = 0; j < s.n; ++j) pts.push_back(Vec<2>(0.5 * lx, (j + 0.5) / s.n));
        const auto got = component(ts.sample_velocity(pts), 0);
        std::vector<double> exact;
        for (const auto& q : pts) exact.push_back(poiseuille_velocity(q[1], ts.time(), p.body_force, p.nu));
        const Deviation dev = deviation(got, exact);  // U = 1: absolute = relative to u_max
        prof.first = {"t", "y", "u", "u_exact"};
        for (std::size_t j = 0; j < pts.size(); ++j)
          prof.second.push_back({ts.time(), pts[j][1], got[j], exact[j]});
        const std::string tag = fmt::format("t{:g}", sample_times[next_sample]);
        r.metrics["profile_rms_" + tag] = dev.rms;
        r.metrics["profile_max_" + tag] = dev.max;
        worst_rms = std::max(worst_rms, dev.rms);
        worst_max = std::max(worst_max, dev.max);
        ++next_sample;
      }
    }
  }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.steps = ts.steps();

  // Figures common to every problem.
  double max_rho = 0.0, min_pair = std::numeric_limits<double>::infinity(), max_div = 0.0;
  for (const auto& d : r.history) {
    max_rho = std::max(max_rho, d.density_error);
    min_pair = std::min(min_pair, d.min_pair_distance);
    max_div = std::max(max_div, d.div_l2);
  }
  r.metrics["max_density_error"] = max_rho;
  r.metrics["min_pair_distance"] = min_pair;
  r.metrics["max_div_l2"] = max_div;
  r.metrics["blew_up"] = r.failure.empty() ? 0.0 : 1.0;
  r.metrics["t_reached"] = ts.time();
  if (!r.history.empty()) {
    r.metrics["final_div_l2"] = r.history.back().div_l2;
    r.metrics["final_kinetic_energy"] = r.history.back().kinetic_energy;
  }

  if (s.problem == "taylor-green" && !r.history.empty()) {
    // Least-squares slope of ln(E/E0) against t (through the origin is not
    // assumed: the first step's projection may remove a little energy).
    double st = 0, sy = 0, stt = 0, sty = 0, worst = 0;
    const double m = static_cast<double>(r.history.size());
    for (const auto& d : r.history) {
      const double y = std::log(d.kinetic_energy / E0);
      st += d.t;
      sy += y;
      stt += d.t * d.t;
      sty += d.t * y;
      worst = std::max(worst, std::abs(d.kinetic_energy / E0 / taylor_green_energy_ratio(p.nu, d.t) - 1.0));
    }
    const double slope = (m * sty - st * sy) / (m * stt - st * st);
    const double exact = 16.0 * kPi * kPi * p.nu;
    r.metrics["decay_rate"] = -slope;
    r.metrics["decay_rate_exact"] = exact;
    r.metrics["decay_rate_rel_error"] = std::abs(-slope - exact) / exact;
    r.metrics["energy_ratio_max_rel_error"] = worst;
  }
  if (s.problem == "poiseuille") {
    r.metrics["profile_rms_worst"] = worst_rms;
    r.metrics["profile_max_worst"] = worst_max;
  }
  if (s.problem == "cavity" && r.failure.empty()) cavity_figures(ts, r);
  return r;
}

}  // namespace sphv::flow
