#pragma once
// A set of SPH particles in D dimensions, stored as a structure of arrays
// (method.md §1): position, mass, density, kind and (for boundary particles)
// the outward unit normal of their wall.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "sphv/vec.hpp"

namespace sphv {

enum class Kind : std::uint8_t { Fluid = 0, Boundary = 1 };

/// Periodic directions: period[k] > 0 wraps coordinate k into [lo[k], lo[k] + period[k]).
template <int D>
struct Periodicity {
  Vec<D> lo = Vec<D>::Zero();
  Vec<D> period = Vec<D>::Zero();
  bool any() const { return (period.array() > 0.0).any(); }
};

template <int D>
struct ParticleSet {
  static constexpr int dim = D;

  std::vector<Vec<D>> x;        ///< positions
  std::vector<double> mass;     ///< masses m_i
  std::vector<double> rho;      ///< densities rho_i (summed or prescribed)
  std::vector<std::uint8_t> rho_prescribed;  ///< 1 where rho_i is given, not summed
  std::vector<Kind> kind;       ///< fluid or boundary
  std::vector<Vec<D>> normal;   ///< outward unit normal (boundary particles), else zero
  Periodicity<D> periodic;      ///< none by default

  std::size_t size() const { return x.size(); }

  /// Appends a particle. A finite `prescribed_rho` fixes its density (boundary
  /// particles carry rho0, method.md §4); NaN means "sum it".
  void add(const Vec<D>& pos, double m, Kind k = Kind::Fluid, const Vec<D>& n = Vec<D>::Zero(),
           double prescribed_rho = std::numeric_limits<double>::quiet_NaN()) {
    x.push_back(pos);
    mass.push_back(m);
    const bool fixed = std::isfinite(prescribed_rho);
    rho.push_back(fixed ? prescribed_rho : std::numeric_limits<double>::quiet_NaN());
    rho_prescribed.push_back(fixed ? 1 : 0);
    kind.push_back(k);
    normal.push_back(n);
  }

  bool is_fluid(std::size_t i) const { return kind[i] == Kind::Fluid; }
  std::size_t count(Kind k) const {
    std::size_t c = 0;
    for (Kind v : kind) c += (v == k);
    return c;
  }

  /// r_ij = r_i - r_j, by the minimum image in periodic directions.
  Vec<D> displacement(std::size_t i, std::size_t j) const {
    Vec<D> d = x[i] - x[j];
    if (periodic_any_) wrap(d);
    return d;
  }

  /// Must be called after changing `periodic` (caches whether any direction wraps).
  void update_periodicity() { periodic_any_ = periodic.any(); }
  bool has_periodicity() const { return periodic_any_; }

  /// Maps a displacement to its minimum image.
  void wrap(Vec<D>& d) const {
    for (int k = 0; k < D; ++k) {
      const double L = periodic.period[k];
      if (L > 0.0) d[k] -= L * std::round(d[k] / L);
    }
  }

 private:
  bool periodic_any_ = false;
};

}  // namespace sphv
