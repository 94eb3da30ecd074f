#pragma once
// Particle sets shared by the projection and solver tests: the thesis's case
// (method.md §4) and small jittered / 3D sets with the boundary band.
#include <cmath>
#include <memory>
#include <vector>

#include "sphv/layout.hpp"
#include "sphv/neighbors.hpp"
#include "sphv/operators.hpp"
#include "sphv/projection.hpp"

namespace sphv::test {

/// A particle set with its neighbours and kernel, owning everything a
/// Discretization refers to.
template <int D>
struct Setup {
  Setup(const Box<D>& box, const LayoutOptions& opt, KernelType k, double h)
      : W(k, h), ps(make_layout<D>(box, opt, W)), nl(find_neighbors(ps, W.h())) {
    update_density(ps, nl, W);
    d = std::make_unique<Discretization<D>>(ps, nl, W);
  }
  Setup(ParticleSet<D> p, KernelType k, double h) : W(k, h), ps(std::move(p)), nl(find_neighbors(ps, W.h())) {
    update_density(ps, nl, W);
    d = std::make_unique<Discretization<D>>(ps, nl, W);
  }
  Kernel<D> W;
  ParticleSet<D> ps;
  NeighborList nl;
  std::unique_ptr<Discretization<D>> d;
  std::vector<Vec<D>> w;  ///< the velocity to project
};

/// method.md §4: 19 x 19 cell-centred fluid particles on [0,1]^2, h = 0.2,
/// poly6, a band of width h; w = (0.5, 0) inside the central 0.2 x 0.2 square.
inline Setup<2> thesis_case() {
  LayoutOptions opt;
  opt.dx = 1.0 / 19.0;
  opt.band_width = 0.2;
  Setup<2> s(Box<2>{}, opt, KernelType::Poly6, 0.2);
  s.w.assign(s.ps.size(), Vec<2>::Zero());
  for (std::size_t i = 0; i < s.ps.size(); ++i) {
    const Vec<2>& x = s.ps.x[i];
    if (s.ps.is_fluid(i) && std::abs(x[0] - 0.5) < 0.1 && std::abs(x[1] - 0.5) < 0.1)
      s.w[i] = Vec<2>(0.5, 0.0);
  }
  return s;
}

/// A smooth field whose b is not in range(A) (so least squares matters).
template <int D>
Vec<D> smooth_velocity(const Vec<D>& x) {
  Vec<D> v;
  v[0] = std::sin(3.0 * x[0]) * x[1];
  v[1] = std::cos(2.0 * x[1]) + x[0] * x[0];
  if constexpr (D == 3) v[2] = x[0] * x[2] - x[1];
  return v;
}

/// Jittered lattice with band (2D: 12 x 12, 3D: 5 x 5 x 5), a smooth w.
template <int D>
Setup<D> jittered_case(KernelType k = KernelType::WendlandC2) {
  LayoutOptions opt;
  opt.dx = D == 2 ? 1.0 / 12.0 : 1.0 / 5.0;
  opt.jitter = 0.2;
  opt.seed = 7;
  const double h = (D == 2 ? 3.0 : 2.6) * opt.dx;
  opt.band_width = h;
  Setup<D> s(Box<D>{}, opt, k, h);
  s.w.resize(s.ps.size());
  for (std::size_t i = 0; i < s.ps.size(); ++i) s.w[i] = smooth_velocity<D>(s.ps.x[i]);
  return s;
}

/// An all-fluid periodic 16 x 16 lattice on [0,1)^2 (no boundary rows, one
/// volume m/rho everywhere): the Brookshaw matrix is symmetric here
/// (solver_cg.cpp), the thesis's matrix is not.
inline Setup<2> periodic_case() {
  constexpr int n = 16;
  ParticleSet<2> ps;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) ps.add(Vec<2>((i + 0.5) / n, (j + 0.5) / n), 1.0 / (n * n));
  ps.periodic.lo = Vec<2>::Zero();
  ps.periodic.period = Vec<2>::Ones();
  ps.update_periodicity();
  Setup<2> s(std::move(ps), KernelType::WendlandC2, 3.0 / n);
  const double pi = std::acos(-1.0);
  s.w.resize(s.ps.size());
  for (std::size_t i = 0; i < s.ps.size(); ++i)
    s.w[i] = Vec<2>(std::sin(2 * pi * s.ps.x[i][0]) + std::cos(2 * pi * s.ps.x[i][1]),
                    std::sin(2 * pi * (s.ps.x[i][0] + s.ps.x[i][1])));
  return s;
}

}  // namespace sphv::test
