#pragma once
// Particle sets shared by the projection and solver tests: the thesis's case
// (docs/method.md §4, sphv/thesis_case.hpp) and small jittered / 3D sets
// with the boundary band.
#include <cmath>
#include <functional>
#include <vector>

#include "sphv/layout.hpp"
#include "sphv/particle_system.hpp"
#include "sphv/projection.hpp"
#include "sphv/thesis_case.hpp"

namespace sphv::test {

/// A particle system and the velocity to project on it.
template <int D>
struct Setup {
  Setup(ParticleSet<D> p, KernelType k, double h) : system(std::move(p), k, h) {}
  ParticleSystem<D> system;
  // The parts of `system`, by the names the tests use.
  const ParticleSet<D>& ps = system.particles();
  const NeighborList& nl = system.neighbors();
  const Kernel<D>& W = system.kernel();
  const Discretization<D>* d = &system.discretization();
  std::vector<Vec<D>> w;  ///< the velocity to project
};

/// The thesis's case; `edit` may change its particles before the
/// neighbours and densities are found (a test of bad input).
inline Setup<2> thesis_case(const std::function<void(ParticleSet<2>&)>& edit = {}) {
  namespace thesis = sphv::thesis_case;
  const Kernel<2> W(thesis::kKernel, thesis::kSupportRadius);
  ParticleSet<2> ps = thesis::particles(W);
  if (edit) edit(ps);
  Setup<2> s(std::move(ps), W.type(), W.h());
  s.w = thesis::velocity(s.ps);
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

/// Jittered lattice with band, `cells` a side (by default 2D: 12 x 12,
/// 3D: 5 x 5 x 5), a smooth w.
template <int D>
Setup<D> jittered_case(KernelType k = KernelType::WendlandC2, int cells = D == 2 ? 12 : 5) {
  LayoutOptions opt;
  opt.dx = 1.0 / cells;
  opt.jitter = 0.2;
  opt.seed = 7;
  const double h = (D == 2 ? 3.0 : 2.6) * opt.dx;
  opt.band_width = h;
  Setup<D> s(make_layout<D>(Box<D>{}, opt, Kernel<D>(k, h)), k, h);
  s.w.resize(s.ps.size());
  for (std::size_t i = 0; i < s.ps.size(); ++i) s.w[i] = smooth_velocity<D>(s.ps.x[i]);
  return s;
}

}  // namespace sphv::test
