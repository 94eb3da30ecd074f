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

/// The outer product a b^T, entry (r, c) = a_r b_c, written out. Eigen's
/// product of two fixed-size vectors, inside a pair loop, compiles to a call
/// per pair (perf, corrected gradient at 2D 10^6: 30 % of its time in it);
/// this is the same products, inlined.
template <int R, int C>
inline Eigen::Matrix<double, R, C> outer(const Eigen::Matrix<double, R, 1>& a,
                                         const Eigen::Matrix<double, C, 1>& b) {
  Eigen::Matrix<double, R, C> m;
  for (int c = 0; c < C; ++c)
    for (int r = 0; r < R; ++r) m(r, c) = a[r] * b[c];
  return m;
}

/// Particle index type used by neighbour lists (4 bytes: 10^6 particles with
/// ~13 neighbours each fit in ~55 MB, see README "Performance").
using Index = std::uint32_t;

}  // namespace sphv
