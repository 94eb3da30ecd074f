// Case kind "projection": the pure-SPH Helmholtz–Hodge projection of
// docs/method.md §4 (sphv::project: assemble A q = b, least squares, fluid mean of
// q removed, grad q by DGAF, v = w - grad q).
//
// Fields (the `field` column names the field and, after a colon, the
// quantity scored; the `formula` column is "<laplacian>+<solver>", and a
// study may give the formula so, e.g. "difference+cgnr", or as a bare
// Laplacian name that takes params.solver; "consistent" in place of the
// Laplacian is docs/method.md §7's consistent scheme, e.g. "consistent+spqr",
// whose grad q and divergences are the corrected ones):
//  - "thesis-block": the thesis's case (paper Fig. 4-5, sphv/thesis_case.hpp):
//    w = (0.5, 0) at the fluid particles inside the central 0.2 x 0.2 square,
//    0 elsewhere, on the level's lattice.
//    Scored: div_before and div_after = |difference divergence| of w and v
//    (the exact divergence of the projected field is 0). The thesis reports
//    no number; these rows are the numbers.
//  - "hodge-trig": an exact decomposition w = v + grad q on [0,1]^D with
//    q = prod_k cos(pi x_k) (so dq/dn = 0 on the walls) and v the curl of the
//    stream function psi = prod_k sin^2(pi x_k) (2D: v = (psi_y, -psi_x);
//    3D: v = curl (0, 0, psi) = (psi_y, -psi_x, 0)), divergence-free with
//    v . n = 0 on the walls. Derivatives are symbolic (expr/field.hpp).
//    Scored: q (both with their fluid means removed), grad q, v (Euclidean
//    norm of the error vector), div_before, div_after.
//  - With an iterative solver (cgnr, gmres, petsc-*: !is_direct_solver),
//    both fields also score q_vs_direct = |q - q_direct|, q_direct the
//    solution of the same system by spqr (exact least squares): the solver's
//    own error, apart from the discretisation's (docs/method.md §8).
// A solve that does not converge scores NaN (and the runner's checks see it).
// Params: "solver" (default spqr: exact least squares, fast at these sizes),
// "tolerance" (default kDefaultSolverTolerance; cgnr: kCgnrStudyTolerance),
// "boundary" ("band", the thesis's and the default, or "mirror": docs/method.md
// §8.2, mirror points from the normals and the level's box). Mirror rows
// carry "+mirror" at the end of their formula ("brookshaw+spqr+mirror"), so
// that they sit beside the band's rows without replacing them.
#include "harness/projection_cases.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "expr/field.hpp"
#include "harness/case.hpp"
#include "sphv/mirror_boundary.hpp"
#include "sphv/projection.hpp"
#include "sphv/thesis_case.hpp"

namespace sphv::harness {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kDefaultSolver = "spqr";
/// The reference of q_vs_direct: exact least squares (as the default solver).
constexpr const char* kDirectSolver = "spqr";
/// cgnr's tolerance in studies (run() says why).
constexpr double kCgnrStudyTolerance = 1e-15;

/// The formula's suffix of the mirrored boundary's rows.
constexpr std::string_view kMirrorSuffix = "+mirror";

/// The boundary treatment of a case: params.boundary, or a "+mirror" formula.
BoundaryTreatment boundary_of(const CaseSpec& c) {
  const std::string_view f = c.formula;
  if (f.size() > kMirrorSuffix.size() && f.substr(f.size() - kMirrorSuffix.size()) == kMirrorSuffix)
    return BoundaryTreatment::Mirror;
  if (!c.params.contains("boundary")) return BoundaryTreatment::Band;
  const auto b = parse_boundary(c.params["boundary"].get<std::string>());
  if (!b)
    throw std::invalid_argument("projection param boundary must be 'band' or 'mirror', not '" +
                                c.params["boundary"].get<std::string>() + "'");
  return *b;
}
std::string boundary_suffix(const CaseSpec& c) {
  return boundary_of(c) == BoundaryTreatment::Mirror ? std::string(kMirrorSuffix) : "";
}

/// "difference+cgnr" -> ("difference", "cgnr"); a bare Laplacian takes params.solver.
std::pair<std::string, std::string> split_formula(const CaseSpec& c) {
  std::string f = c.formula;
  if (f.size() > kMirrorSuffix.size() && f.substr(f.size() - kMirrorSuffix.size()) == kMirrorSuffix)
    f.resize(f.size() - kMirrorSuffix.size());
  const auto plus = f.find('+');
  if (plus != std::string::npos) return {f.substr(0, plus), f.substr(plus + 1)};
  return {f,
          c.params.contains("solver") ? c.params["solver"].get<std::string>() : kDefaultSolver};
}
std::string solver_of(const CaseSpec& c) { return split_formula(c).second; }
std::string laplacian_of(const CaseSpec& c) { return split_formula(c).first; }
/// The formula's first part names the consistent scheme, or the thesis's Laplacian.
constexpr const char* kConsistent = "consistent";
bool consistent(const CaseSpec& c) { return laplacian_of(c) == kConsistent; }

/// q and the stream function of "hodge-trig", derived once per dimension.
struct Hodge {
  explicit Hodge(int dim)
      : q(dim == 2 ? "cos(pi*x)*cos(pi*y)" : "cos(pi*x)*cos(pi*y)*cos(pi*z)", dim),
        psi(dim == 2 ? "sin(pi*x)^2*sin(pi*y)^2" : "sin(pi*x)^2*sin(pi*y)^2*sin(pi*z)^2", dim) {}
  expr::ScalarField q, psi;
  template <int D>
  Vec<D> v(const Vec<D>& x) const {
    const Vec<D> g = psi.gradient<D>(x);
    Vec<D> out = Vec<D>::Zero();
    out[0] = g[1];
    out[1] = -g[0];
    return out;
  }
};
const Hodge& hodge(int dim) {
  static std::mutex m;
  static std::map<int, std::unique_ptr<Hodge>> cache;
  std::lock_guard lock(m);
  auto& h = cache[dim];
  if (!h) h = std::make_unique<Hodge>(dim);
  return *h;
}

void validate(const CaseSpec& c) {
  if (c.op != "projection")
    throw std::invalid_argument("unknown operator '" + c.op + "' for kind 'projection' (known: projection)");
  const auto lap = parse_laplacian_formula(laplacian_of(c));
  if (!consistent(c) && (!lap || !has_pair_weights(*lap)))
    throw std::invalid_argument("the projection's Laplacian is one with pair weights ('difference', "
                                "'brookshaw', ...) or the scheme 'consistent', not '" + laplacian_of(c) + "' (formula '" + c.formula + "')");
  const std::string s = solver_of(c);
  bool known = false;
  for (auto n : solver_names()) known |= (n == s);
  if (!known) throw std::invalid_argument("unknown solver '" + s + "' (sphv list solvers)");
  if (c.field != "thesis-block" && c.field != "hodge-trig")
    throw std::invalid_argument("projection field must be 'thesis-block' or 'hodge-trig', not '" +
                                c.field + "'");
  if (c.field == "thesis-block" && c.dim != 2)
    throw std::invalid_argument("the thesis's case is 2D");
  boundary_of(c);  // throws for an unknown boundary
}

template <int D>
std::vector<ResultRow> scored(const CaseSpec& c, const LevelGeometry<D>& g, const std::string& quantity,
                              const std::vector<double>& err) {
  CaseSpec s = c;
  s.field = c.field + ":" + quantity;
  s.field_properties = nullptr;  // the quantity is not field_expr (a placeholder)
  s.formula = laplacian_of(c) + "+" + solver_of(c) + boundary_suffix(c);
  return error_rows<D>(s, g, err);
}

template <int D>
std::vector<ResultRow> run(const CaseSpec& c, const LevelGeometry<D>& g) {
  const auto& ps = g.ps;
  const std::size_t n = ps.size();
  const bool thesis = c.field == "thesis-block";
  std::vector<Vec<D>> w(n, Vec<D>::Zero());
  if constexpr (D == 2) {
    if (thesis) w = thesis_case::velocity(ps);
  }
  if (!thesis) {
    const Hodge& H = hodge(D);
    for (std::size_t i = 0; i < n; ++i) w[i] = H.v<D>(ps.x[i]) + H.q.gradient<D>(ps.x[i]);
  }
  ProjectionOptions opt;
  if (consistent(c))
    opt.scheme = SchemeKind::Consistent;
  else
    opt.laplacian = *parse_laplacian_formula(laplacian_of(c));
  opt.solver = solver_of(c);
  opt.boundary = boundary_of(c);
  if (opt.boundary == BoundaryTreatment::Mirror) opt.mirror_points = mirror_points_from_normals(ps, g.box);
  if (c.params.contains("tolerance")) {
    opt.solver_options.tolerance = c.params["tolerance"].get<double>();
  } else if (opt.solver == "cgnr") {
    // cgnr's backward error does not bound q's error (solvers.hpp): at the
    // default 1e-12 its q is 20% off on the thesis's case, at 1e-15 2e-7.
    // The study scores the discretisation, so cgnr solves to 1e-15.
    opt.solver_options.tolerance = kCgnrStudyTolerance;
  }
  // An iterative solver's q is also scored against a direct solution of the
  // same system (q_vs_direct below), so the library's own check is not needed.
  const bool iterative = !is_direct_solver(opt.solver);
  if (iterative) opt.direct_check = DirectCheck::Never;
  const ProjectionResult<D> r = project(g.disc, std::span<const Vec<D>>(w), opt);
  const bool ok = r.report.converged;

  std::vector<ResultRow> rows;
  auto add = [&](const std::string& quantity, const std::vector<double>& err) {
    auto part = scored<D>(c, g, quantity, ok ? err : std::vector<double>(n, kNaN));
    rows.insert(rows.end(), part.begin(), part.end());
  };
  std::vector<double> e(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) e[i] = std::abs(r.div_before[i]);
  add("div_before", e);
  for (std::size_t i = 0; i < n; ++i) e[i] = std::abs(r.div_after[i]);
  add("div_after", e);
  if (iterative) {
    // docs/method.md §8: a converged iterative status bounds the backward
    // error, not q's error; this row is that error, against the direct
    // least-squares solution (both with the fluid mean removed).
    ProjectionOptions direct = opt;
    direct.solver = kDirectSolver;
    direct.solver_options = SolverOptions{};
    const ProjectionResult<D> d = project(g.disc, std::span<const Vec<D>>(w), direct);
    const bool both = ok && d.report.converged;
    for (std::size_t i = 0; i < n; ++i) e[i] = both ? std::abs(r.q[i] - d.q[i]) : kNaN;
    add("q_vs_direct", e);
  }
  if (thesis) return rows;

  const Hodge& H = hodge(D);
  std::vector<double> q_exact(n);
  for (std::size_t i = 0; i < n; ++i) q_exact[i] = H.q.value<D>(ps.x[i]);
  remove_fluid_mean(ps, std::span<double>(q_exact));
  for (std::size_t i = 0; i < n; ++i) e[i] = std::abs(r.q[i] - q_exact[i]);
  add("q", e);
  for (std::size_t i = 0; i < n; ++i) e[i] = (r.grad_q[i] - H.q.gradient<D>(ps.x[i])).norm();
  add("gradq", e);
  for (std::size_t i = 0; i < n; ++i) e[i] = (r.v[i] - H.v<D>(ps.x[i])).norm();
  add("v", e);
  return rows;
}

std::vector<std::string> all_formulas(const std::string& op) {
  std::vector<std::string> out;
  if (op == "projection")
    for (const char* s : {"cgnr", "spqr", "cholmod"})
      for (const char* lap : {"difference", "brookshaw", kConsistent}) out.push_back(std::string(lap) + "+" + s);
  return out;
}

/// Measured with `sphv verify --study full --profile` (microseconds per
/// particle pair of the levels, against ~0.02 for an operator case): cgnr's
/// ~10^4 iterations 200-250; a direct solve of the band system 6 in 2D and 27
/// in 3D (fill-in grows with the dimension); of the mirrored system, half
/// the unknowns' bandwidth, 2.5.
double cost_per_pair(const CaseSpec& c) {
  if (solver_of(c) == "cgnr") return 11000.0;
  if (boundary_of(c) == BoundaryTreatment::Mirror) return 125.0;
  return c.dim == 3 ? 1400.0 : 300.0;
}

const CaseRegistration kRegistration{CaseKind{
    "projection",
    "the Helmholtz-Hodge projection (method.md §4): the thesis's case and an exact decomposition",
    validate, run<2>, run<3>, all_formulas, cost_per_pair}};

using nlohmann::json;

/// The thesis's two Laplacians, and beside them the consistent scheme (docs/method.md §7).
const std::vector<std::string> kThesisRows = {"difference", "brookshaw"};
const std::vector<std::string> kWithConsistent = {"difference", "brookshaw", kConsistent};

json sweep(int dim, json kernels, json layouts, json paths, const char* field,
           std::vector<std::string> solvers, const std::vector<std::string>& rows = kThesisRows) {
  json formulas = json::array();
  for (const auto& s : solvers)
    for (const auto& lap : rows) formulas.push_back(lap + "+" + s);
  return {{"kind", "projection"},
          {"dim", dim},
          {"kernels", kernels},
          {"layouts", layouts},
          {"band", {true}},
          {"paths", paths},
          {"operators",
           json::array({{{"operator", "projection"},
                         {"formulas", formulas},
                         // The expression is not used by this kind (the field is built in);
                         // the study schema asks for one.
                         {"fields", json::array({{{"name", field}, {"expr", dim == 2 ? "0;0" : "0;0;0"}}})}}})}};
}

/// The thesis's level (19 cells, h = 3.8 dx = 0.2) and two refinements at its
/// h/dx: dx / sqrt(2) and dx / 2.
json thesis_refinement_path() {
  const int cells = thesis_case::kCellsPerSide;
  return json::array({{{"path", "fixed-ratio"},
                       {"ratio", thesis_case::kSupportOverSpacing},
                       {"cells", {cells, std::lround(cells * std::sqrt(2.0)), 2 * cells}}}});
}

}  // namespace

json projection_mirror_sweeps() {
  const json lattice = {{"layout", "lattice"}};
  const json jittered = {{"layout", "jittered"}, {"jitter", 0.3}, {"seed", 2}};
  const json thesis_path = thesis_refinement_path();
  const json mirror = {{"boundary", "mirror"}};
  // The formulas carry the suffix too ("<lap>+spqr+mirror"): the study names
  // its cases by formula, and the band's sweeps have the same cases otherwise.
  const std::string kMirrorSolver = std::string("spqr") + std::string(kMirrorSuffix);
  json sweeps = json::array();
  const std::string thesis_kernel(kernel_name(thesis_case::kKernel));
  auto with_mirror = [&](json sw) {
    sw["params"] = mirror;
    return sw;
  };
  sweeps.push_back(with_mirror(sweep(2, {thesis_kernel}, {lattice}, thesis_path, "thesis-block", {kMirrorSolver})));
  const json paths2 = json::array({{{"path", "fixed-ratio"}, {"ratio", 3}, {"cells", {10, 14, 20, 28, 40}}}});
  sweeps.push_back(with_mirror(sweep(2, {"poly6", "wendland-c2"}, {lattice, jittered}, paths2, "hodge-trig", {kMirrorSolver})));
  sweeps.push_back(with_mirror(sweep(3, {"poly6", "wendland-c2"}, {lattice},
                                     json::array({{{"path", "fixed-ratio"}, {"ratio", 2.5}, {"cells", {6, 8, 10}}}}),
                                     "hodge-trig", {kMirrorSolver})));
  return sweeps;
}

json projection_study_sweeps(bool quick) {
  const json lattice = {{"layout", "lattice"}};
  const json jittered = {{"layout", "jittered"}, {"jitter", 0.3}, {"seed", 2}};
  const json thesis_path = thesis_refinement_path();
  json sweeps = json::array();
  const std::string thesis_kernel(kernel_name(thesis_case::kKernel));
  sweeps.push_back(sweep(2, {thesis_kernel}, {lattice}, thesis_path, "thesis-block",
                         quick ? std::vector<std::string>{"spqr"}
                               : std::vector<std::string>{"cgnr", "spqr", "cholmod"}));
  sweeps.push_back(sweep(2, {thesis_kernel}, {lattice}, thesis_path, "thesis-block", {"spqr"}, {kConsistent}));
  if (quick) {
    // docs/method.md §7's figures: Wendland C2, h/dx = 3, 12/24/36 cells, the
    // thesis's system beside the consistent one, on the lattice and on 0.3
    // jitter (the default study has these kernels and layouts on paths2).
    const json figure_path = json::array({{{"path", "fixed-ratio"}, {"ratio", 3}, {"cells", {12, 24, 36}}}});
    sweeps.push_back(sweep(2, {"wendland-c2"}, {lattice, jittered}, figure_path, "hodge-trig", {"spqr"},
                           {"difference", kConsistent}));
    sweeps.push_back(sweep(2, {"poly6"}, {lattice},
                           json::array({{{"path", "fixed-ratio"}, {"ratio", 3}, {"cells", {10, 14, 20}}}}),
                           "hodge-trig", {"spqr"}));
    return sweeps;
  }
  const json paths2 = json::array({{{"path", "fixed-ratio"}, {"ratio", 3}, {"cells", {10, 14, 20, 28, 40}}},
                                   {{"path", "fixed-ratio"}, {"ratio", 4}, {"cells", {10, 14, 20, 28, 40}}},
                                   {{"path", "fixed-h"}, {"h", 0.2}, {"cells", {10, 14, 20, 28, 40}}},
                                   {{"path", "h-sqrt-dx"}, {"c", 0.5}, {"cells", {16, 25, 36, 49}}}});
  sweeps.push_back(sweep(2, {"poly6", "wendland-c2", "cubic"}, {lattice, jittered}, paths2, "hodge-trig", {"spqr"}));
  sweeps.push_back(sweep(2, {"poly6", "wendland-c2", "cubic"}, {lattice, jittered}, paths2, "hodge-trig", {"spqr"},
                         {kConsistent}));
  sweeps.push_back(sweep(3, {"poly6", "wendland-c2"}, {lattice},
                         json::array({{{"path", "fixed-ratio"}, {"ratio", 2.5}, {"cells", {6, 8, 10}}}}),
                         "hodge-trig", {"spqr"}));
  sweeps.push_back(sweep(3, {"poly6", "wendland-c2"}, {lattice, jittered},
                         json::array({{{"path", "fixed-ratio"}, {"ratio", 2.5}, {"cells", {6, 8, 10}}}}),
                         "hodge-trig", {"spqr"}, {kConsistent}));
  return sweeps;
}

}  // namespace sphv::harness
