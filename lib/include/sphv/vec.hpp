#pragma once
// Fixed-size geometry types shared by every part of sphv.
#include <Eigen/Core>
#include <cstdint>

namespace sphv {

/// A point or vector in D dimensions (D = 2 or 3).
template <int D>
using Vec = Eigen::Matrix<double, D, 1>;

/// A D x D matrix (the corrected gradient's renormalisation tensor).
template <int D>
using Mat = Eigen::Matrix<double, D, D>;

/// Particle index type used by neighbour lists (4 bytes: 10^6 particles with
/// ~13 neighbours each fit in ~55 MB, see README "Performance").
using Index = std::uint32_t;

}  // namespace sphv
