// The Z-order of points (spatial_order.hpp): a permutation, deterministic,
// and Morton's defining property: on a grid of 2^k x 2^k cells the first
// quarter of the curve is the lower-left quadrant, recursively.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

#include "sphv/spatial_order.hpp"

namespace sphv {
namespace {

/// One point at the centre of each cell of an m x m grid of unit cells, shuffled.
std::vector<Vec<2>> shuffled_cell_centres(int m) {
  std::vector<Vec<2>> p;
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) p.push_back(Vec<2>(i + 0.5, j + 0.5));
  std::shuffle(p.begin(), p.end(), std::mt19937(3));
  return p;
}

TEST(SpatialOrder, IsAPermutation) {
  const auto p = shuffled_cell_centres(13);
  std::vector<std::size_t> order = spatial_order(std::span<const Vec<2>>(p), 1.0);
  std::sort(order.begin(), order.end());
  std::vector<std::size_t> all(p.size());
  std::iota(all.begin(), all.end(), std::size_t{0});
  EXPECT_EQ(order, all);
}

TEST(SpatialOrder, EachQuarterOfTheCurveIsAQuadrant) {
  const int m = 16;
  const auto p = shuffled_cell_centres(m);
  const std::vector<std::size_t> order = spatial_order(std::span<const Vec<2>>(p), 1.0);
  const std::size_t quarter = p.size() / 4;
  // Bit 0 of the key is x's, bit 1 y's: the quadrants come in the order
  // (x low, y low), (x high, y low), (x low, y high), (x high, y high).
  for (std::size_t q = 0; q < 4; ++q)
    for (std::size_t r = q * quarter; r < (q + 1) * quarter; ++r) {
      const Vec<2>& x = p[order[r]];
      EXPECT_EQ(x[0] >= m / 2, (q & 1u) != 0) << "position " << r;
      EXPECT_EQ(x[1] >= m / 2, (q & 2u) != 0) << "position " << r;
    }
  // Consecutive points of the curve are never far apart on average: the
  // Z-order's jumps are rare (the mean step over a 16 x 16 grid is < 2 cells).
  double step = 0.0;
  for (std::size_t r = 1; r < order.size(); ++r) step += (p[order[r]] - p[order[r - 1]]).norm();
  EXPECT_LT(step / static_cast<double>(order.size() - 1), 2.0);
}

TEST(SpatialOrder, PointsInOneCellKeepTheirOrderIn3D) {
  const std::vector<Vec<3>> p = {Vec<3>(1.5, 0.2, 0.2), Vec<3>(0.1, 0.1, 0.1), Vec<3>(1.2, 0.9, 0.3),
                                 Vec<3>(0.9, 0.5, 0.5), Vec<3>(0.2, 0.3, 0.4)};
  // Cells of side 1: points 1, 3, 4 share cell (0,0,0); 0 and 2 cell (1,0,0).
  const std::vector<std::size_t> expected = {1, 3, 4, 0, 2};
  EXPECT_EQ(spatial_order(std::span<const Vec<3>>(p), 1.0), expected);
}

TEST(SpatialOrder, RefusesACellThatIsNotPositive) {
  const std::vector<Vec<2>> p = {Vec<2>(0, 0)};
  EXPECT_THROW(spatial_order(std::span<const Vec<2>>(p), 0.0), std::invalid_argument);
  EXPECT_THROW(spatial_order(std::span<const Vec<2>>(p), -1.0), std::invalid_argument);
  EXPECT_TRUE(spatial_order(std::span<const Vec<2>>(), 1.0).empty());
}

}  // namespace
}  // namespace sphv
