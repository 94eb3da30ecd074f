// Moving-least-squares point interpolation (point_sampler.hpp): exact for
// linear fields on disordered particles, Shepard fallback where the fit is
// impossible, periodic images honoured.
#include <gtest/gtest.h>

#include "sphv/layout.hpp"
#include "sphv/neighbors.hpp"
#include "sphv/operators.hpp"
#include "sphv/point_sampler.hpp"

namespace {
using namespace sphv;

TEST(PointSampler, ReproducesLinearFieldsOnAJitteredSet) {
  Kernel<2> W(KernelType::WendlandC2, 0.15);
  LayoutOptions opt;
  opt.dx = 0.05;
  opt.jitter = 0.3;
  auto ps = make_layout<2>(Box<2>{}, opt, W);
  update_density(ps, find_neighbors(ps, W.h()), W);
  std::vector<double> f(ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i) f[i] = 1.0 + 2.0 * ps.x[i][0] - 3.0 * ps.x[i][1];
  // Points inside and next to the edge (one-sided supports).
  std::vector<Vec<2>> pts = {Vec<2>(0.5, 0.5), Vec<2>(0.013, 0.77), Vec<2>(0.99, 0.01),
                             Vec<2>(0.31, 0.999)};
  const std::vector<std::uint8_t> all(ps.size(), 1);
  PointSampler<2> s(ps, all, W, pts);
  const auto got = s.interpolate(std::span<const double>(f));
  for (std::size_t p = 0; p < pts.size(); ++p)
    EXPECT_NEAR(got[p], 1.0 + 2.0 * pts[p][0] - 3.0 * pts[p][1], 1e-11) << "point " << p;
  EXPECT_EQ(s.shepard_fallbacks(), 0u);
}

TEST(PointSampler, FallsBackToShepardWithTooFewSourcesAndHonoursPeriodicity) {
  Kernel<2> W(KernelType::WendlandC2, 0.3);
  ParticleSet<2> ps;
  ps.add(Vec<2>(0.05, 0.5), 1.0, Kind::Fluid, Vec<2>::Zero(), 1.0);
  ps.add(Vec<2>(0.5, 0.5), 1.0, Kind::Fluid, Vec<2>::Zero(), 1.0);
  ps.periodic.period = Vec<2>(1.0, 0.0);
  ps.update_periodicity();
  const std::vector<double> f = {7.0, -1.0};
  const std::vector<std::uint8_t> only_first = {1, 0};
  // (0.95, 0.5) sees particle 0 only through the periodic image at distance 0.1.
  std::vector<Vec<2>> pts = {Vec<2>(0.95, 0.5), Vec<2>(0.5, 0.5)};
  PointSampler<2> s(ps, only_first, W, pts);
  const auto got = s.interpolate(std::span<const double>(f));
  EXPECT_DOUBLE_EQ(got[0], 7.0);  // one source: Shepard average = its value
  EXPECT_TRUE(s.has_sources(0));
  EXPECT_FALSE(s.has_sources(1));  // 0.45 away from the only source
  EXPECT_EQ(got[1], 0.0);
  EXPECT_EQ(s.shepard_fallbacks(), 1u);
}

}  // namespace
