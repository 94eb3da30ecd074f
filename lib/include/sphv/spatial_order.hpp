#pragma once
// A spatial order of points: along the Z-order (Morton) curve of a grid of
// cubic cells, so that points close in the order are close in space. The
// distributed assembly (projection.hpp) numbers the unknowns in this order
// before it splits them into the ranks' contiguous blocks, so that each rank
// owns a compact region whatever order the particles came in, and few of its
// matrix entries couple to another rank's unknowns.
#include <cstddef>
#include <span>
#include <vector>

#include "sphv/vec.hpp"

namespace sphv {

/// order[p] = the index of the p-th point along the curve. Points in one
/// cell keep their input order, so the order is deterministic. `cell` > 0
/// is the cell's side (the projection uses the kernel support h).
template <int D>
std::vector<std::size_t> spatial_order(std::span<const Vec<D>> points, double cell);

}  // namespace sphv
