// Names, sources and properties of the registered formulas (formulas.hpp),
// read off their descriptors.
#include "sphv/formulas.hpp"

#include "sphv/formulas/evaluate.hpp"

namespace sphv {

namespace {

template <class Id>
using Registry = typename RegistryOf<Id>::type;

template <class Id>
std::optional<std::string_view> undefined(Id f, KernelType k) {
  return Registry<Id>::template visit<2>(f, [k]<class F>() -> std::optional<std::string_view> {
    if constexpr (requires { F::undefined_for(k); })
      return F::undefined_for(k);
    else
      return std::nullopt;
  });
}

template <class Id>
bool linear(Id f) {
  return Registry<Id>::template visit<2>(
      f, []<class F>() { return formula::kLinear<F, formula::Pair<2, Kernel<2>>>; });
}

}  // namespace

std::string_view formula_name(GradientFormula f) { return GradientFormulas::name(f); }
std::string_view formula_name(LaplacianFormula f) { return LaplacianFormulas::name(f); }
std::string_view formula_name(DivergenceFormula f) { return DivergenceFormulas::name(f); }
std::string_view formula_source(GradientFormula f) { return GradientFormulas::source(f); }
std::string_view formula_source(LaplacianFormula f) { return LaplacianFormulas::source(f); }
std::string_view formula_source(DivergenceFormula f) { return DivergenceFormulas::source(f); }
std::optional<GradientFormula> parse_gradient_formula(std::string_view s) {
  return GradientFormulas::parse(s);
}
std::optional<LaplacianFormula> parse_laplacian_formula(std::string_view s) {
  return LaplacianFormulas::parse(s);
}
std::optional<DivergenceFormula> parse_divergence_formula(std::string_view s) {
  return DivergenceFormulas::parse(s);
}

std::optional<std::string_view> formula_undefined(GradientFormula f, KernelType k) { return undefined(f, k); }
std::optional<std::string_view> formula_undefined(LaplacianFormula f, KernelType k) { return undefined(f, k); }
std::optional<std::string_view> formula_undefined(DivergenceFormula f, KernelType k) { return undefined(f, k); }

bool has_pair_weights(GradientFormula f) { return linear(f); }
bool has_pair_weights(LaplacianFormula f) { return linear(f); }
bool has_pair_weights(DivergenceFormula f) { return linear(f); }

}  // namespace sphv
