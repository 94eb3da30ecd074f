// The Z-order of points (spatial_order.hpp).
#include "sphv/spatial_order.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <string>

namespace sphv {

namespace {

/// Bits of each cell coordinate in a 64-bit key: 32 in 2D, 21 in 3D.
template <int D>
constexpr int kBits = 64 / D;

/// The Morton key: bit b of coordinate k goes to bit D b + k.
template <int D>
std::uint64_t interleave(const std::array<std::uint64_t, D>& c) {
  std::uint64_t key = 0;
  for (int b = 0; b < kBits<D>; ++b)
    for (int k = 0; k < D; ++k) key |= ((c[static_cast<std::size_t>(k)] >> b) & 1u) << (D * b + k);
  return key;
}

}  // namespace

template <int D>
std::vector<std::size_t> spatial_order(std::span<const Vec<D>> points, double cell) {
  if (!(std::isfinite(cell) && cell > 0.0))
    throw std::invalid_argument("spatial_order: the cell side must be finite and positive, got " +
                                std::to_string(cell));
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  if (points.empty()) return order;
  Vec<D> lo = points[0];
  for (const Vec<D>& x : points) lo = lo.cwiseMin(x);
  // Coordinates beyond the key's range (a domain of more than 2^21 cells a
  // side in 3D) share the last cell: the order stays valid, only coarser.
  const double top = static_cast<double>((std::uint64_t{1} << kBits<D>) - 1);
  std::vector<std::uint64_t> key(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::array<std::uint64_t, D> c{};
    for (int k = 0; k < D; ++k)
      c[static_cast<std::size_t>(k)] = static_cast<std::uint64_t>(std::min(top, std::floor((points[i][k] - lo[k]) / cell)));
    key[i] = interleave<D>(c);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
  return order;
}

template std::vector<std::size_t> spatial_order<2>(std::span<const Vec<2>>, double);
template std::vector<std::size_t> spatial_order<3>(std::span<const Vec<3>>, double);

}  // namespace sphv
