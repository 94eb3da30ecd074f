#include "harness/field_samples.hpp"

#include <limits>
#include <type_traits>

#include "harness/field_cache.hpp"

namespace sphv::harness {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Which particles a quantity is sampled at: the field itself everywhere
/// (the operators read the band's values), its exact derivatives at the
/// fluid particles only (the only ones scored), NaN elsewhere.
enum class At { every_particle, fluid_only };

/// slots[expr], filled on first use with sample(i).
template <class T, int D, class Sample>
const std::vector<T>& sampled(std::map<std::string, std::vector<T>>& slots, const std::string& expr,
                              const ParticleSet<D>& ps, At at, Sample&& sample) {
  auto it = slots.find(expr);
  if (it != slots.end()) return it->second;
  std::vector<T> out(ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (at == At::every_particle || ps.is_fluid(i)) {
      out[i] = sample(ps.x[i]);
    } else if constexpr (std::is_same_v<T, double>) {
      out[i] = kNaN;
    } else {
      out[i] = T::Constant(kNaN);
    }
  }
  return slots.emplace(expr, std::move(out)).first->second;
}

}  // namespace

template <int D>
const std::vector<double>& FieldSamples<D>::values(const std::string& expr) {
  const auto& F = cached_field<expr::ScalarField>(expr, D);
  return sampled(values_, expr, ps_, At::every_particle,
                 [&](const Vec<D>& x) { return F.template value<D>(x); });
}

template <int D>
const std::vector<Vec<D>>& FieldSamples<D>::gradients(const std::string& expr) {
  const auto& F = cached_field<expr::ScalarField>(expr, D);
  return sampled(gradients_, expr, ps_, At::fluid_only,
                 [&](const Vec<D>& x) { return F.template gradient<D>(x); });
}

template <int D>
const std::vector<double>& FieldSamples<D>::laplacians(const std::string& expr) {
  const auto& F = cached_field<expr::ScalarField>(expr, D);
  return sampled(laplacians_, expr, ps_, At::fluid_only,
                 [&](const Vec<D>& x) { return F.template laplacian<D>(x); });
}

template <int D>
const std::vector<Vec<D>>& FieldSamples<D>::vector_values(const std::string& expr) {
  const auto& F = cached_field<expr::VectorField>(expr, D);
  return sampled(vector_values_, expr, ps_, At::every_particle,
                 [&](const Vec<D>& x) { return F.template value<D>(x); });
}

template <int D>
const std::vector<double>& FieldSamples<D>::divergences(const std::string& expr) {
  const auto& F = cached_field<expr::VectorField>(expr, D);
  return sampled(divergences_, expr, ps_, At::fluid_only,
                 [&](const Vec<D>& x) { return F.template divergence<D>(x); });
}

template class FieldSamples<2>;
template class FieldSamples<3>;

}  // namespace sphv::harness
