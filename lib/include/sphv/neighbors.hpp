#pragma once
// Fixed-radius neighbour search (method.md §1: neighbours of i are all j with
// |r_i - r_j| < h, i itself included). The result is a compressed-sparse-row
// list: row i is indices[offsets[i] .. offsets[i+1]), sorted ascending, so the
// order of every sum over neighbours is fixed and independent of the thread
// count.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "sphv/particles.hpp"
#include "sphv/vec.hpp"

namespace sphv {

struct NeighborList {
  std::vector<std::uint64_t> offsets{0};  ///< size n + 1
  std::vector<Index> indices;             ///< neighbours, row by row

  std::size_t size() const { return offsets.size() - 1; }
  std::size_t pairs() const { return indices.size(); }
  std::span<const Index> row(std::size_t i) const {
    return {indices.data() + offsets[i], static_cast<std::size_t>(offsets[i + 1] - offsets[i])};
  }
  std::size_t bytes() const {
    return offsets.size() * sizeof(std::uint64_t) + indices.size() * sizeof(Index);
  }
};

/// Cell-list (uniform grid, cell side = radius) search, O(N) for bounded
/// density, OpenMP-parallel, deterministic. Honours ps.periodic.
/// Throws std::invalid_argument for a non-positive radius, non-finite
/// positions, or more particles than Index can address.
template <int D>
NeighborList find_neighbors(const ParticleSet<D>& ps, double radius);

/// O(N^2) reference search with the same contract (tests and small-N peer).
template <int D>
NeighborList find_neighbors_brute_force(const ParticleSet<D>& ps, double radius);

}  // namespace sphv
