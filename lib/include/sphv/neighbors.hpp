#pragma once
// Fixed-radius neighbour search (docs/method.md §1: the neighbours of i are
// all j with |r_i - r_j| < h, i itself included). The result is a
// compressed-sparse-row list: row i is indices[offsets[i] .. offsets[i+1]),
// sorted ascending by input index. The projection matrix takes this pattern
// as its own (Eigen's compressed storage needs sorted inner indices), and the
// order of every sum over neighbours is fixed, so results do not depend on
// the thread count.
//
// How find_neighbors works (a cell list):
//  1. One parallel pass checks the input and finds the bounding box.
//  2. Particles are binned on a uniform grid (cells of side h along x; h in
//     2D and h/2 in 3D across, so every neighbour is within 1 cell along x
//     and 1 or 2 across) by a parallel stable counting sort on the cell key
//     (row-major, x fastest): `order` lists them cell by cell, by input
//     index within a cell, whatever the number of threads. Their positions
//     are copied in that order (a structure of arrays), so particles that
//     are close in space are close in memory whatever the input order.
//  3. Cells are visited in that order, in parallel. A cell's candidates are
//     the particles of the cells within reach; along x these are
//     consecutive keys, so the candidates are one contiguous run of the
//     copied positions per row of cells (3 in 2D, 25 in 3D), which every
//     particle of the cell scans (the distance loop vectorises). Rows stay
//     in input order: particle i's row is written at offsets[i].
//  4. A counting pass stores each row's length, a parallel prefix sum turns
//     the lengths into offsets, and a filling pass writes every row at its
//     final place: no per-thread buffers and no concatenation. Within a row,
//     hits come out in the cell order, which is ascending where the input is
//     already cell-ordered; an insertion sort (one comparison per entry on
//     sorted input) restores input order otherwise.
// Both passes test the same pairs with the same arithmetic, so the lengths
// of step 4 are those of the fill. Each row is computed by one thread, so
// the result is byte-identical for any thread count. The arrays of the
// result are 2 MiB transparent huge pages, first touched by the parallel
// passes (sphv/huge_page_allocator.hpp).
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "sphv/huge_page_allocator.hpp"
#include "sphv/particles.hpp"
#include "sphv/vec.hpp"

namespace sphv {

struct NeighborList {
  /// size n + 1. The arrays use HugePageAllocator: resize() does not zero.
  BulkVector<std::uint64_t> offsets{0};
  BulkVector<Index> indices;  ///< neighbours, row by row

  std::size_t size() const { return offsets.size() - 1; }
  std::size_t pairs() const { return indices.size(); }
  std::span<const Index> row(std::size_t i) const {
    return {indices.data() + offsets[i], static_cast<std::size_t>(offsets[i + 1] - offsets[i])};
  }
  std::size_t bytes() const {
    return offsets.size() * sizeof(std::uint64_t) + indices.size() * sizeof(Index);
  }
};

/// Cell-list search (see above), O(N) for bounded density, OpenMP-parallel,
/// deterministic. Honours ps.periodic. Throws std::invalid_argument for a
/// non-positive radius, non-finite positions, a periodic length below twice
/// the radius, or more particles than Index can address.
template <int D>
NeighborList find_neighbors(const ParticleSet<D>& ps, double radius);

/// The same search into `out`, whose arrays keep their storage: what a time
/// step that rebuilds its neighbours wants. The result is the same, byte for
/// byte, as a fresh search's. A fresh list's arrays are new memory, which
/// the first write pays for (page faults, and on a VM that hands freed
/// memory back to its host, the host's faults too: README "Performance").
/// Bad input throws (as above) before `out` is touched; any later failure
/// (out of memory) leaves it valid but unspecified.
template <int D>
void find_neighbors(const ParticleSet<D>& ps, double radius, NeighborList& out);

/// O(N^2) reference search with the same contract (tests and small-N peer).
template <int D>
NeighborList find_neighbors_brute_force(const ParticleSet<D>& ps, double radius);

}  // namespace sphv
