// Case kind "external": an operator case whose values come from another
// code's values.csv (external_cases.hpp). The geometry is the runner's
// LevelGeometry, rebuilt from the manifest's layout and path, and the errors
// go through error_rows(), so the rows are those of the built-in operator
// cases with the formula external:NAME.
#include <cmath>
#include <map>
#include <memory>
#include <mutex>

#include <fmt/format.h>

#include "expr/field.hpp"
#include "harness/case.hpp"
#include "harness/field_cache.hpp"
#include "harness/external_cases.hpp"
#include "harness/external_values.hpp"

namespace sphv::harness::external {
namespace {

using nlohmann::json;

// Relative agreement required between a manifest's dx and h and its path's
// (both are printed with 17 significant digits: they round-trip exactly; the
// slack only absorbs a hand-written decimal).
constexpr double kLevelTolerance = 1e-12;

bool close(double a, double b) { return std::abs(a - b) <= kLevelTolerance * std::max(std::abs(a), std::abs(b)); }

const json& level_entry(const CaseSpec& c, int k) { return c.params.at("levels").at(static_cast<std::size_t>(k)); }

void validate(const CaseSpec& c) {
  if (c.op != "gradient" && c.op != "laplacian" && c.op != "divergence")
    throw std::invalid_argument("unknown operator '" + c.op + "' (known: gradient, laplacian, divergence)");
  if (c.formula.rfind("external:", 0) != 0)
    throw std::invalid_argument("the formula of an external case is external:NAME");
  const bool vector = c.field_expr.find(';') != std::string::npos;
  if (vector != (c.op == "divergence"))
    throw std::invalid_argument(c.op == "divergence" ? "the divergence needs a vector field"
                                                     : "the " + c.op + " needs a scalar field");
  if (!c.params.contains("dir") || !c.params.contains("id") || !c.params.contains("levels") ||
      !c.params["levels"].is_array())
    throw std::invalid_argument("external cases come from a manifest (sphv cases score)");
  const auto& levels = c.params["levels"];
  if (levels.size() != c.path.cells.size())
    throw std::invalid_argument(fmt::format("{} levels listed, its path has {}", levels.size(),
                                            c.path.cells.size()));
  for (std::size_t k = 0; k < levels.size(); ++k) {
    const Level l = level_of(c.path, static_cast<int>(k));
    const json& lv = levels[k];
    for (const char* key : {"dx", "h", "n_particles", "values", "case_line"})
      if (!lv.contains(key)) throw std::invalid_argument(fmt::format("level {} has no '{}'", k, key));
    if (!lv["dx"].is_number() || !lv["h"].is_number() || !close(lv["dx"].get<double>(), l.dx) ||
        !close(lv["h"].get<double>(), l.h))
      throw std::invalid_argument(fmt::format(
          "level {}: dx = {}, h = {} in the manifest, but its path {} gives dx = {}, h = {}", k,
          lv["dx"].dump(), lv["h"].dump(), c.path.label(), l.dx, l.h));
    if (!lv["values"].is_string() || !lv["case_line"].is_string() || !lv["n_particles"].is_number_unsigned())
      throw std::invalid_argument(fmt::format("level {}: 'values', 'case_line' or 'n_particles' has the wrong type", k));
  }
  if (vector)
    (void)expr::VectorField::from_list(c.field_expr, c.dim);
  else
    (void)expr::ScalarField(c.field_expr, c.dim);
}

template <int D>
std::vector<ResultRow> run(const CaseSpec& c, const LevelGeometry<D>& g) {
  const json& lv = level_entry(c, g.level.index);
  const auto& ps = g.ps;
  const std::string id = c.params["id"].get<std::string>();
  const std::size_t n = lv["n_particles"].get<std::size_t>();
  if (n != ps.size())
    throw ExternalError(fmt::format(
        "{}/manifest.json: case {} level {}: n_particles = {}, but its layout has {} particles",
        c.params["dir"].get<std::string>(), id, g.level.index, n, ps.size()));
  const std::filesystem::path file =
      std::filesystem::path(c.params["dir"].get<std::string>()) / lv["values"].get<std::string>();
  const auto values = read_values(file, lv["case_line"].get<std::string>(), values_columns(c.op, D), n);
  std::vector<double> err(ps.size(), 0.0);
  if (c.op == "divergence") {
    const auto& exact = g.fields.divergences(c.field_expr);
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.is_fluid(i)) err[i] = std::abs(values[0][i] - exact[i]);
  } else if (c.op == "laplacian") {
    const auto& exact = g.fields.laplacians(c.field_expr);
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.is_fluid(i)) err[i] = std::abs(values[0][i] - exact[i]);
  } else {
    const auto& exact = g.fields.gradients(c.field_expr);
    for (std::size_t i = 0; i < ps.size(); ++i) {
      if (!ps.is_fluid(i)) continue;
      Vec<D> gi;
      for (int a = 0; a < D; ++a) gi[a] = values[static_cast<std::size_t>(a)][i];
      err[i] = (gi - exact[i]).norm();  // as operator_cases.cpp
    }
  }
  return error_rows<D>(c, g, err);
}

const CaseRegistration kRegistration{CaseKind{
    kExternalKind,
    "another code's operator values (values.csv) on exported operator cases (sphv cases score)",
    validate, run<2>, run<3>, nullptr, nullptr}};

}  // namespace
}  // namespace sphv::harness::external
