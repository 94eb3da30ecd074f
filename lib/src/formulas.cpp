#include "sphv/formulas.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace sphv {

namespace {
template <class E>
struct Named {
  E value;
  std::string_view name, source;
};
constexpr Named<GradientFormula> kGrad[] = {
    {GradientFormula::Basic, "basic", "BGAF (thesis)"},
    {GradientFormula::Difference, "difference", "DGAF (thesis)"},
    {GradientFormula::Symmetric, "symmetric", "SGAF (thesis)"},
    {GradientFormula::Corrected, "corrected", "Bonet & Lok 1999"},
};
constexpr Named<LaplacianFormula> kLap[] = {
    {LaplacianFormula::Basic, "basic", "BLAF (thesis)"},
    {LaplacianFormula::Difference, "difference", "the thesis's new Laplacian"},
    {LaplacianFormula::Brookshaw, "brookshaw", "Brookshaw 1985"},
};
constexpr Named<DivergenceFormula> kDiv[] = {
    {DivergenceFormula::Basic, "basic", "basic divergence"},
    {DivergenceFormula::Difference, "difference", "difference divergence (projection)"},
};

template <class Table, class E>
auto lookup(const Table& table, E v) -> decltype(table[0]) {
  for (const auto& t : table)
    if (t.value == v) return t;
  throw std::logic_error("unknown formula");
}
template <class Table>
auto parse(const Table& table, std::string_view s) -> std::optional<decltype(table[0].value)> {
  for (const auto& t : table)
    if (t.name == s) return t.value;
  return std::nullopt;
}
}  // namespace

std::string_view formula_name(GradientFormula f) { return lookup(kGrad, f).name; }
std::string_view formula_name(LaplacianFormula f) { return lookup(kLap, f).name; }
std::string_view formula_name(DivergenceFormula f) { return lookup(kDiv, f).name; }
std::string_view formula_source(GradientFormula f) { return lookup(kGrad, f).source; }
std::string_view formula_source(LaplacianFormula f) { return lookup(kLap, f).source; }
std::string_view formula_source(DivergenceFormula f) { return lookup(kDiv, f).source; }
std::optional<GradientFormula> parse_gradient_formula(std::string_view s) { return parse(kGrad, s); }
std::optional<LaplacianFormula> parse_laplacian_formula(std::string_view s) { return parse(kLap, s); }
std::optional<DivergenceFormula> parse_divergence_formula(std::string_view s) { return parse(kDiv, s); }

std::optional<std::string_view> formula_undefined(LaplacianFormula f, KernelType k) {
  if (f == LaplacianFormula::Basic && k == KernelType::Spiky)
    return "the basic Laplacian needs lapW(0), which is infinite for the spiky kernel "
           "(W'(0) != 0, so W'/r diverges at r = 0): values are NaN";
  return std::nullopt;
}

template <int D>
Discretization<D>::Discretization(const ParticleSet<D>& p, const NeighborList& n, const Kernel<D>& k)
    : ps(p), nl(n), W(k) {
  if (nl.size() != ps.size())
    throw std::invalid_argument("neighbour list has " + std::to_string(nl.size()) +
                                " rows for " + std::to_string(ps.size()) + " particles");
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (!(std::isfinite(ps.mass[i]) && ps.mass[i] > 0.0))
      throw std::invalid_argument("particle " + std::to_string(i) + " has a non-positive mass");
    if (!(std::isfinite(ps.rho[i]) && ps.rho[i] > 0.0))
      throw std::invalid_argument("particle " + std::to_string(i) +
                                  " has no positive density (call update_density first)");
  }
}

template struct Discretization<2>;
template struct Discretization<3>;

}  // namespace sphv
