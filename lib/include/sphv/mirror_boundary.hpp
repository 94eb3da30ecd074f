#pragma once
// The mirrored boundary of docs/method.md §8.2: band particles carry no
// unknown; the q of band particle b is the value at its mirror point m_b (b
// reflected across every wall it lies beyond), interpolated from fluid
// particles:
//
//   q_b = sum_f P_bf q_f,   P_b = a copy (P_bf = 1) where a fluid particle sits
//                            on m_b (lattices), else the linear-exact MLS
//                            weights of point_sampler.hpp (Shepard where the
//                            fit is singular).
//
// The unknowns are the fluid particles only. The system is the scheme's fluid
// rows with their band columns folded into fluid columns,
//
//   (A_ff + A_fb P) q_f = b_f,
//
// a column transformation of whatever rows the scheme writes (so the boundary
// treatment and the scheme stay independent). Each P row sums to 1, so the
// rows keep a zero sum and A 1 = 0 (docs/method.md §8.3); an even
// reflection gives dq/dn = 0 at the wall.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "sphv/formulas.hpp"
#include "sphv/layout.hpp"
#include "sphv/solvers.hpp"

namespace sphv {

struct ProjectionScheme;
struct ProjectionSystem;

/// A fluid particle this close to a mirror point (relative to the kernel's
/// support radius h) is taken to sit on it and is copied: lattice positions
/// and their reflections agree to rounding (~1e-15 h), so 1e-9 h separates
/// "the same site" from any real particle spacing.
inline constexpr double kMirrorCopyTolerance = 1e-9;

/// The mirror points of a set's boundary particles, in particle order: D
/// coordinates each (ProjectionOptions::mirror_points).
using MirrorPoints = std::vector<double>;

/// The layout's mirror points (BandParticle::mirror), flattened.
template <int D>
MirrorPoints mirror_points_of(const Layout<D>& layout);

/// Mirror points from the normals and the walls of a box, for particle sets
/// without a layout (particle files): a boundary particle lies beyond the
/// faces along whose axes its normal has a component (the layout's normals
/// are the normalised sums of those faces' outward normals), and is
/// reflected across each of them. Throws std::invalid_argument naming the
/// first boundary particle that does not lie beyond a face its normal points
/// through, or whose normal has no axis component.
template <int D>
MirrorPoints mirror_points_from_normals(const ParticleSet<D>& ps, const Box<D>& box);

/// The fluid unknowns and the band particles' interpolation P.
struct MirrorMap {
  std::vector<Index> fluid;           ///< unknown k -> its particle
  std::vector<std::int64_t> unknown;  ///< particle -> its unknown, -1 for band particles
  std::vector<Index> band;            ///< band row r -> its particle (boundary particles, in order)
  /// P in CSR form over band rows: columns are unknowns, weights sum to 1.
  std::vector<std::uint64_t> offsets{0};
  std::vector<std::uint32_t> column;
  std::vector<double> weight;
  std::size_t copies = 0;             ///< band rows copied from a fluid particle
  std::size_t shepard_fallbacks = 0;  ///< band rows with zeroth-order weights

  std::size_t unknowns() const { return fluid.size(); }
};

/// Builds the map. `mirror` holds D coordinates per boundary particle in
/// particle order. Throws std::invalid_argument when its size is wrong, a
/// mirror point is not finite, or no fluid particle lies within h of one.
template <int D>
MirrorMap build_mirror_map(const Discretization<D>& d, std::span<const double> mirror);

/// The column transformation: `rows` has particle columns (any rows, e.g.
/// the fluid rows of a scheme); the result has the same rows and unknown
/// columns, band column b's entries moved to P_b's columns. Entries of a row
/// are summed in column order (deterministic for any thread count).
SparseMatrixR fold_mirror_columns(const SparseMatrixR& rows, const MirrorMap& map);

/// q at every particle from the fluid unknowns: q_f copied, q_b = P_b q_f.
std::vector<double> expand_mirrored(const MirrorMap& map, std::size_t particles,
                                    std::span<const double> q_fluid);

/// The scheme's fluid rows and right-hand side with the band folded in
/// (unknowns: map.fluid, in that order).
template <int D>
ProjectionSystem assemble_mirrored_projection(const ProjectionScheme& scheme,
                                              const Discretization<D>& d,
                                              std::span<const Vec<D>> w, const MirrorMap& map);
/// The same for the given unknowns only, in that order (an MPI rank's
/// share): their rows, with every unknown's column.
template <int D>
ProjectionSystem assemble_mirrored_projection(const ProjectionScheme& scheme,
                                              const Discretization<D>& d, std::span<const Vec<D>> w,
                                              const MirrorMap& map, std::span<const Index> unknowns);

}  // namespace sphv
