#pragma once
// The monomials x_{a_1} x_{a_2} ... x_{a_R} of degree R in the D components
// of a vector, one per multiset a_1 <= ... <= a_R: the distinct entries of
// the symmetric tensor x (x) x (x) ... (x) x. The consistent Laplacians'
// moment sums (consistent_laplacians.hpp) are sums of such tensors over the
// neighbours, weighted, so they need C(D+R-1, R) sums each instead of D^R
// (docs/method.md §7): 41 instead of 108 per pair in 3D.
//
// The order is lexicographic: degree 2 in 2D is x0 x0, x0 x1, x1 x1, the
// order in which the consistent Laplacians number the quadratics y_c y_d
// (c <= d). Each monomial of degree R >= 2 is one of degree R - 1 (its first
// R - 1 indices) times one component (its last), so a pair's monomials cost
// one product each.
#include <algorithm>
#include <array>

#include <Eigen/Core>

namespace sphv::formula {

template <int D, int R>
struct Monomials {
  static_assert(D >= 1 && R >= 1);
  static constexpr int count = [] {
    int c = 1;  // C(D + R - 1, R), exactly in integers
    for (int k = 1; k <= R; ++k) c = c * (D - 1 + k) / k;
    return c;
  }();
  using Tuple = std::array<int, R>;

  /// Every non-decreasing index tuple, in lexicographic order.
  static constexpr std::array<Tuple, count> tuples = [] {
    std::array<Tuple, count> out{};
    Tuple t{};
    for (int n = 0; n < count; ++n) {
      out[static_cast<std::size_t>(n)] = t;
      int p = R - 1;
      while (p >= 0 && t[static_cast<std::size_t>(p)] == D - 1) --p;
      if (p < 0) break;
      ++t[static_cast<std::size_t>(p)];
      for (int q = p + 1; q < R; ++q) t[static_cast<std::size_t>(q)] = t[static_cast<std::size_t>(p)];
    }
    return out;
  }();

  /// The position of the monomial of any index tuple (in any order).
  static constexpr int index(Tuple t) {
    std::sort(t.begin(), t.end());
    for (int n = 0; n < count; ++n)
      if (tuples[static_cast<std::size_t>(n)] == t) return n;
    return -1;
  }
};

template <int D, int R>
using MonomialVector = Eigen::Matrix<double, Monomials<D, R>::count, 1>;

/// Monomial n of degree R is monomial parent[n] of degree R - 1 times
/// x[last[n]] (R >= 2).
template <int D, int R>
struct MonomialParents {
  static constexpr auto table = [] {
    std::array<std::array<int, 2>, Monomials<D, R>::count> out{};
    for (int n = 0; n < Monomials<D, R>::count; ++n) {
      const auto& t = Monomials<D, R>::tuples[static_cast<std::size_t>(n)];
      typename Monomials<D, R - 1>::Tuple head{};
      std::copy(t.begin(), t.end() - 1, head.begin());
      out[static_cast<std::size_t>(n)] = {Monomials<D, R - 1>::index(head), t[R - 1]};
    }
    return out;
  }();
};

/// The monomials of degree R of x from those of degree R - 1 (for R = 2,
/// `lower` is x itself).
template <int D, int R, class Lower>
MonomialVector<D, R> raise(const Lower& lower, const Eigen::Matrix<double, D, 1>& x) {
  MonomialVector<D, R> out;
  // Unrolled, the table's indices become constants (at most 15 products).
#pragma GCC unroll 16
  for (int n = 0; n < Monomials<D, R>::count; ++n) {
    const auto& [parent, last] = MonomialParents<D, R>::table[static_cast<std::size_t>(n)];
    out[n] = lower[parent] * x[last];
  }
  return out;
}

}  // namespace sphv::formula
