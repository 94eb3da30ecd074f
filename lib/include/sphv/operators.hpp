#pragma once
// Particle approximations (docs/method.md §3) evaluated at every particle, or
// at a selection of rows (result k belongs to particle rows(k)). Each formula
// is a descriptor (formulas.hpp) run by one loop (formulas/evaluate.hpp): in
// parallel over rows, each row reduced by one thread in neighbour order, so
// results do not depend on the thread count; nothing is allocated per pair.
#include <any>
#include <map>
#include <span>
#include <typeindex>
#include <vector>

#include "sphv/formulas.hpp"

namespace sphv {

/// Density summation rho_i = sum_j m_j W_ij (self included), every particle.
template <int D>
std::vector<double> summed_density(const ParticleSet<D>& ps, const NeighborList& nl,
                                   const Kernel<D>& W);

/// Sets rho_i by summation wherever it is not prescribed (boundary particles
/// keep rho0, docs/method.md §4).
template <int D>
void update_density(ParticleSet<D>& ps, const NeighborList& nl, const Kernel<D>& W);

/// grad rho_i = sum_j m_j gradW_ij (the density gradient of the difference Laplacian).
template <int D>
std::vector<Vec<D>> density_gradient(const Discretization<D>& d);

/// Gradient of the scalar field f (one value per particle).
template <int D>
std::vector<Vec<D>> gradient(GradientFormula formula, const Discretization<D>& d,
                             std::span<const double> f, const RowSelection& rows = {});

/// Laplacian of the scalar field f; NaN everywhere when
/// formula_undefined(formula, kernel) says the formula has no value.
template <int D>
std::vector<double> laplacian(LaplacianFormula formula, const Discretization<D>& d,
                              std::span<const double> f, const RowSelection& rows = {});

/// Laplacian of a vector field, component by component (docs/method.md §3).
template <int D>
std::vector<Vec<D>> vector_laplacian(LaplacianFormula formula, const Discretization<D>& d,
                                     std::span<const Vec<D>> w);

/// Divergence of the vector field w.
template <int D>
std::vector<double> divergence(DivergenceFormula formula, const Discretization<D>& d,
                               std::span<const Vec<D>> w, const RowSelection& rows = {});

/// What a linear formula computes from the particles alone, kept for many
/// fields on one discretization: its rows (every row's set-up, e.g. L_i and
/// B_i of the Fatehi-Manzari family, and every pair's coefficient c_ij), so
/// that a later field is a sparse product. Every formula with a set-up is
/// linear; the others (BGAF, SGAF, the basic divergence and Laplacian) run
/// as they are. The overloads below fill it on a formula's first use. Results are
/// bit-identical with and without a cache (the same numbers are summed in the
/// same order). Memory: one coefficient per neighbour pair per linear
/// formula used. Valid while the discretization's particles and neighbours
/// stay as they were; not for use by two threads at once.
template <int D>
class SetupCache {
 public:
  explicit SetupCache(const Discretization<D>& d) : d_(&d) {}
  const Discretization<D>& discretization() const { return *d_; }
  /// How many formulas' rows it holds.
  std::size_t size() const { return by_formula_.size(); }

 private:
  friend struct SetupCacheAccess;
  const Discretization<D>* d_;
  std::map<std::type_index, std::any> by_formula_;  ///< LinearRows<F, D>, by typeid(F)
};

/// As above, from a cache of d's set-ups.
template <int D>
std::vector<Vec<D>> gradient(GradientFormula formula, SetupCache<D>& cache,
                             std::span<const double> f, const RowSelection& rows = {});
template <int D>
std::vector<double> laplacian(LaplacianFormula formula, SetupCache<D>& cache,
                              std::span<const double> f, const RowSelection& rows = {});
template <int D>
std::vector<double> divergence(DivergenceFormula formula, SetupCache<D>& cache,
                               std::span<const Vec<D>> w, const RowSelection& rows = {});

}  // namespace sphv
