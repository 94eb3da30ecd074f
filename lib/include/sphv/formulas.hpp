#pragma once
// The SPH particle approximations of docs/method.md §3: which formulas
// exist, by name, and where each is written (once, as a descriptor in
// sphv/formulas/: its name, source, per-particle setup, per-pair term and
// row finish; pair.hpp says what a descriptor holds).
//
// A formula is named by an enum value so studies can iterate over formulas
// and reports can print them; the registries below tie each value to its
// descriptor, and everything else derives from them: kAll*, the names,
// formula_undefined, the operators (operators.hpp), the projection rows
// (projection.hpp), `sphv eval` columns, `sphv list formulas` and the
// benchmarks. Adding a formula is an enum value, its descriptor and its
// registry entry.
#include <array>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <type_traits>
#include <utility>

#include "sphv/discretization.hpp"
#include "sphv/formulas/consistent_laplacians.hpp"
#include "sphv/formulas/divergences.hpp"
#include "sphv/formulas/gradients.hpp"
#include "sphv/formulas/laplacians.hpp"

namespace sphv {

enum class GradientFormula {
  Basic,       ///< BGAF: sum_j V_j f_j gradW_ij
  Difference,  ///< DGAF: (1/rho_i) sum_j m_j (f_j - f_i) gradW_ij
  Symmetric,   ///< SGAF: rho_i sum_j m_j (f_i/rho_i^2 + f_j/rho_j^2) gradW_ij
  Corrected,   ///< Bonet & Lok 1999: L_i sum_j V_j (f_j - f_i) gradW_ij
};
enum class LaplacianFormula {
  Basic,       ///< BLAF: sum_j V_j f_j lapW_ij (self term included)
  Difference,  ///< the thesis's: (1/rho_i) sum_j m_j (f_j - f_i)[lapW_ij - (2/rho_i) gradW_ij . grad rho_i]
  Brookshaw,   ///< Brookshaw 1985: 2 sum_j V_j (f_i - f_j) (r_ij . gradW_ij) / (r^2 + eta^2)
  FatehiManzari,  ///< Fatehi & Manzari 2011, B_i from the moment condition (docs/method.md §7)
  FmExact,     ///< the same sum, B_i exact for every quadratic (docs/method.md §7)
};
enum class DivergenceFormula {
  Basic,       ///< sum_j V_j w_j . gradW_ij
  Difference,  ///< (1/rho_i) sum_j m_j (w_j - w_i) . gradW_ij
  Corrected,   ///< sum_a [L_i sum_j V_j (w_a,j - w_a,i) gradW_ij]_a (docs/method.md §7)
};

/// One registry entry: an enum value and its descriptor (a template on D).
template <auto Id, template <int> class Descriptor>
struct FormulaEntry {
  static constexpr auto id = Id;
  template <int D>
  using at = Descriptor<D>;
};

/// The formulas of one operator, in enum order (checked at compile time).
template <class First, class... Rest>
struct FormulaRegistry {
  using Id = std::remove_const_t<decltype(First::id)>;
  static constexpr std::size_t size = 1 + sizeof...(Rest);
  static constexpr std::array<Id, size> ids = {First::id, Rest::id...};

  /// fn.template operator()<Descriptor<D>>() for the descriptor of `id`.
  template <int D, class Fn>
  static decltype(auto) visit(Id id, Fn&& fn) {
    return visit_from<D, First, Rest...>(id, std::forward<Fn>(fn));
  }
  /// fn.template operator()<Descriptor<D>, id>() for every entry, in order.
  template <int D, class Fn>
  static void for_each(Fn&& fn) {
    fn.template operator()<typename First::template at<D>, First::id>();
    (fn.template operator()<typename Rest::template at<D>, Rest::id>(), ...);
  }
  static constexpr std::string_view name(Id id) {
    return visit<2>(id, []<class F>() { return F::name; });
  }
  static constexpr std::string_view source(Id id) {
    return visit<2>(id, []<class F>() { return F::source; });
  }
  static constexpr std::optional<Id> parse(std::string_view s) {
    for (Id id : ids)
      if (name(id) == s) return id;
    return std::nullopt;
  }
  /// Entry k holds enum value k, so kAll* lists every value once, in order.
  static constexpr bool in_enum_order() {
    for (std::size_t k = 0; k < size; ++k)
      if (static_cast<std::size_t>(ids[k]) != k) return false;
    return true;
  }

 private:

  template <int D, class E, class... Es, class Fn>
  static decltype(auto) visit_from(Id id, Fn&& fn) {
    if constexpr (sizeof...(Es) == 0) {
      if (id != E::id) throw std::logic_error("unknown formula");
      return fn.template operator()<typename E::template at<D>>();
    } else {
      if (id == E::id) return fn.template operator()<typename E::template at<D>>();
      return visit_from<D, Es...>(id, std::forward<Fn>(fn));
    }
  }
};

using GradientFormulas =
    FormulaRegistry<FormulaEntry<GradientFormula::Basic, formula::BasicGradient>,
                    FormulaEntry<GradientFormula::Difference, formula::DifferenceGradient>,
                    FormulaEntry<GradientFormula::Symmetric, formula::SymmetricGradient>,
                    FormulaEntry<GradientFormula::Corrected, formula::CorrectedGradient>>;
using LaplacianFormulas =
    FormulaRegistry<FormulaEntry<LaplacianFormula::Basic, formula::BasicLaplacian>,
                    FormulaEntry<LaplacianFormula::Difference, formula::DifferenceLaplacian>,
                    FormulaEntry<LaplacianFormula::Brookshaw, formula::BrookshawLaplacian>,
                    FormulaEntry<LaplacianFormula::FatehiManzari, formula::FatehiManzariLaplacian>,
                    FormulaEntry<LaplacianFormula::FmExact, formula::FmExactLaplacian>>;
using DivergenceFormulas =
    FormulaRegistry<FormulaEntry<DivergenceFormula::Basic, formula::BasicDivergence>,
                    FormulaEntry<DivergenceFormula::Difference, formula::DifferenceDivergence>,
                    FormulaEntry<DivergenceFormula::Corrected, formula::CorrectedDivergence>>;

static_assert(GradientFormulas::in_enum_order() && LaplacianFormulas::in_enum_order() &&
                  DivergenceFormulas::in_enum_order(),
              "registry entries must list the enum values in order");

inline constexpr auto kAllGradients = GradientFormulas::ids;
inline constexpr auto kAllLaplacians = LaplacianFormulas::ids;
inline constexpr auto kAllDivergences = DivergenceFormulas::ids;

/// The registry of a formula enum.
template <class Id>
struct RegistryOf;
template <>
struct RegistryOf<GradientFormula> {
  using type = GradientFormulas;
};
template <>
struct RegistryOf<LaplacianFormula> {
  using type = LaplacianFormulas;
};
template <>
struct RegistryOf<DivergenceFormula> {
  using type = DivergenceFormulas;
};

/// Names used in CLI options, CSV columns and results tables: basic,
/// difference, symmetric, corrected, brookshaw, fatehi-manzari, fm-exact
/// (a CSV column writes '-' as '_': lap_fm_exact).
std::string_view formula_name(GradientFormula f);
std::string_view formula_name(LaplacianFormula f);
std::string_view formula_name(DivergenceFormula f);
/// The thesis's acronym (BGAF, DGAF, SGAF, BLAF) or the source, for reports.
std::string_view formula_source(GradientFormula f);
std::string_view formula_source(LaplacianFormula f);
std::string_view formula_source(DivergenceFormula f);
std::optional<GradientFormula> parse_gradient_formula(std::string_view s);
std::optional<LaplacianFormula> parse_laplacian_formula(std::string_view s);
std::optional<DivergenceFormula> parse_divergence_formula(std::string_view s);

/// Why a formula gives no number for a kernel, if it does not (the basic
/// Laplacian needs lapW(0), infinite for spiky). Operators then return NaN.
std::optional<std::string_view> formula_undefined(GradientFormula f, KernelType k);
std::optional<std::string_view> formula_undefined(LaplacianFormula f, KernelType k);
std::optional<std::string_view> formula_undefined(DivergenceFormula f, KernelType k);

/// Whether a formula is linear in the differences f_j - f_i with per-pair
/// weights (what a row of the projection matrix needs, projection.hpp).
bool has_pair_weights(GradientFormula f);
bool has_pair_weights(LaplacianFormula f);
bool has_pair_weights(DivergenceFormula f);

}  // namespace sphv
