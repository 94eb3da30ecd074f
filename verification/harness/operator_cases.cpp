// Case kind "operator": the particle approximations of docs/method.md §3
// (gradient, Laplacian, divergence) against manufactured solutions whose exact
// derivatives are derived symbolically (expr/field.hpp). For every fluid
// particle the error is |approx - exact| (Euclidean norm for the gradient);
// boundary-band particles carry field values but are not scored.
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "expr/field.hpp"
#include "harness/case.hpp"
#include "harness/field_cache.hpp"
#include "harness/mutants.hpp"
#include "sphv/operators.hpp"

namespace sphv::harness {
namespace {

std::string mutation_of(const CaseSpec& c) {
  return c.params.contains("mutation") ? c.params["mutation"].get<std::string>() : "";
}

void validate(const CaseSpec& c) {
  const bool vector = c.field_expr.find(';') != std::string::npos;
  if (c.op == "gradient") {
    if (!parse_gradient_formula(c.formula))
      throw std::invalid_argument("unknown gradient formula '" + c.formula + "'");
  } else if (c.op == "laplacian") {
    // A formula undefined for the kernel (basic Laplacian with spiky) is not
    // an error: its rows record NaN, as the operators return (formulas.hpp).
    if (!parse_laplacian_formula(c.formula))
      throw std::invalid_argument("unknown Laplacian formula '" + c.formula + "'");
  } else if (c.op == "divergence") {
    if (!parse_divergence_formula(c.formula))
      throw std::invalid_argument("unknown divergence formula '" + c.formula + "'");
  } else {
    throw std::invalid_argument("unknown operator '" + c.op +
                                "' for kind 'operator' (known: gradient, laplacian, divergence)");
  }
  if (vector != (c.op == "divergence"))
    throw std::invalid_argument(c.op == "divergence"
                                    ? "the divergence needs a vector field \"E1;E2[;E3]\""
                                    : "the " + c.op + " needs a scalar field");
  const std::string m = mutation_of(c);
  if (!m.empty() && !is_known_mutation(m))
    throw std::invalid_argument("unknown mutation '" + m + "'");
  try {
    if (vector)
      (void)cached_field<expr::VectorField>(c.field_expr, c.dim);
    else
      (void)cached_field<expr::ScalarField>(c.field_expr, c.dim);
  } catch (const expr::ParseError& e) {
    throw std::invalid_argument("field '" + c.field + "' = \"" + c.field_expr + "\": " + e.what());
  }
}

template <int D>
std::vector<ResultRow> run(const CaseSpec& c, const LevelGeometry<D>& g) {
  const auto& ps = g.ps;
  std::vector<double> err(ps.size(), 0.0);
  if (c.op == "divergence") {
    const auto& w = g.fields.vector_values(c.field_expr);
    const auto& exact = g.fields.divergences(c.field_expr);
    const auto div = divergence<D>(*parse_divergence_formula(c.formula), g.setups, w);
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.is_fluid(i)) err[i] = std::abs(div[i] - exact[i]);
    return error_rows<D>(c, g, err);
  }
  const auto& f = g.fields.values(c.field_expr);
  if (c.op == "gradient") {
    const auto& exact = g.fields.gradients(c.field_expr);
    const auto grad = gradient<D>(*parse_gradient_formula(c.formula), g.setups, f);
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.is_fluid(i)) err[i] = (grad[i] - exact[i]).norm();
  } else {
    const auto& exact = g.fields.laplacians(c.field_expr);
    const auto formula = *parse_laplacian_formula(c.formula);
    const bool mutant =
        formula == LaplacianFormula::Difference && mutation_of(c) == kMutationDropGradRho;
    const auto lap = mutant ? difference_laplacian_without_grad_rho<D>(g.disc, f)
                            : laplacian<D>(formula, g.setups, f);
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.is_fluid(i)) err[i] = std::abs(lap[i] - exact[i]);
  }
  return error_rows<D>(c, g, err);
}

std::vector<std::string> all_formulas(const std::string& op) {
  std::vector<std::string> out;
  if (op == "gradient")
    for (auto f : kAllGradients) out.emplace_back(formula_name(f));
  if (op == "laplacian")
    for (auto f : kAllLaplacians) out.emplace_back(formula_name(f));
  if (op == "divergence")
    for (auto f : kAllDivergences) out.emplace_back(formula_name(f));
  return out;
}

/// The Fatehi-Manzari family's set-up (two SVDs per particle) makes it the
/// dearest operator: per pair 1.7x the others in 2D and 8x in 3D, measured
/// with `sphv verify --study full --profile`; the rest alike.
double cost_per_pair(const CaseSpec& c) {
  if (c.op != "laplacian" || (c.formula != "fm-exact" && c.formula != "fatehi-manzari")) return 1.0;
  return c.dim == 3 ? 8.0 : 1.7;
}

const CaseRegistration kRegistration{CaseKind{
    "operator",
    "SPH gradient, Laplacian and divergence formulas against manufactured solutions (docs/method.md §3)",
    validate, run<2>, run<3>, all_formulas, cost_per_pair}};

}  // namespace
}  // namespace sphv::harness
