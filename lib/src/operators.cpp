// The operators of operators.hpp: each looks up its formula's descriptor in
// the registry (formulas.hpp) and runs the one loop of formulas/evaluate.hpp.
#include "sphv/operators.hpp"

#include <any>
#include <optional>
#include <typeindex>
#include <typeinfo>

#include "sphv/formulas/evaluate.hpp"

namespace sphv {

namespace {

/// rho_i = sum_j m_j W_ij, the self term included (docs/method.md §3); the
/// field the loop hands it is the masses themselves.
template <int D>
struct DensitySummation {
  using Setup = formula::NoSetup;
  static double term(const auto& p, double /*m_i*/, double m_j) { return m_j * p.W_ij(); }
};

/// grad rho_i = sum_j m_j gradW_ij.
template <int D>
struct DensityGradient {
  using Setup = formula::NoSetup;
  static Vec<D> term(const auto& p, double /*m_i*/, double m_j) { return m_j * p.gradW(); }
};

}  // namespace

struct SetupCacheAccess {
  /// Formula F applied to `field` from the cache's rows, computing them on
  /// F's first use; a formula not linear in f_j - f_i runs as it is.
  template <class F, int D, class Value>
  static auto evaluate(SetupCache<D>& cache, std::span<const Value> field, const RowSelection& rows) {
    const Discretization<D>& d = *cache.d_;
    if constexpr (formula::kLinear<F, formula::ProbePair<D>>) {
      // A linear formula keeps its whole rows: later fields are a sparse product.
      if constexpr (requires { F::undefined_for(KernelType{}); })
        if (F::undefined_for(d.W.type())) return formula::evaluate<F>(d, field, rows);  // NaN
      using Kept = formula::LinearRows<F, D>;
      std::any& slot = cache.by_formula_[std::type_index(typeid(F))];
      if (!slot.has_value()) slot = formula::linear_rows<F>(formula::view_of(d), d.W);
      return formula::evaluate<F>(formula::view_of(d), *std::any_cast<Kept>(&slot), field, rows);
    } else {
      return formula::evaluate<F>(d, field, rows);
    }
  }
};

template <int D>
std::vector<double> summed_density(const ParticleSet<D>& ps, const NeighborList& nl,
                                   const Kernel<D>& W) {
  // Densities are not known yet: the view has no volumes.
  return formula::evaluate<DensitySummation<D>>(formula::View<D>{ps, nl}, W,
                                                std::span<const double>(ps.mass));
}

template <int D>
void update_density(ParticleSet<D>& ps, const NeighborList& nl, const Kernel<D>& W) {
  const auto rho = summed_density(ps, nl, W);
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (!ps.rho_prescribed[i]) ps.rho[i] = rho[i];
}

template <int D>
std::vector<Vec<D>> density_gradient(const Discretization<D>& d) {
  return formula::evaluate<DensityGradient<D>>(d, std::span<const double>(d.ps.mass));
}

template <int D>
std::vector<Vec<D>> gradient(GradientFormula formula, const Discretization<D>& d,
                             std::span<const double> f, const RowSelection& rows) {
  return GradientFormulas::visit<D>(formula, [&]<class F>() { return formula::evaluate<F>(d, f, rows); });
}

template <int D>
std::vector<double> laplacian(LaplacianFormula formula, const Discretization<D>& d,
                              std::span<const double> f, const RowSelection& rows) {
  return LaplacianFormulas::visit<D>(formula, [&]<class F>() { return formula::evaluate<F>(d, f, rows); });
}

template <int D>
std::vector<Vec<D>> vector_laplacian(LaplacianFormula formula, const Discretization<D>& d,
                                     std::span<const Vec<D>> w) {
  formula::detail::check_field_size(w.size(), d.ps.size());
  // A formula whose coefficients need a finished per-particle set-up (the
  // consistent Laplacians' L_i and B_i, docs/method.md §7) makes a pass for
  // it on every call; from a SetupCache it makes it once for the D
  // components, with the same bits as D separate calls (operators.hpp). The
  // others sum their set-up, if any, in the pass itself (formulas/evaluate.hpp)
  // and run directly: storing their coefficients costs more than it saves
  // (the difference Laplacian's 1 + D values a pair: 69 -> 106 ms, 2D 10^6,
  // 1 thread, README "Performance", seventh pass).
  const bool setup_pass = LaplacianFormulas::visit<D>(
      formula, []<class F>() { return formula::kSetupHasOwnPass<F, formula::ProbePair<D>>; });
  std::optional<SetupCache<D>> cache;
  if (setup_pass) cache.emplace(d);
  std::vector<Vec<D>> out(w.size());
  std::vector<double> comp(w.size());
  for (int k = 0; k < D; ++k) {
    for (std::size_t i = 0; i < w.size(); ++i) comp[i] = w[i][k];
    const auto lap = cache ? laplacian(formula, *cache, std::span<const double>(comp)) : laplacian(formula, d, comp);
    for (std::size_t i = 0; i < w.size(); ++i) out[i][k] = lap[i];
  }
  return out;
}

template <int D>
std::vector<double> divergence(DivergenceFormula formula, const Discretization<D>& d,
                               std::span<const Vec<D>> w, const RowSelection& rows) {
  return DivergenceFormulas::visit<D>(formula, [&]<class F>() { return formula::evaluate<F>(d, w, rows); });
}

template <int D>
std::vector<Vec<D>> gradient(GradientFormula formula, SetupCache<D>& cache, std::span<const double> f,
                             const RowSelection& rows) {
  return GradientFormulas::visit<D>(
      formula, [&]<class F>() { return SetupCacheAccess::evaluate<F>(cache, f, rows); });
}

template <int D>
std::vector<double> laplacian(LaplacianFormula formula, SetupCache<D>& cache, std::span<const double> f,
                              const RowSelection& rows) {
  return LaplacianFormulas::visit<D>(
      formula, [&]<class F>() { return SetupCacheAccess::evaluate<F>(cache, f, rows); });
}

template <int D>
std::vector<double> divergence(DivergenceFormula formula, SetupCache<D>& cache,
                               std::span<const Vec<D>> w, const RowSelection& rows) {
  return DivergenceFormulas::visit<D>(
      formula, [&]<class F>() { return SetupCacheAccess::evaluate<F>(cache, w, rows); });
}

#define SPHV_INSTANTIATE(D)                                                                       \
  template std::vector<double> summed_density<D>(const ParticleSet<D>&, const NeighborList&,      \
                                                 const Kernel<D>&);                               \
  template void update_density<D>(ParticleSet<D>&, const NeighborList&, const Kernel<D>&);        \
  template std::vector<Vec<D>> density_gradient<D>(const Discretization<D>&);                     \
  template std::vector<Vec<D>> gradient<D>(GradientFormula, const Discretization<D>&,             \
                                           std::span<const double>, const RowSelection&);         \
  template std::vector<double> laplacian<D>(LaplacianFormula, const Discretization<D>&,           \
                                            std::span<const double>, const RowSelection&);        \
  template std::vector<Vec<D>> vector_laplacian<D>(LaplacianFormula, const Discretization<D>&,    \
                                                   std::span<const Vec<D>>);                      \
  template std::vector<double> divergence<D>(DivergenceFormula, const Discretization<D>&,         \
                                             std::span<const Vec<D>>, const RowSelection&);     \
  template std::vector<Vec<D>> gradient<D>(GradientFormula, SetupCache<D>&, std::span<const double>, \
                                           const RowSelection&);                                  \
  template std::vector<double> laplacian<D>(LaplacianFormula, SetupCache<D>&,                     \
                                            std::span<const double>, const RowSelection&);        \
  template std::vector<double> divergence<D>(DivergenceFormula, SetupCache<D>&,                   \
                                             std::span<const Vec<D>>, const RowSelection&);
SPHV_INSTANTIATE(2)
SPHV_INSTANTIATE(3)
#undef SPHV_INSTANTIATE

}  // namespace sphv
