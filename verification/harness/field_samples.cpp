#include "harness/field_samples.hpp"

#include <limits>

#include "harness/field_cache.hpp"

namespace sphv::harness {

namespace {

/// slot[expr], filled on first use with sample(i) at the particles `where` picks.
template <class T, class Where, class Sample>
const std::vector<T>& sampled(std::map<std::string, std::vector<T>>& slots, const std::string& expr,
                              std::size_t n, T unset, Where&& where, Sample&& sample) {
  auto it = slots.find(expr);
  if (it != slots.end()) return it->second;
  std::vector<T> out(n, unset);
  for (std::size_t i = 0; i < n; ++i)
    if (where(i)) out[i] = sample(i);
  return slots.emplace(expr, std::move(out)).first->second;
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

template <int D>
const std::vector<double>& FieldSamples<D>::values(const std::string& expr) {
  const auto& F = cached_field<expr::ScalarField>(expr, D);
  return sampled(values_, expr, ps_.size(), 0.0, [](std::size_t) { return true; },
                 [&](std::size_t i) { return F.template value<D>(ps_.x[i]); });
}

template <int D>
const std::vector<Vec<D>>& FieldSamples<D>::gradients(const std::string& expr) {
  const auto& F = cached_field<expr::ScalarField>(expr, D);
  return sampled(gradients_, expr, ps_.size(), Vec<D>::Constant(kNaN).eval(),
                 [&](std::size_t i) { return ps_.is_fluid(i); },
                 [&](std::size_t i) { return F.template gradient<D>(ps_.x[i]); });
}

template <int D>
const std::vector<double>& FieldSamples<D>::laplacians(const std::string& expr) {
  const auto& F = cached_field<expr::ScalarField>(expr, D);
  return sampled(laplacians_, expr, ps_.size(), kNaN, [&](std::size_t i) { return ps_.is_fluid(i); },
                 [&](std::size_t i) { return F.template laplacian<D>(ps_.x[i]); });
}

template <int D>
const std::vector<Vec<D>>& FieldSamples<D>::vector_values(const std::string& expr) {
  const auto& F = cached_field<expr::VectorField>(expr, D);
  return sampled(vector_values_, expr, ps_.size(), Vec<D>::Zero().eval(), [](std::size_t) { return true; },
                 [&](std::size_t i) { return F.template value<D>(ps_.x[i]); });
}

template <int D>
const std::vector<double>& FieldSamples<D>::divergences(const std::string& expr) {
  const auto& F = cached_field<expr::VectorField>(expr, D);
  return sampled(divergences_, expr, ps_.size(), kNaN, [&](std::size_t i) { return ps_.is_fluid(i); },
                 [&](std::size_t i) { return F.template divergence<D>(ps_.x[i]); });
}

template class FieldSamples<2>;
template class FieldSamples<3>;

}  // namespace sphv::harness
