// SetupCache (operators.hpp): every formula evaluated from a cache of its
// rows or set-ups gives the same bits as evaluated without one, on the first
// call (which fills the cache) and on later ones (which read it), for every
// row and for a selection of rows. The cache keeps a linear formula's rows
// (set-ups and coefficients), and nothing for the other formulas.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "sphv/layout.hpp"
#include "sphv/operators.hpp"
#include "sphv/particle_system.hpp"

namespace sphv {
namespace {

template <int D>
ParticleSystem<D> jittered_box(KernelType k, double dx) {
  LayoutOptions o;
  o.dx = dx;
  o.jitter = 0.2;
  o.seed = 7;
  const double h = 2.0 * dx;
  o.band_width = h;
  return ParticleSystem<D>(make_layout<D>(Box<D>{}, o, Kernel<D>(k, h)), k, h);
}

/// Bit-for-bit equality (NaN where both are NaN with the same payload).
template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

template <int D>
void expect_cache_changes_no_bit(KernelType kernel, double dx) {
  const auto system = jittered_box<D>(kernel, dx);
  const Discretization<D>& d = system.discretization();
  const auto& ps = system.particles();
  std::vector<double> f(ps.size()), g(ps.size());
  std::vector<Vec<D>> w(ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const Vec<D>& x = ps.x[i];
    f[i] = std::sin(3.0 * x[0]) * x[1] + x[D - 1] * x[D - 1];
    g[i] = std::exp(x[0]) - x[1] * x[1] * x[1];
    for (int a = 0; a < D; ++a) w[i][a] = std::cos(x[a] + a) * x[(a + 1) % D];
  }
  std::vector<Index> some;
  for (std::size_t i = 0; i < ps.size(); i += 3) some.push_back(static_cast<Index>(i));
  const RowSelection rows{std::span<const Index>(some)};

  SetupCache<D> cache(d);
  for (auto formula : kAllLaplacians) {
    SCOPED_TRACE(std::string("laplacian ") + std::string(formula_name(formula)));
    for (const auto* field : {&f, &g, &f}) {  // fills, reads, reads
      EXPECT_TRUE(same_bits(laplacian<D>(formula, cache, *field), laplacian<D>(formula, d, *field)));
      EXPECT_TRUE(same_bits(laplacian<D>(formula, cache, *field, rows),
                            laplacian<D>(formula, d, *field, rows)));
    }
  }
  for (auto formula : kAllGradients) {
    SCOPED_TRACE(std::string("gradient ") + std::string(formula_name(formula)));
    for (const auto* field : {&f, &g}) {
      EXPECT_TRUE(same_bits(gradient<D>(formula, cache, *field), gradient<D>(formula, d, *field)));
      EXPECT_TRUE(same_bits(gradient<D>(formula, cache, *field, rows), gradient<D>(formula, d, *field, rows)));
    }
  }
  for (auto formula : kAllDivergences) {
    SCOPED_TRACE(std::string("divergence ") + std::string(formula_name(formula)));
    for (int pass = 0; pass < 2; ++pass)
      EXPECT_TRUE(same_bits(divergence<D>(formula, cache, std::span<const Vec<D>>(w)),
                            divergence<D>(formula, d, std::span<const Vec<D>>(w))));
  }
}

// The cached rows skip the self pair explicitly; the direct loop includes it
// for formulas that declare self_pair_vanishes (formulas/pair.hpp). These
// tests are what holds that promise: spiky, whose lapW(0) is infinite, is
// the kernel for which the difference Laplacian must not include it.
TEST(SetupCache, ChangesNoBit2D) {
  expect_cache_changes_no_bit<2>(KernelType::WendlandC2, 1.0 / 24);
  expect_cache_changes_no_bit<2>(KernelType::Poly6, 1.0 / 16);
  expect_cache_changes_no_bit<2>(KernelType::Spiky, 1.0 / 16);
  expect_cache_changes_no_bit<2>(KernelType::Cubic, 1.0 / 16);
  expect_cache_changes_no_bit<2>(KernelType::Gaussian, 1.0 / 16);
}

TEST(SetupCache, ChangesNoBit3D) {
  expect_cache_changes_no_bit<3>(KernelType::Quintic, 1.0 / 8);
  expect_cache_changes_no_bit<3>(KernelType::Spiky, 1.0 / 8);
}

TEST(SetupCache, KeepsTheRowsOfLinearFormulas) {
  const auto system = jittered_box<2>(KernelType::WendlandC2, 1.0 / 16);
  const auto& d = system.discretization();
  std::vector<double> f(system.particles().size(), 1.0);
  SetupCache<2> cache(d);
  // The basic Laplacian is a term in f_j (the self pair included), not
  // linear in f_j - f_i, and has no set-up: nothing to keep.
  (void)laplacian<2>(LaplacianFormula::Basic, cache, f);
  EXPECT_EQ(cache.size(), 0u);
  // Linear formulas keep their rows, once each.
  (void)laplacian<2>(LaplacianFormula::FmExact, cache, f);
  (void)laplacian<2>(LaplacianFormula::FmExact, cache, f);
  EXPECT_EQ(cache.size(), 1u);
  (void)laplacian<2>(LaplacianFormula::Difference, cache, f);
  (void)laplacian<2>(LaplacianFormula::Brookshaw, cache, f);
  (void)gradient<2>(GradientFormula::Difference, cache, f);
  EXPECT_EQ(cache.size(), 4u);
  EXPECT_EQ(&cache.discretization(), &d);
}

}  // namespace
}  // namespace sphv
