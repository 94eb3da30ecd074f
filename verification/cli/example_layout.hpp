#pragma once
// The thesis's test layout (method.md §4, paper Fig. 4-5): a 19 x 19
// cell-centred lattice on [0,1]^2 (dx = 1/19), surrounded by a boundary band
// of width h, used by `sphv eval --example` (the README's main command).
#include "sphv/layout.hpp"
#include "sphv/particle_io.hpp"

namespace sphv::cli {

inline constexpr int kExampleCellsPerSide = 19;
inline constexpr double kExampleH = 0.2;
inline constexpr KernelType kExampleKernel = KernelType::Poly6;
inline constexpr const char* kExampleField = "x^2 + y^2";

/// The example's particles (fluid first, then the band) for kernel `W`.
ParticleData<2> example_particles(const Kernel<2>& W);

}  // namespace sphv::cli
