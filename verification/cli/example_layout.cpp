#include "cli/example_layout.hpp"

namespace sphv::cli {

ParticleData<2> example_particles(const Kernel<2>& W) {
  LayoutOptions opt;
  opt.lattice = LatticeKind::Square;
  opt.dx = 1.0 / kExampleCellsPerSide;
  opt.band_width = W.h();
  ParticleData<2> data;
  data.particles = make_layout<2>(Box<2>{}, opt, W);
  return data;
}

}  // namespace sphv::cli
