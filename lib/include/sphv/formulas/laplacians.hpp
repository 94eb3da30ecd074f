#pragma once
// The Laplacian formulas of docs/method.md §3, one descriptor each (pair.hpp
// says what a descriptor holds). lap f_i from the values f_j of a scalar field.
#include <optional>
#include <string_view>

#include "sphv/formulas/pair.hpp"

namespace sphv {

/// Brookshaw's regularisation eta^2 = kBrookshawEta2 h^2 (docs/method.md §3):
/// keeps the weight finite for coincident particles; 0.01 is the customary value.
inline constexpr double kBrookshawEta2 = 0.01;

}  // namespace sphv

namespace sphv::formula {

/// BLAF: lap f_i = sum_j V_j f_j lapW_ij, the self term included.
template <int D>
struct BasicLaplacian {
  static constexpr std::string_view name = "basic", source = "BLAF (thesis)";
  using Setup = NoSetup;
  static double term(const auto& p, double /*f_i*/, double f_j) { return p.V_j() * f_j * p.lapW(); }
  static std::optional<std::string_view> undefined_for(KernelType k) {
    if (k == KernelType::Spiky)
      return "the basic Laplacian needs lapW(0), which is infinite for the spiky kernel "
             "(W'(0) != 0, so W'/r diverges at r = 0): values are NaN";
    return std::nullopt;
  }
};

/// The thesis's Laplacian: lap f_i = (1/rho_i) sum_j m_j (f_j - f_i)
/// [lapW_ij - (2/rho_i) gradW_ij . grad rho_i], from
/// rho lap f = lap(rho f) - f lap rho - 2 grad f . grad rho with the DGAF
/// gradient; grad rho_i = sum_j m_j gradW_ij. Written as its two sums
/// S = sum_j (f_j - f_i) m_j lapW_ij and G = sum_j (f_j - f_i) m_j gradW_ij,
/// lap f_i = (S - (2/rho_i) grad rho_i . G) / rho_i, so that grad rho_i is
/// summed in the same pass; the weight of f_j - f_i is the same expression
/// with S and G replaced by that pair's m_j lapW_ij and m_j gradW_ij.
template <int D>
struct DifferenceLaplacian {
  static constexpr std::string_view name = "difference", source = "the thesis's new Laplacian";
  struct Setup {
    Vec<D> grad_rho = Vec<D>::Zero();
  };
  /// The coefficients of f_j - f_i in S and in G.
  struct Sums {
    double S = 0.0;
    Vec<D> G = Vec<D>::Zero();
    Sums& operator+=(const Sums& o) {
      S += o.S;
      G += o.G;
      return *this;
    }
    friend Sums operator*(double df, const Sums& c) { return {df * c.S, df * c.G}; }
  };
  /// The self pair adds m_i gradW_ii = 0 to grad rho_i and to G, and
  /// (f_i - f_i) m_i lapW_ii = +-0 to S where lapW(0) is finite.
  template <class K>
  static constexpr bool self_pair_vanishes_with = K::finite_at_zero;
  static void setup_pair(Setup& s, const auto& p) { s.grad_rho += p.m_j() * p.gradW(); }
  static Sums coefficient(const auto& p) { return {p.m_j() * p.lapW(), p.m_j() * p.gradW()}; }
  static double finish(const Setup& s, const auto& row, const Sums& sums) {
    const double rho_i = row.rho_i();
    return (sums.S - 2.0 / rho_i * s.grad_rho.dot(sums.G)) / rho_i;
  }
};

/// Brookshaw 1985: lap f_i = sum_j (f_j - f_i) c_ij with
/// c_ij = -2 V_j (r_ij . gradW_ij) / (r^2 + eta^2) >= 0.
template <int D>
struct BrookshawLaplacian {
  static constexpr std::string_view name = "brookshaw", source = "Brookshaw 1985";
  using Setup = NoSetup;
  static constexpr bool self_pair_vanishes = true;  // r_ii . gradW_ii = 0
  static double coefficient(const auto& p) {
    const Vec<D> g = p.gradW();
    const double h = p.h();
    return -2.0 * p.V_j() * p.rij.dot(g) / (p.r2 + kBrookshawEta2 * h * h);
  }
};

}  // namespace sphv::formula
