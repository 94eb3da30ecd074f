#pragma once
// The divergence formulas of docs/method.md §3, one descriptor each (pair.hpp
// says what a descriptor holds). div w_i from the values w_j of a vector field.
#include <string_view>
#include <type_traits>

#include "sphv/formulas/gradients.hpp"

namespace sphv::formula {

/// div w_i = sum_j V_j w_j . gradW_ij.
template <int D>
struct BasicDivergence {
  static constexpr std::string_view name = "basic", source = "basic divergence";
  using Setup = NoSetup;
  static double term(const auto& p, const Vec<D>& /*w_i*/, const Vec<D>& w_j) {
    return p.V_j() * w_j.dot(p.gradW());
  }
};

/// The divergence sum_a (grad w_a)_a made of a linear gradient formula G:
/// G's setup and coefficients, with G's finish applied to each component's
/// sum, div w_i = sum_a [G.finish(sum_j (w_a,j - w_a,i) c_ij)]_a; when G's
/// finish is a number (finish_scale) or nothing, that is the scaled sum of
/// (w_j - w_i) . c_ij.
template <int D, template <int> class G>
struct DivergenceOf {
  using Gradient = G<D>;
  using Setup = typename Gradient::Setup;
  template <class K>
  static constexpr bool self_pair_vanishes_with = detail::self_pair_vanishes<Gradient, K>();
  static constexpr bool kGradientFinishes = requires(const Setup& s, const Vec<D>& v) {
    Gradient::finish(s, 0, v);
  };

  static void setup_pair(Setup& s, const auto& p)
    requires(!std::is_same_v<Setup, NoSetup>)
  {
    Gradient::setup_pair(s, p);
  }
  static void setup_finish(Setup& s, const auto& row)
    requires requires { Gradient::setup_finish(s, row); }
  {
    Gradient::setup_finish(s, row);
  }
  static auto coefficient(const auto& p)
    requires requires { Gradient::coefficient(p); }
  {
    return Gradient::coefficient(p);
  }
  static auto coefficient(const Setup& s, const auto& p)
    requires requires { Gradient::coefficient(s, p); }
  {
    return Gradient::coefficient(s, p);
  }
  static double finish_scale(const Setup& s, const auto& row)
    requires requires { Gradient::finish_scale(s, row); }
  {
    return Gradient::finish_scale(s, row);
  }
  /// Without a finish: (w_j - w_i) . c_ij. With one: the outer product
  /// c_ij (w_j - w_i)^T, whose column a is component a's sum.
  static auto combine(const Vec<D>& dw, const Vec<D>& c) {
    if constexpr (kGradientFinishes)
      return outer<D, D>(c, dw);
    else
      return dw.dot(c);
  }
  static double finish(const Setup& s, const auto& row, const Mat<D>& sums)
    requires kGradientFinishes
  {
    double div = 0.0;
    for (int a = 0; a < D; ++a) div += Gradient::finish(s, row, Vec<D>(sums.col(a)))[a];
    return div;
  }
};

/// The divergence the projection uses: div w_i = (1/rho_i) sum_j m_j
/// (w_j - w_i) . gradW_ij, made of the DGAF gradient.
template <int D>
struct DifferenceDivergence : DivergenceOf<D, DifferenceGradient> {
  static constexpr std::string_view name = "difference",
                                    source = "difference divergence (projection)";
};

/// The corrected divergence (docs/method.md §7): div w_i = sum_a [L_i sum_j
/// V_j (w_a,j - w_a,i) gradW_ij]_a, the trace of the Bonet & Lok gradient;
/// exact, trace(A), for every linear w = A x + b; NaN where L_i^-1 is singular.
template <int D>
struct CorrectedDivergence : DivergenceOf<D, CorrectedGradient> {
  static constexpr std::string_view name = "corrected", source = "Bonet & Lok 1999 (trace)";
};

}  // namespace sphv::formula
