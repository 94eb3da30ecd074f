// sphv simulate: the thesis's sample algorithm (docs/method.md §5) on flows
// with known answers (harness/flow_problems.hpp; one file per problem).
//
//   sphv simulate cavity --re 100 --out results/cavity
//   sphv simulate taylor-green --n 32 --out results/tg
//   sphv simulate poiseuille --out results/poiseuille
//   sphv simulate thesis-block --out results/block
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/cli_common.hpp"
#include "harness/build_info.hpp"
#include "harness/flow_problems.hpp"
#include "sphv/atomic_file.hpp"
#include "sphv/vtu.hpp"

namespace sphv::cli {
namespace {

/// Progress-bar refreshes at most this often (seconds), so stderr stays cheap.
constexpr double kProgressInterval = 0.25;
constexpr int kProgressWidth = 30;
/// OpenMP threads of `simulate` unless --threads says otherwise. One: every
/// operator loop of a step is ~0.1 ms at these sizes, so fork/join costs
/// dominate, and on a shared machine (load above the core count) libgomp's
/// spinning threads made 2 threads 30x slower than 1 (measured: cavity n = 20,
/// t = 2: 0.7 s with 1 thread, 20.7 s with 2 at load 10 on 2 cores).
constexpr int kDefaultSimulateThreads = 1;

struct SimulateOptions {
  std::string problem;
  std::optional<double> re, t_end, dt, h_ratio, tol;
  std::optional<int> n;
  std::string out = "results/simulate";
  int output_every = 0;
  std::string laplacian, viscous_laplacian, projection_laplacian, solver, kernel, advection, scheme;
  bool shifting = false, no_warm_start = false, quiet = false;
  int threads = kDefaultSimulateThreads;
  std::string shifting_kind = "lind";
};

LaplacianFormula laplacian_option(const std::string& name, const char* option) {
  const auto f = parse_laplacian_formula(name);
  if (!f || (*f != LaplacianFormula::Difference && *f != LaplacianFormula::Brookshaw))
    throw UsageError(std::string(option) + " must be 'difference' or 'brookshaw', not '" + name + "'");
  return *f;
}

// ---- settings: the problem's defaults, then the options -------------------

void apply_numbers(const SimulateOptions& o, flow::FlowSettings& s) {
  if (o.re) s.re = *o.re;
  if (o.n) s.n = *o.n;
  if (o.t_end) s.t_end = *o.t_end;
  if (o.h_ratio) s.h_ratio = *o.h_ratio;
  if (o.tol) s.tolerance = *o.tol;
  s.dt = o.dt;
}

void apply_methods(const SimulateOptions& o, flow::FlowSettings& s) {
  if (!o.laplacian.empty())
    s.viscous_laplacian = s.projection_laplacian = laplacian_option(o.laplacian, "--laplacian");
  if (!o.viscous_laplacian.empty())
    s.viscous_laplacian = laplacian_option(o.viscous_laplacian, "--viscous-laplacian");
  if (!o.projection_laplacian.empty())
    s.projection_laplacian = laplacian_option(o.projection_laplacian, "--projection-laplacian");
  if (!o.scheme.empty()) {
    s.scheme = *parse_scheme(o.scheme);  // validated by CLI::IsMember
    if (s.scheme == SchemeKind::Consistent && !o.projection_laplacian.empty())
      throw UsageError("--projection-laplacian chooses the thesis scheme's rows; --scheme consistent "
                       "always uses fm-exact (docs/method.md §7)");
  }
  if (!o.solver.empty()) {
    try {
      make_solver(o.solver);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
    s.solver = o.solver;
  }
  if (!o.kernel.empty()) s.kernel = kernel_from_name(o.kernel);
  s.warm_start = !o.no_warm_start;
}

void apply_motion(const SimulateOptions& o, flow::FlowSettings& s) {
  if (!o.advection.empty()) {
    if (o.advection == "lagrangian") s.advection = Advection::Lagrangian;
    else if (o.advection == "eulerian") s.advection = Advection::Eulerian;
    else throw UsageError("--advection must be 'lagrangian' or 'eulerian', not '" + o.advection + "'");
  }
  if (o.shifting) {
    s.shifting = true;
    if (o.shifting_kind == "lind") s.shifting_kind = ShiftingKind::Lind2012;
    else if (o.shifting_kind == "xu") s.shifting_kind = ShiftingKind::Xu2009;
    else throw UsageError("--shifting-kind must be 'lind' or 'xu'");
    if (o.advection.empty()) s.advection = Advection::Lagrangian;  // shifting moves particles
  }
}

flow::FlowSettings settings_from(const SimulateOptions& o) {
  flow::FlowSettings s;
  try {
    s = flow::default_settings(o.problem);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  apply_numbers(o, s);
  apply_methods(o, s);
  apply_motion(o, s);
  return s;
}

void refuse_bad_output_options(const SimulateOptions& o) {
  if (o.output_every < 0) throw UsageError("--output-every must be >= 0");
  if (o.threads < 1) throw UsageError("--threads must be >= 1");
}

// Everything the stepper would refuse is refused before any output is written.
void refuse_impossible_run(const flow::FlowSettings& s) {
  try {
    const auto p = flow::make_problem(s);
    TimeStepper<2> probe(p.domain, p.options, p.u0);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

// ---- outputs ---------------------------------------------------------------

std::string csv_table(const flow::Table& table, const std::vector<std::string>& comments) {
  const auto& [header, rows] = table;
  std::ostringstream s;
  s.precision(12);
  for (const auto& c : comments) s << "# " << c << "\n";
  for (std::size_t i = 0; i < header.size(); ++i) s << (i ? "," : "") << header[i];
  s << "\n";
  for (const auto& r : rows) {
    for (std::size_t i = 0; i < r.size(); ++i) s << (i ? "," : "") << r[i];
    s << "\n";
  }
  return s.str();
}

void write_particles_at(const std::filesystem::path& dir, const TimeStepper<2>& ts,
                        const std::vector<std::string>& comments) {
  const auto& ps = ts.particles();
  const auto& v = ts.velocity();
  const std::vector<double> q = ts.q().size() == ps.size() ? ts.q() : std::vector<double>(ps.size(), 0.0);
  std::vector<double> kind(ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i) kind[i] = ps.is_fluid(i) ? 0.0 : 1.0;
  const std::string stem = fmt::format("particles_{:06d}", ts.steps());
  flow::Table t{{"x", "y", "u", "v", "rho", "q", "kind"}, {}};
  for (std::size_t i = 0; i < ps.size(); ++i)
    t.second.push_back({ps.x[i][0], ps.x[i][1], v[i][0], v[i][1], ps.rho[i], q[i], kind[i]});
  auto c = comments;
  c.push_back(fmt::format("t = {:.9g}, step {}", ts.time(), ts.steps()));
  write_file_atomically(dir / (stem + ".csv"), csv_table(t, c));
  std::vector<VtuField> f;
  f.push_back(vtu_vector<2>("velocity", v));
  f.push_back({"rho", 1, ps.rho});
  f.push_back({"q", 1, q});
  f.push_back({"kind", 1, kind});
  write_vtu<2>(dir / (stem + ".vtu"), ps.x, f);
}

/// The progress bar on stderr: time, step rate, the last solve, kinetic energy.
class Progress {
 public:
  Progress(bool enabled, double t_end) : enabled_(enabled), t_end_(t_end) {}
  void update(const StepDiagnostics& d) {
    if (!enabled_) return;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    if (el - last_print_ < kProgressInterval) return;
    last_print_ = el;
    const double frac = std::min(1.0, d.t / t_end_);
    const int fill = static_cast<int>(frac * kProgressWidth);
    std::cerr << fmt::format("\r[{}{}] t = {:.4g}/{:g}  step {}  {:.1f} steps/s  solve: {} it, res {:.1e}  KE {:.4g}   ",
                             std::string(static_cast<std::size_t>(fill), '#'),
                             std::string(static_cast<std::size_t>(kProgressWidth - fill), ' '), d.t,
                             t_end_, d.step, d.step / std::max(el, 1e-9), d.solver_iterations,
                             d.solver_residual, d.kinetic_energy)
              << std::flush;
  }
  void done() const {
    if (enabled_) std::cerr << "\n";
  }

 private:
  bool enabled_;
  double t_end_;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
  double last_print_ = -1.0;
};

void write_summary(const std::filesystem::path& dir, const flow::FlowSettings& s,
                   const flow::FlowResult& r) {
  const nlohmann::json j = {{"problem", s.problem},
                            {"variant", s.variant()},
                            {"re", s.re},
                            {"n", s.n},
                            {"h_over_dx", s.h_ratio},
                            {"t_end", s.t_end},
                            {"dt", r.dt},
                            {"steps", r.steps},
                            {"fluid_particles", r.fluid_particles},
                            {"particles", r.particles},
                            {"wall_seconds", r.wall_seconds},
                            {"failure", r.failure},
                            {"metrics", r.metrics},
                            {"commit", harness::build_info().commit}};
  write_file_atomically(dir / "summary.json", j.dump(2) + "\n");
}

void write_results(const std::filesystem::path& dir, const flow::FlowSettings& s,
                   const flow::FlowResult& r, const std::vector<std::string>& comments) {
  write_file_atomically(dir / "diagnostics.csv", csv_table(r.diagnostics, comments));
  for (const auto& [name, table] : r.tables)
    if (!table.second.empty()) write_file_atomically(dir / (name + ".csv"), csv_table(table, comments));
  write_summary(dir, s, r);
}

// The figures on stderr; a run that stopped early is an error (its outputs stay).
void report(const std::filesystem::path& dir, const flow::FlowSettings& s, const flow::FlowResult& r) {
  std::cerr << fmt::format("sphv simulate {}: {} steps, dt {:.4g}, {} fluid particles, {:.1f} s\n",
                           s.problem, r.steps, r.dt, r.fluid_particles, r.wall_seconds);
  for (const auto& [k, v] : r.metrics) std::cerr << fmt::format("  {:<28} {:.6g}\n", k, v);
  if (!r.failure.empty()) {
    const bool solve = r.failure.find("did not converge") != std::string::npos;
    throw StatusError(solve ? kExitNotConverged : kExitError,
                      "the run stopped early: " + r.failure + " (outputs up to then are in " +
                          dir.string() + ")");
  }
}

void run(const CLI::App& app, const SimulateOptions& o) {
  const flow::FlowSettings s = settings_from(o);
  refuse_bad_output_options(o);
  omp_set_num_threads(o.threads);
  refuse_impossible_run(s);
  const std::filesystem::path dir(o.out);
  std::filesystem::create_directories(dir);
  auto comments = provenance(app);
  comments.push_back("variant: " + s.variant());

  Progress progress(!o.quiet, s.t_end);
  auto observe = [&](const TimeStepper<2>& ts, const StepDiagnostics& d) {
    const bool last = ts.time() + 0.5 * ts.dt() >= s.t_end;
    if (last || (o.output_every > 0 && ts.steps() % o.output_every == 0))
      write_particles_at(dir, ts, comments);
    progress.update(d);
  };
  const flow::FlowResult r = flow::run_flow(s, observe);
  progress.done();
  write_results(dir, s, r, comments);
  report(dir, s, r);
}

// ---- help ------------------------------------------------------------------

// One line per problem: what it is, then its defaults (generated, so never stale).
std::string problem_lines() {
  std::string s;
  for (const auto* p : flow::problems()) {
    const flow::FlowSettings d = flow::default_settings(p->name());
    s += fmt::format("  {:<14}{}\n  {:<14}defaults: Re {:g}, n {}, t-end {:g}, h = {:g} dx, {}\n",
                     p->name(), p->summary(), "", d.re, d.n, d.t_end, d.h_ratio, d.variant());
  }
  return s;
}

std::string output_lines() {
  std::string s;
  for (const auto* p : flow::problems())
    if (!p->outputs().empty()) s += fmt::format("  {:<14}{}\n", p->name(), p->outputs());
  return s;
}

std::string help_text() {
  return "Run the thesis's incompressible SPH algorithm (docs/method.md §5: density, momentum\n"
         "without pressure, projection, correction, advection) on a flow with a known answer.\n\n"
         "Problems:\n" +
         problem_lines() +
         "\nSample runs:\n"
         "  sphv simulate cavity --re 100 --out results/cavity        (defaults: ~30 s)\n"
         "  sphv simulate taylor-green --n 32 --out results/tg\n"
         "  sphv simulate taylor-green --advection lagrangian --shifting --out results/tg-shift\n"
         "  sphv simulate poiseuille --t-end 5 --out results/poiseuille\n"
         "  sphv simulate thesis-block --output-every 10 --out results/block\n\n"
         "Eulerian particles are those of Lind & Stansby 2016; the options below override\n"
         "a problem's defaults.\n\n"
         "Writes into --out: diagnostics.csv (per step: kinetic energy, min pair distance,\n"
         "density error, divergence norms, solver iterations), summary.json (figures),\n"
         "particles_NNNNNN.csv/.vtu every --output-every steps (and the last step), and per\n"
         "problem:\n" +
         output_lines();
}

std::string problem_choice() {
  std::string s;
  for (const auto& n : flow::problem_names()) s += (s.empty() ? "" : " | ") + n;
  return s;
}

void setup(CLI::App& parent) {
  auto* app = parent.add_subcommand("simulate", help_text());
  auto o = std::make_shared<SimulateOptions>();
  app->add_option("problem", o->problem, problem_choice())->required();
  app->add_option("--re", o->re, "Reynolds number U L / nu");
  app->add_option("--n", o->n, "particles per unit length (dx = 1/n)");
  app->add_option("--t-end", o->t_end, "simulated end time");
  app->add_option("--dt", o->dt, "time step (refused if it breaks the CFL or viscous limit)");
  app->add_option("--h-ratio", o->h_ratio, "support radius h / dx");
  app->add_option("--out", o->out, "output folder (created)");
  app->add_option("--output-every", o->output_every,
                  "write particles (CSV and .vtu) every K steps (0: only the last step)");
  app->add_option("--laplacian", o->laplacian, "difference | brookshaw, for viscosity and projection");
  app->add_option("--viscous-laplacian", o->viscous_laplacian, "difference | brookshaw");
  app->add_option("--projection-laplacian", o->projection_laplacian, "difference | brookshaw");
  app->add_option("--scheme", o->scheme,
                  "projection scheme: thesis (default: docs/method.md §4, DGAF correction) or consistent "
                  "(§7: fm-exact rows, corrected-gradient Neumann rows and correction)")
      ->check(CLI::IsMember({"thesis", "consistent"}));
  app->add_option("--solver", o->solver, "projection solver (sphv list solvers)");
  app->add_option("--tol", o->tol, "solver tolerance");
  app->add_option("--kernel", o->kernel, "kernel: " + kernel_names());
  app->add_option("--advection", o->advection, "lagrangian (the thesis) | eulerian");
  app->add_flag("--shifting", o->shifting, "particle shifting (implies lagrangian unless given)");
  app->add_option("--shifting-kind", o->shifting_kind, "lind (Lind et al. 2012, default) | xu (Xu et al. 2009)");
  app->add_flag("--no-warm-start", o->no_warm_start, "start every solve from q = 0");
  app->add_flag("--quiet", o->quiet, "no progress bar");
  app->add_option("--threads", o->threads, "OpenMP threads (default 1: faster at these sizes)");
  app->callback([app, o] { run(*app, *o); });
}

const Registration reg{"simulate", setup};

}  // namespace
}  // namespace sphv::cli
