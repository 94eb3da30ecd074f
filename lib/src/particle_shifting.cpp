// Fickian particle shifting of Lind et al. 2012 (particle_shifting.hpp).
#include "sphv/particle_shifting.hpp"

#include <stdexcept>

namespace sphv {

template <int D>
std::vector<Vec<D>> lind_shift(const Discretization<D>& d, std::span<const std::uint8_t> movable,
                               double coefficient, double max_shift) {
  const auto& ps = d.ps;
  if (movable.size() != ps.size())
    throw std::invalid_argument("lind_shift: mask size does not match the particle set");
  if (!(coefficient >= 0.0) || !(max_shift >= 0.0))
    throw std::invalid_argument("lind_shift: coefficient and max shift must be >= 0");
  const double half_h = 0.5 * d.W.h();
  const double D_coef = coefficient * half_h * half_h;
  std::vector<Vec<D>> dr(ps.size(), Vec<D>::Zero());
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (!movable[i]) continue;
    Vec<D> gc = Vec<D>::Zero();
    for (Index j : d.nl.row(i)) gc += d.volume(j) * d.W.gradW(ps.displacement(i, j));
    Vec<D> s = -D_coef * gc;
    const double len = s.norm();
    if (len > max_shift) s *= max_shift / len;
    dr[i] = s;
  }
  return dr;
}

template <int D>
std::vector<Vec<D>> xu_shift(const Discretization<D>& d, std::span<const std::uint8_t> movable,
                             double coefficient, double alpha, double max_shift) {
  const auto& ps = d.ps;
  if (movable.size() != ps.size())
    throw std::invalid_argument("xu_shift: mask size does not match the particle set");
  if (!(coefficient >= 0.0) || !(alpha >= 0.0) || !(max_shift >= 0.0))
    throw std::invalid_argument("xu_shift: coefficient, alpha and max shift must be >= 0");
  std::vector<Vec<D>> dr(ps.size(), Vec<D>::Zero());
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (!movable[i]) continue;
    double rsum = 0.0;
    std::size_t count = 0;
    for (Index j : d.nl.row(i)) {
      if (j == i) continue;
      rsum += ps.displacement(i, j).norm();
      ++count;
    }
    if (count == 0) continue;
    const double rbar = rsum / static_cast<double>(count);
    Vec<D> R = Vec<D>::Zero();
    for (Index j : d.nl.row(i)) {
      if (j == i) continue;
      const Vec<D> rij = ps.displacement(i, j);
      const double r2 = rij.squaredNorm();
      if (r2 == 0.0) continue;  // coincident: no direction (the neighbours still push)
      R += (rbar * rbar / r2) * (rij / std::sqrt(r2));
    }
    Vec<D> s = coefficient * alpha * R;
    const double len = s.norm();
    if (len > max_shift) s *= max_shift / len;
    dr[i] = s;
  }
  return dr;
}

template std::vector<Vec<2>> xu_shift<2>(const Discretization<2>&, std::span<const std::uint8_t>,
                                         double, double, double);
template std::vector<Vec<3>> xu_shift<3>(const Discretization<3>&, std::span<const std::uint8_t>,
                                         double, double, double);
template std::vector<Vec<2>> lind_shift<2>(const Discretization<2>&, std::span<const std::uint8_t>,
                                           double, double);
template std::vector<Vec<3>> lind_shift<3>(const Discretization<3>&, std::span<const std::uint8_t>,
                                           double, double);

}  // namespace sphv
