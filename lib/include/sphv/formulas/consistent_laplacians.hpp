#pragma once
// The consistent Laplacians of docs/method.md §7, one descriptor each
// (pair.hpp says what a descriptor holds): Fatehi & Manzari 2011 in its
// moment form, and fm-exact, the same sum with B_i chosen so that the
// operator is exact for every quadratic.
//
// Both are
//   lap f_i = B_i : 2 sum_j V_j T_ij [(f_i - f_j)/|r_ij| - e_ij . gradc f_i],
//   T_ij = e_ij (x) gradW_ij,  gradc the corrected gradient (Bonet & Lok),
// linear in f_j - f_i with the weights
//   c_ij = -2 V_j (B_i : T_ij)/|r_ij| - V_j u_i . gradW_ij,
//   u_i = L_i^T t_i,  t_i = 2 sum_j V_j (B_i : T_ij) e_ij.
// The operator vanishes on linear fields (the bracket is zero: gradc is
// exact), so B_i only has to be right for the d(d+1)/2 quadratics
// y_c y_d, y = r - r_i. For q = y_c y_d the sum is
//   S_i(q) = 2 (P_cd - Q_i L_i s_cd),
//   P_cd = -sum_j V_j T_ij y_c y_d / |r_ij|,  s_cd = sum_j V_j y_c y_d gradW_ij,
//   Q_i = sum_j V_j vec(T_ij) e_ij^T (the corrected gradient's share),
// with y = r_j - r_i. fm-exact asks B_i : S_i(y_c y_d) = lap(y_c y_d) = 2 delta_cd.
// Fatehi & Manzari's moment condition, B_i : sum_j V_j |r_ij| T_ij
// (e_ij^T H e_ij) = -tr H for every symmetric H, is the same equations
// WITHOUT the term Q_i L_i s_cd (e^T H e |r| = 2 y_c y_d / |r| for the
// basis H of y_c y_d): the two coincide where Q_i = 0 (a symmetric
// neighbourhood, e.g. a lattice interior), and the moment form is not
// exact for quadratics elsewhere. Both B_i are the minimum-norm solutions
// of d(d+1)/2 equations in d^2 unknowns. Every T_ij is symmetric, so every
// column of the system lies in the d(d+1)/2-dimensional space of symmetric
// matrices, and so does the minimum-norm B_i: in an orthonormal basis U of
// that space (E_cc, and (E_cd + E_dc)/sqrt 2 for c < d) the system is square,
// A_s = U^T A, with A's singular values, and B_i = U A_s^-T target is its
// only solution (docs/method.md §7).
//
// Undefined (NaN, counted like the corrected gradient's) where the moment
// matrix L_i^-1 or the d(d+1)/2 x d^2 system for B_i has a condition number
// above kMomentConditionLimit: too few neighbours, or neighbours on a line.
//
// Per pair: the moment sums as four symmetric tensors (Setup), 16 sums in 2D
// and 41 in 3D; the weight c_ij from phi_ij = W'/r, without |r_ij|.
// Per particle: B_i from the inverse of the square d(d+1)/2 system (3 x 3
// in 2D, 6 x 6 in 3D; inverse_or_nan, gradients.hpp), whose Frobenius norm
// the condition test needs anyway, and each condition test decided by norms
// where they decide it, by the SVD (small_svd.hpp) only in the band where
// they do not (detail::well_conditioned). With the Householder QR of the
// d^2 x d(d+1)/2 system instead, a chain of square roots and divisions, both
// formulas took 1.3-1.4x as long in 2D and 1.07-1.15x in 3D (README, "the
// ninth pass").
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string_view>

#include "sphv/formulas/gradients.hpp"
#include "sphv/formulas/monomials.hpp"
#include "sphv/formulas/pair.hpp"
#include "sphv/formulas/small_svd.hpp"

namespace sphv {

/// Above this condition number (largest over smallest singular value) a
/// moment matrix of the consistent formulas counts as singular and the
/// particle's value is NaN. Rounding in B_i grows like kappa * 1e-16: at
/// 1e8 an exact-on-quadratics formula is still exact to ~1e-8 relative;
/// a rank-deficient matrix (two neighbours, collinear neighbours) has
/// kappa >= 1e15 in double precision, far above it.
inline constexpr double kMomentConditionLimit = 1e8;

}  // namespace sphv

namespace sphv::formula {

namespace detail {
/// Whether a matrix with singular values `largest` ... `smallest`,
/// summed from terms of total size `terms`, has a condition number within the
/// limit. The larger of `largest` and `terms` measures it: where the terms
/// cancel (two neighbours make the corrected gradient interpolate, so every
/// bracket and the whole fm-exact moment matrix vanish) what is left is
/// rounding, however well-conditioned it looks on its own.
inline bool well_conditioned(double largest, double smallest, double terms) {
  const double smax = std::max(largest, terms);
  return smax > 0.0 && smallest * kMomentConditionLimit >= smax;
}

/// well_conditioned(sigma_max, sigma_min, terms) of a matrix with n columns,
/// from its Frobenius norm F = ||A||_F and G = ||A^+||_F alone: sigma_max
/// lies in [F / sqrt(n), F] and sigma_min in [1 / G, sqrt(n) / G] (from
/// F^2 = sum sigma_k^2 and G^2 = sum sigma_k^-2). Where every value in those
/// ranges gives the same answer, that is the answer; otherwise none
/// (std::nullopt), which happens only for condition numbers within a factor
/// n (1 + kSlack) of kMomentConditionLimit.
/// The test takes the squares F^2, G^2 and terms^2 and compares products:
/// 1 / G and sqrt(n) / G become products by G^2, with no square root or
/// division, each a latency the per-particle finish waited on (README, "the
/// tenth pass"). kSlack covers the rounding of F and G themselves, about
/// kappa * 1e-16 relative, at most 3e-8 where the bounds decide. G infinite
/// (A singular) decides "beyond" unless A and the terms are all zero; G NaN
/// decides nothing.
inline std::optional<bool> conditioning_from_bounds(double frobenius2, double inverse_frobenius2, int columns,
                                                    double terms2) {
  constexpr double kSlack = 1e-6;
  constexpr double kLimit2 = kMomentConditionLimit * kMomentConditionLimit;
  constexpr double kSlack2 = (1.0 + kSlack) * (1.0 + kSlack);
  const double n = static_cast<double>(columns);
  // sigma_min >= 1 / G and sigma_max <= max(F, terms):
  // 1/G * limit >= max(F, terms) (1 + kSlack), squared.
  if (kLimit2 >= inverse_frobenius2 * std::max(frobenius2, terms2) * kSlack2) return true;
  // sigma_min <= sqrt(n) / G and sigma_max >= max(F / sqrt(n), terms):
  // sqrt(n)/G * limit * (1 + kSlack) < max(F / sqrt(n), terms), squared.
  if (n * kLimit2 * kSlack2 < inverse_frobenius2 * std::max(frobenius2 / n, terms2)) return false;
  return std::nullopt;
}

/// The SVD's verdict, out of line: the rare path of well_conditioned below.
template <int Rows, int Cols>
[[gnu::noinline]] bool well_conditioned_by_svd(const Eigen::Matrix<double, Rows, Cols>& A, double terms) {
  const auto svd = small_svd(A);
  return well_conditioned(svd.largest(), svd.smallest(), terms);
}

/// Whether matrix A, given ||A^+||_F^2, is within kMomentConditionLimit: by
/// the bounds where they decide, by A's SVD (small_svd.hpp) where not.
/// terms^2 is the square of well_conditioned's `terms`.
template <int Rows, int Cols>
bool well_conditioned(const Eigen::Matrix<double, Rows, Cols>& A, double inverse_frobenius2, double terms2) {
  if (const auto decided = conditioning_from_bounds(A.squaredNorm(), inverse_frobenius2, Cols, terms2))
    return *decided;
  return well_conditioned_by_svd(A, std::sqrt(terms2));
}
}  // namespace detail

/// The common sum of docs/method.md §7; kGradientInMoments says whether B_i's
/// equations include the corrected gradient's share (fm-exact) or not (the
/// published moment form).
template <int D, bool kGradientInMoments>
struct FatehiManzariFamily {
  static constexpr int K = D * (D + 1) / 2;  ///< basis quadratics y_c y_d, c <= d
  /// Row r of a matrix in the symmetric basis U is the entry (c, d) = the
  /// quadratic r's indices, times this: U_r = E_cc, or (E_cd + E_dc)/sqrt 2.
  static constexpr std::array<double, K> kBasisScale = [] {
    std::array<double, K> w{};
    for (int r = 0; r < K; ++r) {
      const auto [c, d] = Monomials<D, 2>::tuples[static_cast<std::size_t>(r)];
      w[static_cast<std::size_t>(r)] = c == d ? 1.0 : 1.4142135623730951;  // sqrt 2, rounded
    }
    return w;
  }();
  using Square = Eigen::Matrix<double, K, K>;
  struct Setup {
    // The moment sums as symmetric tensors (monomials.hpp). For a radial
    // kernel gradW_ij = phi_ij r_ij (phi = W'/r), so with x = r_ij, w_j =
    // V_j phi_ij and v_j = w_j / |r_ij|^2 every sum of docs/method.md §7 is
    // one of four, each a symmetric tensor:
    //   M  = -sum_j w_j x (x) x              (L_i^-1 = -sum V_j gradW r_ij^T)
    //   Q  =  sum_j v_j x (x) x (x) x        (vec(T_ij) e_ij^T, T = e (x) gradW)
    //   s  =  sum_j w_j x (x) x (x) x        (y_c y_d gradW, y = -x)
    //   P  = -sum_j v_j x (x) x (x) x (x) x  (y_c y_d T_ij / |r_ij|)
    // 16 sums per pair in 2D and 41 in 3D, where the full matrices take 30
    // and 108. setup_finish unfolds them into the matrices.
    MonomialVector<D, 2> m2 = MonomialVector<D, 2>::Zero();  ///< sum_j w_j x (x) x
    MonomialVector<D, 3> q3 = MonomialVector<D, 3>::Zero();  ///< sum_j v_j x (x) x (x) x
    MonomialVector<D, 3> s3 = MonomialVector<D, 3>::Zero();  ///< sum_j w_j x (x) x (x) x
    MonomialVector<D, 4> p4 = MonomialVector<D, 4>::Zero();  ///< sum_j v_j x (x) x (x) x (x) x
    Mat<D> B = Mat<D>::Constant(kNaN);
    Vec<D> u = Vec<D>::Constant(kNaN);
    double M_terms = 0.0;  ///< sum_j |V_j gradW_ij r_ij^T|, the size of M's terms
    bool defined = false;  ///< both moment systems within kMomentConditionLimit
  };

  static void setup_pair(Setup& st, const auto& p) {
    const Vec<D>& x = p.rij;
    const double w = p.V_j() * p.gradW_over_r();
    const double v = w / p.r2;
    const MonomialVector<D, 2> x2 = raise<D, 2>(x, x);
    const MonomialVector<D, 3> x3 = raise<D, 3>(x2, x);
    st.m2 += w * x2;
    st.q3 += v * x3;
    st.s3 += w * x3;
    st.p4 += v * raise<D, 4>(x3, x);
    st.M_terms += std::abs(w) * p.r2;  // |V_j gradW_ij| |r_ij|
  }

  /// The sums as the matrices of docs/method.md §7, those with a vec(T) side
  /// in the symmetric basis (U^T Q, U^T P; kBasisScale): M (D x D), Q
  /// (K x D), P (K x K), s (D x K).
  struct Unfolded {
    Mat<D> M;
    Eigen::Matrix<double, K, D> Q;
    Square P;
    Eigen::Matrix<double, D, K> s;
  };
  /// Where each entry of the unfolded matrices (column-major) lives in the
  /// tensors, computed once at compile time.
  struct UnfoldIndex {
    std::array<int, D * D> M{};
    std::array<int, K * D> Q{};
    std::array<int, K * K> P{};
    std::array<int, D * K> s{};
  };
  static constexpr UnfoldIndex kUnfold = [] {
    using M2 = Monomials<D, 2>;
    using M3 = Monomials<D, 3>;
    using M4 = Monomials<D, 4>;
    UnfoldIndex at;
    const auto put = [](auto& table, int n, int value) { table[static_cast<std::size_t>(n)] = value; };
    for (int a = 0; a < D; ++a)
      for (int b = 0; b < D; ++b) put(at.M, a + D * b, M2::index({a, b}));
    for (int k = 0; k < K; ++k) {
      const auto [c, d] = M2::tuples[static_cast<std::size_t>(k)];
      for (int a = 0; a < D; ++a) put(at.s, a + D * k, M3::index({a, c, d}));
    }
    for (int r = 0; r < K; ++r) {  // row r: the entry (a, b) of vec(T), in the basis U
      const auto [a, b] = M2::tuples[static_cast<std::size_t>(r)];
      for (int c = 0; c < D; ++c) put(at.Q, r + K * c, M3::index({a, b, c}));
      for (int k = 0; k < K; ++k) {
        const auto [c, d] = M2::tuples[static_cast<std::size_t>(k)];
        put(at.P, r + K * k, M4::index({a, b, c, d}));
      }
    }
    return at;
  }();
  static Unfolded unfold(const Setup& st) {
    Unfolded u;
    const auto at = [](const auto& table, int n) { return table[static_cast<std::size_t>(n)]; };
    for (int n = 0; n < D * D; ++n) u.M.data()[n] = -st.m2[at(kUnfold.M, n)];
    for (int n = 0; n < K * D; ++n) u.Q.data()[n] = at(kBasisScale, n % K) * st.q3[at(kUnfold.Q, n)];
    for (int n = 0; n < K * K; ++n) u.P.data()[n] = -at(kBasisScale, n % K) * st.p4[at(kUnfold.P, n)];
    for (int n = 0; n < D * K; ++n) u.s.data()[n] = st.s3[at(kUnfold.s, n)];
    return u;
  }

  static void setup_finish(Setup& st, const auto& /*row*/) {
    const Unfolded m = unfold(st);
    const Mat<D> L = m.M.inverse();  // non-finite where M is singular: the test below fails
    if (!detail::well_conditioned(m.M, L.squaredNorm(), st.M_terms * st.M_terms)) return;  // B, u stay NaN
    Square A = 2.0 * m.P;  // column k: the matrix B_i meets for quadratic k, in the basis U
    if constexpr (kGradientInMoments) A -= 2.0 * m.Q * (L * m.s);
    const Square X = inverse_or_nan<K>(A);  // non-finite where A is singular: the test below fails
    if (!detail::well_conditioned(A, X.squaredNorm(), 4.0 * m.P.squaredNorm())) return;
    // A^T beta = target (2 for y_c y_c, 0 for c != d), so beta is the sum
    // of X's rows c c, times 2; B = U beta.
    Eigen::Matrix<double, K, 1> beta = Eigen::Matrix<double, K, 1>::Zero();
    for (int r = 0; r < K; ++r) {
      const auto [c, d] = Monomials<D, 2>::tuples[static_cast<std::size_t>(r)];
      if (c == d) beta += 2.0 * X.row(r).transpose();
    }
    for (int r = 0; r < K; ++r) {
      const auto [c, d] = Monomials<D, 2>::tuples[static_cast<std::size_t>(r)];
      st.B(c, d) = st.B(d, c) = c == d ? beta[r] : beta[r] * 0.7071067811865476;  // 1 / sqrt 2
    }
    // t = 2 Q^T vec(B) = 2 (U^T Q)^T beta.
    const Vec<D> t = 2.0 * m.Q.transpose() * beta;
    st.u = L.transpose() * t;
    st.defined = true;
  }

  static double coefficient(const Setup& st, const auto& p) {
    // With gradW = phi x and e = x / r: B_i : T_ij = phi x . B_i x / r and
    // u_i . gradW = phi u_i . x, so c_ij needs neither r nor e.
    const Vec<D>& x = p.rij;
    const double w = p.V_j() * p.gradW_over_r();
    return -w * (2.0 * x.dot(st.B * x) / p.r2 + st.u.dot(x));
  }

  /// NaN where undefined, also for a particle without neighbours (whose sum is empty).
  static double finish(const Setup& st, const auto& /*row*/, double sum) { return st.defined ? sum : kNaN; }
};

/// Fatehi & Manzari 2011, B_i from the published moment condition.
template <int D>
struct FatehiManzariLaplacian : FatehiManzariFamily<D, false> {
  static constexpr std::string_view name = "fatehi-manzari", source = "Fatehi & Manzari 2011";
};

/// fm-exact: B_i so that the operator, corrected gradient included, is exact
/// for every quadratic (docs/method.md §7).
template <int D>
struct FmExactLaplacian : FatehiManzariFamily<D, true> {
  static constexpr std::string_view name = "fm-exact",
                                    source = "Fatehi & Manzari's sum, exact for quadratics";
};

}  // namespace sphv::formula
