#pragma once
// The gradient formulas of docs/method.md §3, one descriptor each (pair.hpp
// says what a descriptor holds). grad f_i from the values f_j of a scalar field.
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <string_view>

#include "sphv/formulas/monomials.hpp"
#include "sphv/formulas/pair.hpp"
#include "sphv/formulas/small_inverse.hpp"

namespace sphv::formula {

/// BGAF: grad f_i = sum_j V_j f_j gradW_ij.
template <int D>
struct BasicGradient {
  static constexpr std::string_view name = "basic", source = "BGAF (thesis)";
  using Setup = NoSetup;
  static Vec<D> term(const auto& p, double /*f_i*/, double f_j) { return p.V_j() * f_j * p.gradW(); }
};

/// DGAF: grad f_i = sum_j (f_j - f_i) (m_j / rho_i) gradW_ij, from
/// rho grad f = grad(rho f) - f grad rho. Its weights are also the Neumann
/// rows of the projection (docs/method.md §4, dotted with the normal).
template <int D>
struct DifferenceGradient {
  static constexpr std::string_view name = "difference", source = "DGAF (thesis)";
  using Setup = NoSetup;
  static constexpr bool self_pair_vanishes = true;  // m_i gradW_ii = 0
  static Vec<D> coefficient(const auto& p) { return p.m_j() * p.gradW(); }
  static double finish_scale(const Setup&, const auto& row) { return 1.0 / row.rho_i(); }
};

/// SGAF: grad f_i = rho_i sum_j m_j (f_i / rho_i^2 + f_j / rho_j^2) gradW_ij,
/// from grad(f / rho) + (f / rho^2) grad rho.
template <int D>
struct SymmetricGradient {
  static constexpr std::string_view name = "symmetric", source = "SGAF (thesis)";
  using Setup = NoSetup;
  static Vec<D> term(const auto& p, double f_i, double f_j) {
    const double a = f_i / (p.rho_i() * p.rho_i());
    return p.m_j() * (a + f_j / (p.rho_j() * p.rho_j())) * p.gradW();
  }
  static Vec<D> finish(const Setup&, const auto& row, const Vec<D>& sum) { return row.rho_i() * sum; }
};

/// |det M| > kClearlyInvertible max|M_ab|^D: the moment matrix is far from
/// singular, and its closed-form inverse (cofactors over the determinant) is
/// accurate. Otherwise Eigen's full-pivoting LU decides the rank with its
/// default threshold (D eps relative to the largest pivot) and inverts.
inline constexpr double kClearlyInvertible = 1e-8;

namespace detail {
/// The inverse by Eigen's full-pivoting LU, or NaN entries where it finds M
/// singular: the rare path of inverse_or_nan and symmetric_inverse_or_nan,
/// out of line so that their closed form stays small where it is inlined.
template <int D>
[[gnu::noinline]] Mat<D> inverse_by_full_pivot_lu(const Mat<D>& M) {
  Eigen::FullPivLU<Mat<D>> lu(M);
  lu.setThreshold(std::numeric_limits<double>::epsilon() * D);  // Eigen's default, set explicitly
  return lu.isInvertible() ? Mat<D>(lu.inverse()) : Mat<D>::Constant(kNaN);
}

/// Eigen's closed-form 3 x 3 inverse with its determinant test
/// (computeInverseAndDetWithCheck, InverseImpl.h: cofactors, the determinant
/// from the first column, then cofactor (j, i) / det), operation for
/// operation, so bit for bit, with the entries read once into scalars.
/// Eigen's code, as GCC compiles it here, stores the first two cofactors as
/// two 8-byte values and reads them back as one 16-byte pair, a failed
/// store-to-load forwarding: `perf` put a quarter of inverse_or_nan<3> on
/// that load, and inverse_or_nan<3> at 12 % of the 2D fm-exact Laplacian
/// (README, "the tenth pass"; symmetric_inverse_or_nan below is the 2 x 2 case).
inline bool closed_form_inverse_3(const Mat<3>& M, double threshold, Mat<3>& inverse) {
  const double m00 = M(0, 0), m01 = M(0, 1), m02 = M(0, 2);
  const double m10 = M(1, 0), m11 = M(1, 1), m12 = M(1, 2);
  const double m20 = M(2, 0), m21 = M(2, 1), m22 = M(2, 2);
  // cofactor (i, j) = m(i+1, j+1) m(i+2, j+2) - m(i+1, j+2) m(i+2, j+1), indices mod 3
  const double c00 = m11 * m22 - m12 * m21, c10 = m21 * m02 - m22 * m01, c20 = m01 * m12 - m02 * m11;
  const double det = (c00 * m00 + c10 * m10) + c20 * m20;
  if (!(std::abs(det) > threshold)) return false;
  const double invdet = 1.0 / det;
  const double c01 = m12 * m20 - m10 * m22, c11 = m22 * m00 - m20 * m02, c21 = m02 * m10 - m00 * m12;
  const double c02 = m10 * m21 - m11 * m20, c12 = m20 * m01 - m21 * m00, c22 = m00 * m11 - m01 * m10;
  inverse << c00 * invdet, c10 * invdet, c20 * invdet,  //
      c01 * invdet, c11 * invdet, c21 * invdet,         //
      c02 * invdet, c12 * invdet, c22 * invdet;
  return true;
}
}  // namespace detail

/// L = M^-1, or NaN entries where M is singular. Also the consistent
/// Laplacians' square systems (consistent_laplacians.hpp), up to 6 x 6:
/// above 4 x 4, where Eigen has no closed form, always by Gauss-Jordan
/// elimination (small_inverse.hpp).
template <int D>
inline Mat<D> inverse_or_nan(const Mat<D>& M) {
  if constexpr (D > 4) {
    return gauss_jordan_inverse<D>(M);
  } else {
    const double scale = M.cwiseAbs().maxCoeff();
    double scale_d = scale;
    for (int k = 1; k < D; ++k) scale_d *= scale;
    Mat<D> inv;
    bool invertible = false;
    if constexpr (D == 3) {
      invertible = detail::closed_form_inverse_3(M, kClearlyInvertible * scale_d, inv);
    } else {
      double det = 0.0;
      M.computeInverseAndDetWithCheck(inv, det, invertible, kClearlyInvertible * scale_d);
    }
    if (invertible) return inv;
    return detail::inverse_by_full_pivot_lu<D>(M);
  }
}

/// inverse_or_nan<2> of the symmetric matrix [a b; b d], bit for bit, from
/// its three entries in registers. The 2D corrected gradient's moment matrix
/// is mirrored entry by entry; inverse_or_nan then read it back in 16-byte
/// pairs, which waited on those 8-byte stores (a failed store-to-load
/// forwarding): `perf` put a third of the finish there, and the finish at a
/// quarter of the 2D corrected divergence. Forcing inverse_or_nan inline, or
/// mirroring into a local copy, left the matrix on the stack and the stall.
inline Mat<2> symmetric_inverse_or_nan(double a, double b, double d) {
  // Eigen's 2 x 2 determinant, threshold and inverse (InverseImpl.h), in its order.
  const double scale = std::max(std::max(std::abs(a), std::abs(b)), std::abs(d));
  const double det = a * d - b * b;
  if (!(std::abs(det) > kClearlyInvertible * (scale * scale))) {
    Mat<2> M;
    M << a, b, b, d;
    return detail::inverse_by_full_pivot_lu<2>(M);
  }
  const double inv = 1.0 / det;
  Mat<2> L;
  L << d * inv, -b * inv, -b * inv, a * inv;
  return L;
}

/// Bonet & Lok 1999: grad f_i = L_i sum_j V_j (f_j - f_i) gradW_ij with
/// L_i = (sum_j V_j gradW_ij (x) (r_j - r_i))^-1, which makes the gradient of
/// every linear field exact; NaN where that moment matrix is singular.
///
/// Every kernel is radial, gradW_ij = phi_ij r_ij, so the moment matrix
/// -sum_j V_j phi_ij r_ij (x) r_ij is symmetric: a 3D pair adds only its 6
/// entries on and above the diagonal (monomials.hpp) instead of 9, and the
/// 3D corrected gradient is about 20 % faster (2D: see setup_pair). Entry
/// (a, b), a <= b, is -sum_j (V_j gradW_ij)_a (r_ij)_b, summed as the full
/// outer product summed it; the entry below the diagonal is its mirror,
/// where the full product had summed (V_j gradW_ij)_b (r_ij)_a, which
/// differs from it by round-off.
template <int D>
struct CorrectedGradient {
  static constexpr std::string_view name = "corrected", source = "Bonet & Lok 1999";
  using Upper = Monomials<D, 2>;  ///< the entries (a, b), a <= b, in lexicographic order
  struct Setup {
    Mat<D> M = Mat<D>::Zero();  ///< L_i^-1: summed on and above the diagonal, mirrored by setup_finish
    Mat<D> L;
  };
  static constexpr bool self_pair_vanishes = true;  // V_i gradW_ii = 0
  static void setup_pair(Setup& s, const auto& p) {
    const Vec<D> g = p.V_j() * p.gradW();
    if constexpr (D == 2) {
      // All four entries, the same products for the upper three: adding
      // only three measured 5 % slower (2D 10^6, interleaved runs).
      // setup_finish overwrites the fourth.
      s.M -= outer<D, D>(g, p.rij);
    } else {
#pragma GCC unroll 6
      for (int n = 0; n < Upper::count; ++n) {
        const auto& [a, b] = Upper::tuples[static_cast<std::size_t>(n)];
        s.M(a, b) -= g[a] * p.rij[b];
      }
    }
  }
  static void setup_finish(Setup& s, const auto& /*row*/) {
    if constexpr (D == 2) {
      s.M(1, 0) = s.M(0, 1);
      s.L = symmetric_inverse_or_nan(s.M(0, 0), s.M(0, 1), s.M(1, 1));
    } else {
      for (int b = 0; b < D; ++b)
        for (int a = b + 1; a < D; ++a) s.M(a, b) = s.M(b, a);
      s.L = inverse_or_nan<D>(s.M);
    }
  }
  static Vec<D> coefficient(const auto& p) { return p.V_j() * p.gradW(); }
  static Vec<D> finish(const Setup& s, const auto& /*row*/, const Vec<D>& sum) { return s.L * sum; }
};

}  // namespace sphv::formula
