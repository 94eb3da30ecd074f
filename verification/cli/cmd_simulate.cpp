// sphv simulate: the thesis's sample algorithm (method.md §5) on flows with
// known answers (harness/flow_problems.hpp).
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
  std::string laplacian, viscous_laplacian, projection_laplacian, solver, kernel, advection;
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

std::string csv_table(const std::vector<std::string>& header,
                      const std::vector<std::vector<double>>& rows,
                      const std::vector<std::string>& comments) {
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
  const auto& q = ts.q();
  const std::string stem = fmt::format("particles_{:06d}", ts.steps());
  std::vector<std::vector<double>> rows;
  for (std::size_t i = 0; i < ps.size(); ++i)
    rows.push_back({ps.x[i][0], ps.x[i][1], v[i][0], v[i][1], ps.rho[i],
                    q.size() == ps.size() ? q[i] : 0.0, ps.is_fluid(i) ? 0.0 : 1.0});
  auto c = comments;
  c.push_back(fmt::format("t = {:.9g}, step {}", ts.time(), ts.steps()));
  write_file_atomically(dir / (stem + ".csv"),
                        csv_table({"x", "y", "u", "v", "rho", "q", "kind"}, rows, c));
  std::vector<VtuField> f;
  f.push_back(vtu_vector<2>("velocity", v));
  f.push_back({"rho", 1, ps.rho});
  f.push_back({"q", 1, q.size() == ps.size() ? q : std::vector<double>(ps.size(), 0.0)});
  std::vector<double> kind(ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i) kind[i] = ps.is_fluid(i) ? 0.0 : 1.0;
  f.push_back({"kind", 1, kind});
  write_vtu<2>(dir / (stem + ".vtu"), ps.x, f);
}

void run(const CLI::App& app, const SimulateOptions& o) {
  flow::FlowSettings s;
  try {
    s = flow::default_settings(o.problem);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (o.re) s.re = *o.re;
  if (o.n) s.n = *o.n;
  if (o.t_end) s.t_end = *o.t_end;
  if (o.h_ratio) s.h_ratio = *o.h_ratio;
  if (o.tol) s.tolerance = *o.tol;
  s.dt = o.dt;
  if (!o.laplacian.empty())
    s.viscous_laplacian = s.projection_laplacian = laplacian_option(o.laplacian, "--laplacian");
  if (!o.viscous_laplacian.empty())
    s.viscous_laplacian = laplacian_option(o.viscous_laplacian, "--viscous-laplacian");
  if (!o.projection_laplacian.empty())
    s.projection_laplacian = laplacian_option(o.projection_laplacian, "--projection-laplacian");
  if (!o.solver.empty()) {
    try {
      make_solver(o.solver);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
    s.solver = o.solver;
  }
  if (!o.kernel.empty()) s.kernel = kernel_from_name(o.kernel);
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
  s.warm_start = !o.no_warm_start;
  if (o.output_every < 0) throw UsageError("--output-every must be >= 0");
  if (o.threads < 1) throw UsageError("--threads must be >= 1");
  omp_set_num_threads(o.threads);

  // Check everything that can be refused before any output is written.
  try {
    const auto p = flow::make_problem(s);
    TimeStepper<2> probe(p.domain, p.options, p.u0);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  const std::filesystem::path dir(o.out);
  std::filesystem::create_directories(dir);
  auto comments = provenance(app);
  comments.push_back("variant: " + s.variant());

  const auto t0 = std::chrono::steady_clock::now();
  double last_print = -1.0;
  std::vector<std::vector<double>> diag_rows;
  const bool tty_progress = !o.quiet;
  auto observe = [&](const TimeStepper<2>& ts, const StepDiagnostics& d) {
    const bool last = ts.time() + 0.5 * ts.dt() >= s.t_end;
    if (last || (o.output_every > 0 && ts.steps() % o.output_every == 0))
      write_particles_at(dir, ts, comments);
    if (!tty_progress) return;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (el - last_print < kProgressInterval) return;
    last_print = el;
    const double frac = std::min(1.0, d.t / s.t_end);
    const int fill = static_cast<int>(frac * kProgressWidth);
    std::cerr << fmt::format("\r[{}{}] t = {:.4g}/{:g}  step {}  {:.1f} steps/s  solve: {} it, res {:.1e}  KE {:.4g}   ",
                             std::string(static_cast<std::size_t>(fill), '#'),
                             std::string(static_cast<std::size_t>(kProgressWidth - fill), ' '), d.t,
                             s.t_end, d.step, d.step / std::max(el, 1e-9), d.solver_iterations,
                             d.solver_residual, d.kinetic_energy)
              << std::flush;
  };
  const flow::FlowResult r = flow::run_flow(s, observe);
  if (tty_progress) std::cerr << "\n";

  // Per-step diagnostics (disorder and conservation measures).
  const double nu = flow::make_problem(s).nu;
  for (const auto& d : r.history) {
    std::vector<double> row{static_cast<double>(d.step), d.t, d.dt, d.kinetic_energy, d.max_speed,
                            d.min_pair_distance, d.density_error, d.div_before_l2, d.div_l2,
                            d.div_linf, d.max_shift, static_cast<double>(d.solver_iterations),
                            d.solver_residual, d.solve_seconds,
                            static_cast<double>(d.wall_crossings)};
    if (s.problem == "taylor-green") {
      // E0 exp(-16 pi^2 nu t), E0 taken from the first step (after one projection).
      row.push_back(r.history.front().kinetic_energy /
                    flow::taylor_green_energy_ratio(nu, r.history.front().t) *
                    flow::taylor_green_energy_ratio(nu, d.t));
    }
    diag_rows.push_back(std::move(row));
  }
  std::vector<std::string> dh{"step", "t", "dt", "kinetic_energy", "max_speed",
                              "min_pair_distance_over_dx", "density_error", "div_before_l2",
                              "div_l2", "div_linf", "max_shift_over_dx", "solver_iterations",
                              "solver_residual", "solve_seconds", "wall_crossings"};
  if (s.problem == "taylor-green") dh.push_back("kinetic_energy_exact");
  write_file_atomically(dir / "diagnostics.csv", csv_table(dh, diag_rows, comments));
  for (const auto& [name, table] : r.tables)
    if (!table.second.empty())
      write_file_atomically(dir / (name + ".csv"), csv_table(table.first, table.second, comments));

  nlohmann::json j;
  j["problem"] = s.problem;
  j["variant"] = s.variant();
  j["re"] = s.re;
  j["n"] = s.n;
  j["h_over_dx"] = s.h_ratio;
  j["t_end"] = s.t_end;
  j["dt"] = r.dt;
  j["steps"] = r.steps;
  j["fluid_particles"] = r.fluid_particles;
  j["particles"] = r.particles;
  j["wall_seconds"] = r.wall_seconds;
  j["failure"] = r.failure;
  j["metrics"] = r.metrics;
  j["commit"] = SPHV_GIT_COMMIT;
  write_file_atomically(dir / "summary.json", j.dump(2) + "\n");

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

void setup(CLI::App& parent) {
  auto* app = parent.add_subcommand(
      "simulate",
      "Run the thesis's incompressible SPH algorithm (method.md §5: density, momentum\n"
      "without pressure, projection, correction, advection) on a flow with a known answer.\n\n"
      "Problems: taylor-green (periodic, energy decay vs exp(-16 pi^2 nu t)), poiseuille\n"
      "(from rest vs the series of Morris et al. 1997), cavity (Re 100 vs Ghia et al. 1982),\n"
      "thesis-block (method.md §4's block in time, the thesis's own method).\n\n"
      "Sample runs:\n"
      "  sphv simulate cavity --re 100 --out results/cavity        (defaults: ~30 s)\n"
      "  sphv simulate taylor-green --n 32 --out results/tg\n"
      "  sphv simulate taylor-green --advection lagrangian --shifting --out results/tg-shift\n"
      "  sphv simulate poiseuille --t-end 5 --out results/poiseuille\n"
      "  sphv simulate thesis-block --output-every 10 --out results/block\n\n"
      "Defaults: Eulerian particles (Lind & Stansby 2016), cholmod, wendland-c2, h = 3 dx;\n"
      "difference Laplacians for taylor-green and poiseuille, Brookshaw for the cavity (the\n"
      "difference Laplacian's viscous step is unstable there); thesis-block defaults to the\n"
      "thesis's method (Lagrangian, difference Laplacians, cgnr, poly6, h = 0.2).\n\n"
      "Writes into --out: diagnostics.csv (per step: kinetic energy, min pair distance,\n"
      "density error, divergence norms, solver iterations), summary.json (figures),\n"
      "particles_NNNNNN.csv/.vtu every --output-every steps (and the last step), and per\n"
      "problem: centreline_u.csv (y,u), centreline_v.csv (x,v), ghia_u.csv, ghia_v.csv\n"
      "(cavity); profiles.csv (t,y,u,u_exact; poiseuille).");
  auto o = std::make_shared<SimulateOptions>();
  app->add_option("problem", o->problem, "taylor-green | poiseuille | cavity | thesis-block")
      ->required();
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
  app->add_option("--solver", o->solver, "projection solver (sphv list solvers)");
  app->add_option("--tol", o->tol, "solver tolerance");
  app->add_option("--kernel", o->kernel, "kernel: " + kernel_names());
  app->add_option("--advection", o->advection, "lagrangian (the thesis) | eulerian");
  app->add_flag("--shifting", o->shifting, "particle shifting (implies lagrangian unless given)");
  app->add_option("--shifting-kind", o->shifting_kind, "lind (Lind et al. 2012, default) | xu (Xu et al. 2009)");
  app->add_flag("--no-warm-start", o->no_warm_start, "start every solve from q = 0");
  app->add_flag("--quiet", o->quiet, "no progress bar");
  app->add_option("--threads", o->threads, "OpenMP threads (default 1: faster at these sizes)");
  app->callback([app, o] {
    run(*app, *o);
  });
}

const Registration reg{"simulate", setup};

}  // namespace
}  // namespace sphv::cli
