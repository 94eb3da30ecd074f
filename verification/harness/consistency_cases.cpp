// Case kind "consistency": identities between formulas, evaluated on real
// particle sets, whose "error" is the residual of the identity per particle.
//
// laplacian-derivation / difference: method.md §3 derives the thesis's
// difference Laplacian from
//     rho lap f = lap(rho f) - f lap rho - 2 grad f . grad rho
// with SPH estimates of each term:
//     lap(rho f)_i ~ sum_j m_j f_j lapW_ij,   (f lap rho)_i ~ f_i sum_j m_j lapW_ij,
//     grad f_i = DGAF (lib gradient), grad rho_i = sum_j m_j gradW_ij (lib).
// The residual |lap_difference_i - (1/rho_i)[...]| must be roundoff on any
// particle set; it is what detects a change of the grad rho term, which the
// lattice checks cannot see (grad rho = 0 on a lattice by symmetry). The self
// term j = i cancels between the first two sums and is left out of both (it
// is infinite for spiky).
#include <cmath>
#include <stdexcept>

#include "expr/field.hpp"
#include "harness/case.hpp"
#include "harness/mutants.hpp"
#include "sphv/operators.hpp"

namespace sphv::harness {
namespace {

void validate(const CaseSpec& c) {
  if (c.op != "laplacian-derivation")
    throw std::invalid_argument("unknown operator '" + c.op +
                                "' for kind 'consistency' (known: laplacian-derivation)");
  if (c.formula != "difference")
    throw std::invalid_argument("laplacian-derivation applies to the 'difference' formula only");
  if (c.field_expr.find(';') != std::string::npos)
    throw std::invalid_argument("laplacian-derivation needs a scalar field");
  try {
    (void)expr::ScalarField(c.field_expr, c.dim);
  } catch (const expr::ParseError& e) {
    throw std::invalid_argument("field '" + c.field + "': " + e.what());
  }
}

template <int D>
std::vector<ResultRow> run(const CaseSpec& c, const LevelGeometry<D>& g) {
  const auto& ps = g.ps;
  const expr::ScalarField F(c.field_expr, D);
  std::vector<double> f(ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i) f[i] = F.template value<D>(ps.x[i]);
  const bool mutant = c.params.value("mutation", std::string()) == kMutationDropGradRho;
  const auto lap = mutant ? difference_laplacian_without_grad_rho<D>(g.disc, f)
                          : laplacian<D>(LaplacianFormula::Difference, g.disc, f);
  const auto grad = gradient<D>(GradientFormula::Difference, g.disc, f);
  const auto grad_rho = density_gradient<D>(g.disc);
  std::vector<double> residual(ps.size(), 0.0);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (!ps.is_fluid(i)) continue;
    double lap_rho_f = 0.0, lap_rho = 0.0;
    for (Index j : g.nl.row(i)) {
      if (j == i) continue;
      const double l = g.kernel.lapW(ps.displacement(i, j).norm());
      lap_rho_f += ps.mass[j] * f[j] * l;
      lap_rho += ps.mass[j] * l;
    }
    const double rho = ps.rho[i];
    const double derived = (lap_rho_f - f[i] * lap_rho - 2.0 * grad[i].dot(grad_rho[i])) / rho;
    residual[i] = std::abs(lap[i] - derived);
  }
  return error_rows<D>(c, g, residual);
}

const CaseRegistration kRegistration{CaseKind{
    "consistency",
    "identities between formulas on real particle sets (residual as the error), e.g. the "
    "difference Laplacian against its derivation (method.md §3)",
    validate, run<2>, run<3>,
    [](const std::string& op) {
      return op == "laplacian-derivation" ? std::vector<std::string>{"difference"}
                                          : std::vector<std::string>{};
    },
    nullptr}};

}  // namespace
}  // namespace sphv::harness
