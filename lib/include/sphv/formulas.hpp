#pragma once
// The SPH particle approximations of method.md §3, each written once.
//
// A formula is named by an enum value so studies can iterate over formulas
// and reports can print them. The per-pair weights below are the single
// definition of each formula: the operators in operators.hpp sum them, and
// the projection matrix (projection.hpp) uses the same weights as its
// entries, so "a fluid row times q" and "rho_i times the difference
// Laplacian of q" are the same numbers by construction.
#include <array>
#include <optional>
#include <string_view>

#include "sphv/kernel.hpp"
#include "sphv/neighbors.hpp"
#include "sphv/particles.hpp"

namespace sphv {

enum class GradientFormula {
  Basic,       ///< BGAF: sum_j V_j f_j gradW_ij
  Difference,  ///< DGAF: (1/rho_i) sum_j m_j (f_j - f_i) gradW_ij
  Symmetric,   ///< SGAF: rho_i sum_j m_j (f_i/rho_i^2 + f_j/rho_j^2) gradW_ij
  Corrected,   ///< Bonet & Lok 1999: L_i sum_j V_j (f_j - f_i) gradW_ij
};
enum class LaplacianFormula {
  Basic,       ///< BLAF: sum_j V_j f_j lapW_ij (self term included)
  Difference,  ///< the thesis's: (1/rho_i) sum_j m_j (f_j - f_i)[lapW_ij - (2/rho_i) gradW_ij . grad rho_i]
  Brookshaw,   ///< Brookshaw 1985: 2 sum_j V_j (f_i - f_j) (r_ij . gradW_ij) / (r^2 + eta^2)
};
enum class DivergenceFormula {
  Basic,       ///< sum_j V_j w_j . gradW_ij
  Difference,  ///< (1/rho_i) sum_j m_j (w_j - w_i) . gradW_ij
};

inline constexpr std::array<GradientFormula, 4> kAllGradients = {
    GradientFormula::Basic, GradientFormula::Difference, GradientFormula::Symmetric,
    GradientFormula::Corrected};
inline constexpr std::array<LaplacianFormula, 3> kAllLaplacians = {
    LaplacianFormula::Basic, LaplacianFormula::Difference, LaplacianFormula::Brookshaw};
inline constexpr std::array<DivergenceFormula, 2> kAllDivergences = {DivergenceFormula::Basic,
                                                                     DivergenceFormula::Difference};

/// Names used in CLI options, CSV columns and results tables: basic,
/// difference, symmetric, corrected, brookshaw.
std::string_view formula_name(GradientFormula f);
std::string_view formula_name(LaplacianFormula f);
std::string_view formula_name(DivergenceFormula f);
/// The thesis's acronym (BGAF, DGAF, SGAF, BLAF) or the source, for reports.
std::string_view formula_source(GradientFormula f);
std::string_view formula_source(LaplacianFormula f);
std::string_view formula_source(DivergenceFormula f);
std::optional<GradientFormula> parse_gradient_formula(std::string_view s);
std::optional<LaplacianFormula> parse_laplacian_formula(std::string_view s);
std::optional<DivergenceFormula> parse_divergence_formula(std::string_view s);

/// Why a formula gives no number for a kernel, if it does not (the basic
/// Laplacian needs lapW(0), infinite for spiky). Operators then return NaN.
std::optional<std::string_view> formula_undefined(LaplacianFormula f, KernelType k);

/// Brookshaw's regularisation eta^2 = kBrookshawEta2 h^2 (method.md §3): keeps
/// the weight finite for coincident particles; 0.01 is the customary value.
inline constexpr double kBrookshawEta2 = 0.01;

/// The particles, their neighbour lists and the kernel: everything an
/// operator reads. Non-owning; the referenced objects must outlive it.
/// Throws std::invalid_argument unless every density and mass is finite and
/// positive and the neighbour list matches the particle set.
template <int D>
struct Discretization {
  Discretization(const ParticleSet<D>& ps, const NeighborList& nl, const Kernel<D>& kernel);
  const ParticleSet<D>& ps;
  const NeighborList& nl;
  const Kernel<D>& W;

  double volume(std::size_t j) const { return ps.mass[j] / ps.rho[j]; }
};

// ---- Per-pair weights: the one place each formula is written ------------

/// DGAF weight: grad f_i = sum_j (f_j - f_i) w_ij with w_ij = (m_j / rho_i) gradW_ij.
/// Also the Neumann boundary row of method.md §4 (dotted with the normal).
template <int D>
inline Vec<D> difference_gradient_weight(const Discretization<D>& d, std::size_t i, std::size_t j,
                                         const Vec<D>& rij) {
  return (d.ps.mass[j] / d.ps.rho[i]) * d.W.gradW(rij);
}

/// Laplacian as sum_j c_ij (f_j - f_i) for the difference and Brookshaw
/// formulas; grad_rho_i is sum_j m_j gradW_ij (unused by Brookshaw).
template <int D>
inline double laplacian_weight(LaplacianFormula f, const Discretization<D>& d, std::size_t i,
                               std::size_t j, const Vec<D>& rij, const Vec<D>& grad_rho_i) {
  const Vec<D> g = d.W.gradW(rij);
  if (f == LaplacianFormula::Difference) {
    // method.md §3: from rho lap f = lap(rho f) - f lap rho - 2 grad f . grad rho.
    const double rho_i = d.ps.rho[i];
    const double r = rij.norm();
    return d.ps.mass[j] / rho_i * (d.W.lapW(r) - 2.0 / rho_i * g.dot(grad_rho_i));
  }
  // Brookshaw: c_ij = -2 V_j (r_ij . gradW_ij) / (r^2 + eta^2) >= 0.
  const double h = d.W.h();
  return -2.0 * d.volume(j) * rij.dot(g) / (rij.squaredNorm() + kBrookshawEta2 * h * h);
}

}  // namespace sphv
