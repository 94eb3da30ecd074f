// `sphv project`: the pure-SPH Helmholtz–Hodge projection of docs/method.md
// §4 on a particle set (docs/formats.md "sphv project"), and `sphv list solvers`.
//
//   sphv project --particles P.csv --kernel poly6 --h 0.2 --velocity "x*y;-y" --out R.csv
//   sphv project --particles P.csv --kernel poly6 --h 0.2 --laplacian brookshaw
//                --solver petsc-gmres-hypre --petsc-options "-ksp_monitor" --out R.csv
//   mpirun -n 2 sphv project ...            (the PETSc solvers on 2 ranks)
//   sphv project ... --solution q.csv       (score the user's q: project_solution.hpp)
//
// A solve that misses its tolerance exits with status 3 and writes nothing
// (except --write-system's files, which describe the input), unless
// --accept-unconverged is given (the report then says converged: false).
// Under MPI every rank runs the same command; only rank 0 writes files.
#include <omp.h>
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "cli/cli_common.hpp"
#include "cli/example_layout.hpp"
#include "cli/list_topics.hpp"
#include "cli/project_boundary.hpp"
#include "cli/project_solution.hpp"
#include "harness/build_info.hpp"
#include "sphv/atomic_file.hpp"
#include "sphv/parallel.hpp"
#include "sphv/projection.hpp"
#include "sphv/system_io.hpp"

namespace sphv::cli {
namespace {

/// A q further than this from the direct solution (max norm, relative) gets
/// a note on stderr: the projection's accuracy target.
constexpr double kDirectCheckNote = 1e-6;

struct ProjectOptions {
  std::string particles, kernel, velocity, laplacian = "difference", solver = "auto", out, report;
  std::string petsc_options, write_system, direct_check = "auto", scheme = "thesis";
  std::string boundary = "band", box;  ///< --boundary, --box (project_boundary.hpp)
  std::string solution, solution_name = "solution";  ///< --solution, --solution-name
  double h = 0.0;
  double tol = kDefaultSolverTolerance;
  int max_iterations = 0;
  bool accept_unconverged = false;
  bool example = false;
};

/// l2 (root mean square) and linf of a field over the particles selected by `keep`.
template <int D, class Keep>
nlohmann::json norms(const std::vector<double>& f, const ParticleSet<D>& ps, Keep keep) {
  double s = 0.0, m = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < f.size(); ++i)
    if (keep(ps, i)) {
      s += f[i] * f[i];
      m = std::max(m, std::abs(f[i]));
      ++n;
    }
  return {{"l2", n ? std::sqrt(s / static_cast<double>(n)) : 0.0}, {"linf", m}, {"particles", n}};
}

template <int D>
std::vector<Vec<D>> velocity_of(const ReadySet<D>& set, const ProjectOptions& o) {
  const auto& ps = set.ps;
  std::vector<Vec<D>> w(ps.size());
  if (!o.velocity.empty()) {
    const expr::VectorField W = parse_vector_field(o.velocity, D, "--velocity");
    for (std::size_t i = 0; i < ps.size(); ++i) w[i] = W.value(ps.x[i]);
  } else if (set.velocity) {
    w = *set.velocity;
  } else {
    throw UsageError("no velocity: give --velocity \"E1;E2" + std::string(D == 3 ? ";E3" : "") +
                     "\" or u, v" + std::string(D == 3 ? ", w" : "") + " columns in " + o.particles);
  }
  return w;
}

ProjectionOptions projection_options(const ProjectOptions& o) {
  ProjectionOptions po;
  po.laplacian = *parse_laplacian_formula(o.laplacian);  // validated by CLI::IsMember
  po.scheme = *parse_scheme(o.scheme);                   // validated by CLI::IsMember
  po.solver = o.solver;
  po.solver_options.tolerance = o.tol;
  po.solver_options.max_iterations = o.max_iterations;
  po.solver_options.petsc_options = o.petsc_options;
  po.direct_check = o.direct_check == "on" ? DirectCheck::Always
                    : o.direct_check == "off" ? DirectCheck::Never
                                              : DirectCheck::Auto;
  po.keep_system = !o.write_system.empty();
  po.boundary = *parse_boundary(o.boundary);  // validated by CLI::IsMember
  return po;
}

nlohmann::json direct_check_json(const DirectComparison& c) {
  if (!c.done) return {{"done", false}, {"skipped", c.skipped_why}};
  return {{"done", true},
          {"reference", c.reference},
          {"reference_converged", c.reference_converged},
          {"max_relative", c.max_relative},
          {"l2_relative", c.l2_relative},
          {"seconds", c.seconds},
          {"what", "|q - q_direct| / |q_direct| (max norm and 2-norm), fluid mean removed from both"}};
}

nlohmann::json solver_json(const SolverReport& rep, const ProjectOptions& o) {
  nlohmann::json j;
  j["solver"] = rep.solver;
  j["requested_solver"] = o.solver;
  j["selection"] = rep.selection;
  j["converged"] = rep.converged;
  j["status"] = std::string(status_name(rep.status));
  j["message"] = rep.message;
  j["backend_reason"] = rep.backend_reason;
  j["iterations"] = rep.iterations;
  j["tolerance"] = rep.tolerance;
  j["convergence_measure"] = std::string(measure_name(rep.measure));
  j["measured"] = rep.measured;  // the backward error
  j["matrix_norm"] = rep.matrix_norm;
  j["error_bound"] = is_direct_solver(rep.solver)
                         ? "direct solver"
                         : "the stopping rule bounds the backward error, not the error of q "
                           "(see direct_check)";
  j["final_residual"] = rep.residual;  // |A q - b| / |b|
  j["normal_residual"] = rep.normal_residual;
  j["residual_history"] = rep.residual_history;
  j["measure_history"] = rep.measure_history;
  j["setup_seconds"] = rep.setup_seconds;
  j["solve_seconds"] = rep.solve_seconds;
  j["petsc_options"] = o.petsc_options;
  return j;
}

std::size_t peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<std::size_t>(u.ru_maxrss) * 1024u;  // kilobytes on Linux
}

/// The report's `boundary`: the treatment, and for the mirror how the band's
/// values were interpolated (docs/formats.md).
template <int D>
nlohmann::json boundary_json(const ProjectionResult<D>& r) {
  nlohmann::json j = {{"treatment", std::string(boundary_name(r.boundary))},
                      {"unknowns", r.unknowns.size()}};
  if (r.boundary == BoundaryTreatment::Mirror)
    j["mirror"] = {{"copied", r.mirror_copies}, {"shepard_fallbacks", r.mirror_shepard}};
  return j;
}

template <int D>
nlohmann::json report_json(const ReadySet<D>& set, const ProjectionResult<D>& r, const ProjectOptions& o) {
  const auto& ps = set.ps;
  const SolverReport& rep = r.report;
  nlohmann::json j = solver_json(rep, o);
  if (!o.solution.empty()) j["requested_solver"] = "--solution";
  j["scheme"] = o.scheme;
  j["laplacian"] = o.scheme == "consistent" ? std::string(formula_name(consistent_scheme().fluid_laplacian))
                                            : o.laplacian;
  j["boundary"] = boundary_json(r);
  j["kernel"] = o.kernel;
  j["h"] = o.h;
  j["direct_check"] = direct_check_json(r.direct_check);
  j["assembly_seconds"] = r.assembly_seconds;
  j["matrix"] = {{"rows", r.rows}, {"cols", r.rows}, {"nonzeros", r.nonzeros}};
  j["memory"] = {{"solver_bytes", rep.memory_bytes},
                 {"method", rep.memory_method},
                 {"peak_rss_growth_bytes", rep.peak_rss_growth_bytes},
                 {"process_peak_rss_bytes", peak_rss_bytes()}};
  j["parallel"] = {{"ranks", parallel_size()},
                   {"threads", omp_get_max_threads()},
                   {"assembly", r.assembly_ranks > 1 ? "distributed" : "replicated"},
                   {"rank0_rows", r.local_rows},
                   {"off_rank_fraction", r.off_rank_fraction}};
  j["particles"] = {{"total", ps.size()}, {"fluid", ps.count(Kind::Fluid)},
                    {"boundary", ps.count(Kind::Boundary)}, {"dimension", D}};
  auto fluid = [](const ParticleSet<D>& p, std::size_t i) { return p.is_fluid(i); };
  auto all = [](const ParticleSet<D>&, std::size_t) { return true; };
  j["divergence"] = {{"before", {{"fluid", norms(r.div_before, ps, fluid)}, {"all", norms(r.div_before, ps, all)}}},
                     {"after", {{"fluid", norms(r.div_after, ps, fluid)}, {"all", norms(r.div_after, ps, all)}}}};
  j["build"] = harness::build_info_json();
  return j;
}

template <int D>
void write_outputs(const ReadySet<D>& set, const CLI::App& app, const ProjectionResult<D>& r,
                   const ProjectOptions& o, const nlohmann::json& extra = {}) {
  const SolverReport& rep = r.report;
  ResultTable t(set.ps.size());
  t.add_positions<D>(set.ps.x);
  t.add("q", r.q);
  t.add_vector<D>("gradq", r.grad_q);
  t.add_vector<D>("v", r.v);
  t.add("div_before", r.div_before);
  t.add("div_after", r.div_after);
  auto comments = provenance(app);
  comments.push_back("solver " + rep.solver + ": " + (rep.converged ? "converged" : "NOT converged") +
                     ", " + std::to_string(rep.iterations) + " iterations, |Aq-b|/|b| = " +
                     std::to_string(rep.residual));
  // Both files or neither: render the report before committing the table,
  // and open the report's temporary file first (an unwritable --report
  // fails before R.csv exists).
  nlohmann::json report = report_json(set, r, o);
  if (!extra.is_null()) report.update(extra);
  const std::string report_text = report.dump(2) + "\n";
  std::optional<AtomicFile> report_file;
  if (!o.report.empty()) {
    report_file.emplace(o.report);
    report_file->stream() << report_text;
  }
  t.write(o.out, comments);
  if (report_file) report_file->commit();
}

/// Notes on stderr about sphv's solve: auto's choice, an iterative q far
/// from the direct one.
template <int D>
void note_solve(const ProjectionResult<D>& r) {
  const SolverReport& rep = r.report;
  if (!rep.selection.empty()) note(rep.selection);
  const DirectComparison& dc = r.direct_check;
  if (dc.done && !(dc.max_relative <= kDirectCheckNote))
    note("q differs from the direct solution (" + dc.reference + ") by " + std::to_string(dc.max_relative) +
         " (max norm, relative; " + std::to_string(dc.l2_relative) + " in the 2-norm): " + rep.solver +
         "'s backward error does not bound the error of q");
}

/// Exit 3 (or, with --accept-unconverged, a note) when r's solve missed --tol.
template <int D>
void refuse_unconverged(const ProjectionResult<D>& r, const ProjectOptions& o, bool writer) {
  const SolverReport& rep = r.report;
  if (!rep.converged) {
    const std::string what =
        o.solution.empty()
            ? "solver " + rep.solver + " did not converge (" + std::string(status_name(rep.status)) +
                  (rep.backend_reason.empty() ? "" : ", PETSc " + rep.backend_reason) + "): " + rep.message
            : fmt::format("{} ({}) misses --tol {:.3g}: its backward error {} is {:.3e}", o.solution,
                          rep.solver, o.tol, measure_name(rep.measure), rep.measured);
    if (!o.accept_unconverged)
      throw StatusError(kExitNotConverged, what + "; no output written (--accept-unconverged "
                                                  "writes the last iterate)");
    if (writer) note(what + "; writing the last iterate (--accept-unconverged)");
  }
}

/// --solution: sphv's solver (--solver) and the user's q on the same system;
/// R.csv and the report hold the user's q, the report's `solution` both.
template <int D>
void run_solution(ReadySet<D>& set, const CLI::App& app, const ProjectOptions& o, std::span<const Vec<D>> w,
                  const ProjectionOptions& po) {
  const bool writer = parallel_rank() == 0;
  const std::size_t unknowns =
      po.boundary == BoundaryTreatment::Mirror ? set.ps.count(Kind::Fluid) : set.ps.size();
  auto given = make_given_solution(read_solution(o.solution, unknowns), o.solution_name);
  given->configure(po.solver_options);
  const ProjectionResult<D> ref = project(set.discretization(), w, po);
  if (writer) note_solve(ref);
  if (writer && !ref.report.converged)
    note("sphv's solver " + ref.report.solver + " did not converge (" + ref.report.message +
         "): compare with another --solver");
  ProjectionOptions gpo = po;
  gpo.direct_check = po.direct_check == DirectCheck::Never ? DirectCheck::Never : DirectCheck::Always;
  const ProjectionResult<D> r = project(set.discretization(), w, gpo, *given);
  if (writer) print_solution_summary(r, ref, o.solution, o.solution_name, set.ps.kind);
  refuse_unconverged(r, o, writer);
  if (writer)
    write_outputs(set, app, r, o, {{"solution", solution_json(r, ref, o.solution, o.solution_name, set.ps.kind)}});
}

template <int D>
void run_dim(ReadySet<D>& set, const CLI::App& app, const ProjectOptions& o) {
  const std::vector<Vec<D>> w = velocity_of(set, o);
  const bool writer = parallel_rank() == 0;
  ProjectionOptions po = projection_options(o);
  if (po.boundary == BoundaryTreatment::Mirror)
    po.mirror_points = cli_mirror_points(set.ps, o.box, o.example, o.particles);
  if (!o.solution.empty()) return run_solution(set, app, o, std::span<const Vec<D>>(w), po);
  const ProjectionResult<D> r = project(set.discretization(), std::span<const Vec<D>>(w), po);
  if (writer && r.system)
    write_projection_system(o.write_system, *r.system, r.unknowns, provenance(app));
  if (writer) note_solve(r);
  refuse_unconverged(r, o, writer);
  if (writer) write_outputs(set, app, r, o);
}

void run(const CLI::App& app, ProjectOptions o) {
  if (o.example) {  // the thesis's case (sphv/thesis_case.hpp): poly6, h = 0.2 unless given
    if (!o.particles.empty()) throw UsageError("--example and --particles exclude each other");
    if (o.kernel.empty()) o.kernel = std::string(kernel_name(kExampleKernel));
    if (o.h == 0.0) o.h = kExampleH;
  } else if (o.particles.empty() || o.kernel.empty() || o.h == 0.0) {
    throw UsageError("--particles, --kernel and --h are required (or use --example)");
  }
  if (o.scheme == "consistent" && app.count("--laplacian"))
    throw UsageError("--laplacian chooses the thesis scheme's fluid rows; --scheme consistent "
                     "always uses fm-exact (docs/method.md §7)");
  const KernelType kernel = kernel_from_name(o.kernel);
  check_support_radius(o.h);
  if (!(std::isfinite(o.tol) && o.tol > 0.0))
    throw UsageError("--tol must be a finite number > 0, got " + std::to_string(o.tol));
  if (!o.box.empty() && o.boundary != "mirror")
    throw UsageError("--box gives the walls of --boundary mirror; the band needs none");
  if (o.max_iterations < 0) throw UsageError("--max-iterations must be >= 0 (0: the solver's default)");
  if (!o.solution.empty() && !o.write_system.empty())
    throw UsageError("--solution scores a q for the system --write-system wrote earlier; give one of them");
  if (o.solution_name.empty() || o.solution_name.find_first_of(" \t\n,") != std::string::npos)
    throw UsageError("--solution-name must be one word without commas, got '" + o.solution_name + "'");
  if (const std::string e = petsc_options_error(o.petsc_options); !e.empty())
    throw UsageError("--petsc-options '" + o.petsc_options + "': " + e);
  AnyReadySet set = o.example ? AnyReadySet(example_set(kernel, o.h)) : load_particles(o.particles, kernel, o.h);
  visit_ready_set(set, [&](auto& s) { run_dim(s, app, o); });
}

std::string solver_list() {
  std::string s;
  for (auto n : solver_names()) s += (s.empty() ? "" : ", ") + std::string(n);
  return s;
}

constexpr const char* kProjectHelp =
    "The pure-SPH Helmholtz-Hodge projection (docs/method.md §4): assemble A q = b with the\n"
    "thesis's difference Laplacian (or Brookshaw's) and Neumann rows at boundary\n"
    "particles, solve it in the least-squares sense, then v = w - grad q (DGAF).\n\n"
    "Sample runs:\n"
    "  sphv project --particles P.csv --kernel poly6 --h 0.2 --velocity \"x*y;-y\" --out R.csv\n"
    "  sphv project --particles P.csv --kernel wendland-c2 --h 0.05 --laplacian brookshaw \\\n"
    "               --solver petsc-gmres-hypre --petsc-options \"-ksp_monitor\" --out R.csv\n"
    "  sphv project --example --out R.csv    (the thesis's case, docs/method.md §4)\n"
    "  mpirun -n 2 sphv project ...   (PETSc solvers on 2 ranks; rank 0 writes)\n"
    "  sphv project --particles P.csv --box \"0,0,1,1\" --boundary mirror --laplacian brookshaw \\\n"
    "               --kernel wendland-c2 --h 0.05 --solver petsc-gmres-hypre --out R.csv\n\n"
    "Boundary: --boundary band (default) writes a Neumann row per boundary particle;\n"
    "--boundary mirror gives each boundary particle the value at its mirror point (its\n"
    "reflection across the walls of --box it lies beyond, from its normal), interpolated\n"
    "from fluid particles, so only fluid particles are unknowns and AMG applies.\n"
    "A particle file has no mirror points: --boundary mirror needs --box (refused without).\n\n"
    "Tolerance: --tol bounds the solver's BACKWARD ERROR, |A^T r|/(|A|^2|q| + |A^T b|) for\n"
    "least-squares solvers, |r'|/(|A||q| + |b'|) for the others (b' = b projected onto\n"
    "range(A)): the default 1e-12 is met by the direct and AMG solvers at every size.\n"
    "It does NOT bound the error of q for an iterative solver: on the thesis's case\n"
    "(Brookshaw rows) cgnr stops at the default 1e-12 and reports convergence while its q\n"
    "differs from the least-squares q by percents (2.6% in the max norm, relative; the\n"
    "figure moves with rounding in A); a smaller --tol (1e-14, 1e-15) brings q close. The\n"
    "report's direct_check gives\n"
    "that error whenever a direct solve is affordable (N <= 2e5), and a note says when it\n"
    "exceeds 1e-6.\n\n"
    "R.csv: one row per particle in input order: x, y[, z], q (zero mean over fluid\n"
    "particles), gradq_*, v_*, div_before, div_after (the scheme's gradient and divergence:\n"
    "difference for thesis, corrected for consistent).\n"
    "S.json: solver (and auto's selection), converged, status, PETSc's reason, iterations,\n"
    "backward error, final_residual |Aq-b|/|b|, histories, direct_check, times, memory,\n"
    "ranks and threads, matrix size, divergence norms, build info.\n"
    "Exit status 3 (and no output) when the solver does not converge.\n\n"
    "Your own solver: --write-system DIR exports A q = b (docs/formats.md §9); solve it\n"
    "anywhere, write q (one value per unknown, in the order of A's rows: a column 'q', one\n"
    "number per line, or a Matrix Market array), then run the same command with\n"
    "--solution q.csv instead of --write-system. sphv scores your q exactly as it scores its\n"
    "own solvers (backward error, |Aq-b|/|b|, the error of q against a direct solution,\n"
    "grad q, v, the divergence after), beside --solver on the same system, prints both\n"
    "rows on stderr, and writes your q's fields to R.csv (the report's `solution` holds\n"
    "the comparison). Exit 3 when your q misses --tol (--accept-unconverged writes anyway).";

void add_solver_options(CLI::App& app, ProjectOptions& o) {
  app.add_option("--solver", o.solver,
                 "linear solver: " + solver_list() +
                     " (default auto: picks from the matrix; `sphv list solvers` explains each)")
      ->check(CLI::IsMember(solver_names()));
  app.add_option("--tol", o.tol, "tolerance on the solver's backward error (default 1e-12; see above)");
  app.add_option("--max-iterations", o.max_iterations, "iteration cap (0: the solver's default)");
  app.add_option("--petsc-options", o.petsc_options,
                 "PETSc options database string for the petsc-* solvers, e.g. \"-ksp_monitor "
                 "-pc_hypre_boomeramg_strong_threshold 0.5\"");
  app.add_option("--direct-check", o.direct_check,
                 "compare q with a direct solution: auto (iterative solvers, N <= 2e5), on, off")
      ->check(CLI::IsMember({"auto", "on", "off"}));
  app.add_option("--write-system", o.write_system,
                 "write A.mtx, b.mtx (Matrix Market) and unknowns.csv into this directory");
  app.add_option("--solution", o.solution,
                 "score this q (your solver's, for the system --write-system wrote) beside --solver's");
  app.add_option("--solution-name", o.solution_name, "what the report calls --solution's q (default solution)");
}

void setup(CLI::App& parent) {
  auto* app = parent.add_subcommand("project", kProjectHelp);
  auto o = std::make_shared<ProjectOptions>();
  app->add_option("--particles", o->particles, "particle CSV file (docs/formats.md)");
  add_kernel_option(*app, o->kernel);
  add_h_option(*app, o->h);
  app->add_flag("--example", o->example, "the thesis's case instead of --particles:\n" + example_help());
  app->add_option("--velocity", o->velocity,
                  "w as \"E1;E2[;E3]\" in x, y[, z] (default: the file's u, v[, w] columns)");
  app->add_option("--laplacian", o->laplacian, "difference (the thesis's, default) or brookshaw")
      ->check(CLI::IsMember({"difference", "brookshaw"}));
  app->add_option("--boundary", o->boundary,
                  "band (the thesis's Neumann rows, default) or mirror (band particles take the "
                  "value at their mirror point; fluid unknowns only, docs/method.md §8.2)")
      ->check(CLI::IsMember({"band", "mirror"}));
  app->add_option("--box", o->box,
                  "with --boundary mirror and --particles: the walls the band lies outside, "
                  "\"x0,y0,x1,y1\" or \"x0,y0,z0,x1,y1,z1\" (sphv layout's --box); mirror "
                  "points come from the normals and these walls");
  app->add_option("--scheme", o->scheme,
                  "thesis (default: docs/method.md §4) or consistent (§7: fm-exact fluid rows, corrected\n"
                  "gradient Neumann rows, corrected divergence b, v = w - corrected grad q)")
      ->check(CLI::IsMember({"thesis", "consistent"}));
  add_solver_options(*app, *o);
  app->add_option("--out", o->out, "result CSV (written atomically)")->required();
  app->add_option("--report", o->report, "solve report JSON (written atomically)");
  app->add_flag("--accept-unconverged", o->accept_unconverged,
                "write the last iterate (exit 0) when the solver does not converge");
  app->callback([app, o] { run(*app, *o); });
}

const Registration reg{"project", setup};

void print_solvers(std::ostream& out) {
  for (auto n : solver_names())
    out << std::left << std::setw(21) << n << solver_description(n) << "\n";
}
const ListTopicRegistration solvers{"solvers", "linear solvers of the projection (docs/method.md §4, §8)",
                                    print_solvers};

}  // namespace
}  // namespace sphv::cli
