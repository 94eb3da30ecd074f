// The "flow" case kind: runs of the time stepper (docs/method.md §5) on flows
// with known answers (flow_problems.hpp), as rows of the results table.
//
// A study sweep selects it with "kind": "flow" and one operator entry
//   {"operator": "flow", "formulas": [VARIANT...], "fields": [{"name": PROBLEM, "expr": "..."}]}
// with PROBLEM a registered flow problem (flow::problem_names(): cavity,
// poiseuille, taylor-green, thesis-block; "expr" is free text naming the
// known answer, recorded, not parsed)
// and VARIANT one of kVariants below. The level's cells give n, the path's
// h/dx the support, the sweep's kernel the kernel; "params" may set
// "t_end" and "re". A run that blows up (FlowError, SolveFailure) gives NaN
// errors, so a check fails on it rather than passing silently.
//
// Rows (region "all"; errors are absolute, on the velocity scale U = 1); the
// `case` column is the case's name plus "/<quantity>": first the problem's
// own (FlowProblemType::scored_metrics: e.g. taylor-green/decay-rate,
// poiseuille/u, cavity/u-centreline), then for every problem
//   <problem>/divergence        l2: final RMS of div v; linf: the largest RMS over the run
//   <problem>/density           linf: max_t max_i |rho_i/rho0 - 1| (disorder)
#include <cmath>
#include <limits>
#include <stdexcept>

#include "harness/case.hpp"
#include "harness/flow_problems.hpp"

namespace sphv::harness {
namespace {

struct Variant {
  const char* name;
  const char* description;
  Advection advection;
  LaplacianFormula laplacian;
  const char* solver;
  bool shifting;
};

constexpr Variant kVariants[] = {
    {"thesis", "Lagrangian, difference Laplacians, cgnr (method.md §5 as written)",
     Advection::Lagrangian, LaplacianFormula::Difference, "cgnr", false},
    {"lagrangian-brookshaw", "Lagrangian, Brookshaw Laplacians, cholmod", Advection::Lagrangian,
     LaplacianFormula::Brookshaw, "cholmod", false},
    {"lagrangian-brookshaw-shifting", "as lagrangian-brookshaw plus Lind et al. 2012 shifting",
     Advection::Lagrangian, LaplacianFormula::Brookshaw, "cholmod", true},
    {"eulerian-difference", "fixed particles (Lind & Stansby 2016), difference Laplacians",
     Advection::Eulerian, LaplacianFormula::Difference, "cholmod", false},
    {"eulerian-brookshaw", "fixed particles, Brookshaw Laplacians (sphv simulate's default)",
     Advection::Eulerian, LaplacianFormula::Brookshaw, "cholmod", false},
};

const Variant& find_variant(const std::string& name) {
  for (const auto& v : kVariants)
    if (name == v.name) return v;
  std::string known;
  for (const auto& v : kVariants) known += (known.empty() ? "" : ", ") + std::string(v.name);
  throw std::invalid_argument("flow: unknown variant '" + name + "' (known: " + known + ")");
}

flow::FlowSettings settings_for(const CaseSpec& c, const Level& level) {
  flow::FlowSettings s = flow::default_settings(c.field);
  const Variant& v = find_variant(c.formula);
  s.advection = v.advection;
  s.viscous_laplacian = s.projection_laplacian = v.laplacian;
  s.solver = v.solver;
  s.shifting = v.shifting;
  s.kernel = c.kernel;
  s.n = level.cells;
  s.h_ratio = level.h / level.dx;
  if (c.params.contains("t_end")) s.t_end = c.params.at("t_end").get<double>();
  if (c.params.contains("re")) s.re = c.params.at("re").get<double>();
  return s;
}

void validate(const CaseSpec& c) {
  if (c.op != "flow") throw std::invalid_argument("flow cases have the operator 'flow', not '" + c.op + "'");
  if (c.dim != 2) throw std::invalid_argument("flow cases are 2D");
  flow::default_settings(c.field);  // unknown problem: throws
  find_variant(c.formula);
  for (const auto& [key, value] : c.params.items())
    if (key != "t_end" && key != "re")
      throw std::invalid_argument("flow: unknown param '" + key + "' (known: t_end, re)");
}

std::vector<ResultRow> run(const CaseSpec& c, const LevelGeometry<2>& g) {
  const flow::FlowSettings s = settings_for(c, g.level);
  flow::FlowResult r = flow::run_flow(s);
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const bool ok = r.failure.empty();
  auto metric = [&](const std::string& k) {
    const auto it = r.metrics.find(k);
    return ok && it != r.metrics.end() ? it->second : kNaN;
  };
  std::vector<ResultRow> rows;
  auto add = [&](const std::string& field, const char* norm, double error) {
    ResultRow row;
    row.study = c.study;
    // One convergence sequence per quantity: the runner pairs levels by
    // (case, region, norm), so the quantity is part of the case name.
    row.case_name = c.name() + "/" + field.substr(field.find('/') + 1);
    row.op = c.op;
    row.formula = c.formula;
    row.kernel = std::string(kernel_name(c.kernel));
    row.field = field;
    row.layout = c.layout.name;
    row.jitter = c.layout.jitter;
    row.path = c.path.name;
    row.level = g.level.index;
    row.n_particles = r.fluid_particles;
    row.dx = g.level.dx;
    row.h = g.level.h;
    row.h_over_dx = g.level.h / g.level.dx;
    row.region = "all";
    row.norm = norm;
    row.error = error;
    row.dim = 2;
    row.band = true;
    row.field_expr = c.field_expr;
    rows.push_back(std::move(row));
  };
  const std::string& p = c.field;
  for (const auto& m : flow::find_problem(p).scored_metrics())
    add(p + "/" + m.quantity, m.norm.c_str(), metric(m.metric));
  add(p + "/divergence", "l2", metric("final_div_l2"));
  add(p + "/divergence", "linf", metric("max_div_l2"));
  add(p + "/density", "linf", metric("max_density_error"));
  return rows;
}

const CaseRegistration reg{{
    .name = "flow",
    .description = "time-stepper runs (method.md §5) on flows with known answers: Taylor-Green "
                   "decay, Poiseuille from rest, cavity vs Ghia, the thesis's block",
    .validate = validate,
    .run2 = run,
    .run3 = [](const CaseSpec&, const LevelGeometry<3>&) -> std::vector<ResultRow> {
      throw std::invalid_argument("flow cases are 2D");
    },
    .all_formulas =
        [](const std::string&) {
          std::vector<std::string> v;
          for (const auto& x : kVariants) v.emplace_back(x.name);
          return v;
        },
    // A run solves a projection at every step; per pair about a projection
    // case's direct solve (runner.cpp's balancing needs no more than that).
    .cost_per_pair = [](const CaseSpec&) { return 500.0; },
}};

}  // namespace
}  // namespace sphv::harness
