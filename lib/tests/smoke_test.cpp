// A first end-to-end check of the library: a lattice with a boundary band,
// neighbours, densities and DGAF of a constant (exactly zero, method.md §3).
#include <gtest/gtest.h>

#include "sphv/layout.hpp"
#include "sphv/neighbors.hpp"
#include "sphv/operators.hpp"

TEST(Smoke, DifferenceGradientOfConstantIsZeroOnBandedLattice) {
  using namespace sphv;
  Kernel<2> W(KernelType::Poly6, 0.2);
  LayoutOptions opt;
  opt.dx = 0.05;
  opt.band_width = 0.2;
  auto ps = make_layout<2>(Box<2>{}, opt, W);
  EXPECT_EQ(ps.count(Kind::Fluid), 400u);
  auto nl = find_neighbors(ps, W.h());
  update_density(ps, nl, W);
  Discretization<2> d(ps, nl, W);
  std::vector<double> f(ps.size(), 3.0);
  const auto g = gradient(GradientFormula::Difference, d, f);
  for (const auto& v : g) EXPECT_EQ(v.norm(), 0.0);
}
