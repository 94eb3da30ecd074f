#include "sphv/neighbors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace sphv {

namespace {

// Particles are processed in fixed blocks; each block's rows are built by one
// thread into its own buffer and the buffers are concatenated in block order,
// so the result does not depend on the number of threads.
constexpr std::size_t kBlock = 2048;

// A grid with more cells than this many per particle is stored sparsely
// (sorted cell keys + binary search) instead of as a dense array.
constexpr double kDenseCellsPerParticle = 8.0;

template <int D>
void check_input(const ParticleSet<D>& ps, double radius) {
  if (!std::isfinite(radius) || radius <= 0.0)
    throw std::invalid_argument("neighbour search radius must be finite and positive, got " +
                                std::to_string(radius));
  if (ps.size() >= static_cast<std::size_t>(std::numeric_limits<Index>::max()))
    throw std::invalid_argument("too many particles for 32-bit neighbour indices");
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (!ps.x[i].allFinite())
      throw std::invalid_argument("particle " + std::to_string(i) + " has a non-finite position");
  for (int k = 0; k < D; ++k) {
    const double L = ps.periodic.period[k];
    if (L > 0.0 && L < 2.0 * radius)
      throw std::invalid_argument("periodic length in direction " + std::to_string(k) +
                                  " must be at least twice the search radius");
  }
}

template <int D>
struct Grid {
  std::array<std::int64_t, D> n{};  // cells per direction
  Vec<D> lo, cell;                  // origin and cell side per direction
  std::array<bool, D> periodic{};

  std::array<std::int64_t, D> cell_of(const Vec<D>& p) const {
    std::array<std::int64_t, D> c{};
    for (int k = 0; k < D; ++k) {
      auto v = static_cast<std::int64_t>(std::floor((p[k] - lo[k]) / cell[k]));
      if (periodic[k]) v = ((v % n[k]) + n[k]) % n[k];
      c[k] = std::clamp<std::int64_t>(v, 0, n[k] - 1);
    }
    return c;
  }
  std::uint64_t key(const std::array<std::int64_t, D>& c) const {
    std::uint64_t k = 0;
    for (int d = D - 1; d >= 0; --d) k = k * static_cast<std::uint64_t>(n[d]) + c[d];
    return k;
  }
  double total() const {
    double t = 1;
    for (int k = 0; k < D; ++k) t *= static_cast<double>(n[k]);
    return t;
  }
};

template <int D>
Grid<D> make_grid(const ParticleSet<D>& ps, double radius) {
  Grid<D> g;
  Vec<D> lo = Vec<D>::Constant(std::numeric_limits<double>::max());
  Vec<D> hi = Vec<D>::Constant(std::numeric_limits<double>::lowest());
  for (const auto& p : ps.x) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (ps.size() == 0) lo = hi = Vec<D>::Zero();
  for (int k = 0; k < D; ++k) {
    const double L = ps.periodic.period[k];
    g.periodic[k] = L > 0.0;
    if (g.periodic[k]) {
      g.lo[k] = ps.periodic.lo[k];
      g.n[k] = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::floor(L / radius)));
      g.cell[k] = L / static_cast<double>(g.n[k]);
    } else {
      g.lo[k] = lo[k];
      g.cell[k] = radius;
      const double span = (hi[k] - lo[k]) / radius;
      if (!(span < 1e12))
        throw std::invalid_argument("particle set spans more than 1e12 search radii");
      g.n[k] = static_cast<std::int64_t>(std::floor(span)) + 1;
    }
  }
  return g;
}

// Maps a cell key to the range of particles (in `order`) that lie in it.
struct CellTable {
  bool dense = true;
  std::vector<std::uint64_t> start;     // dense: size cells + 1
  std::vector<std::uint64_t> keys;      // sparse: sorted unique keys
  std::vector<std::uint64_t> key_start; // sparse: size keys + 1
  std::vector<Index> order;             // particles sorted by (cell, index)

  std::pair<std::uint64_t, std::uint64_t> range(std::uint64_t key) const {
    if (dense) return {start[key], start[key + 1]};
    auto it = std::lower_bound(keys.begin(), keys.end(), key);
    if (it == keys.end() || *it != key) return {0, 0};
    const auto k = static_cast<std::size_t>(it - keys.begin());
    return {key_start[k], key_start[k + 1]};
  }
};

template <int D>
CellTable bin(const ParticleSet<D>& ps, const Grid<D>& g, std::vector<std::uint64_t>& key_of) {
  const std::size_t n = ps.size();
  key_of.resize(n);
  for (std::size_t i = 0; i < n; ++i) key_of[i] = g.key(g.cell_of(ps.x[i]));
  CellTable t;
  t.order.resize(n);
  t.dense = g.total() <= kDenseCellsPerParticle * static_cast<double>(n) + 1024.0;
  if (t.dense) {
    const auto cells = static_cast<std::size_t>(g.total());
    t.start.assign(cells + 1, 0);
    for (std::size_t i = 0; i < n; ++i) ++t.start[key_of[i] + 1];
    for (std::size_t c = 0; c < cells; ++c) t.start[c + 1] += t.start[c];
    std::vector<std::uint64_t> fill(t.start.begin(), t.start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) t.order[fill[key_of[i]]++] = static_cast<Index>(i);
  } else {
    for (std::size_t i = 0; i < n; ++i) t.order[i] = static_cast<Index>(i);
    std::stable_sort(t.order.begin(), t.order.end(),
                     [&](Index a, Index b) { return key_of[a] < key_of[b]; });
    for (std::size_t p = 0; p < n; ++p) {
      const auto k = key_of[t.order[p]];
      if (t.keys.empty() || t.keys.back() != k) {
        t.keys.push_back(k);
        t.key_start.push_back(p);
      }
    }
    t.key_start.push_back(n);
  }
  return t;
}

// Neighbour cells of c in one direction, without repeats (a periodic
// direction with fewer than three cells would otherwise visit one twice).
template <int D>
int axis_cells(const Grid<D>& g, int k, std::int64_t c, std::int64_t out[3]) {
  int m = 0;
  for (std::int64_t d = -1; d <= 1; ++d) {
    std::int64_t v = c + d;
    if (g.periodic[k]) {
      v = ((v % g.n[k]) + g.n[k]) % g.n[k];
    } else if (v < 0 || v >= g.n[k]) {
      continue;
    }
    bool seen = false;
    for (int t = 0; t < m; ++t) seen |= out[t] == v;
    if (!seen) out[m++] = v;
  }
  return m;
}

template <int D, class RowFn>
NeighborList assemble_rows(std::size_t n, RowFn&& row_fn) {
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<std::vector<Index>> block_idx(blocks);
  std::vector<std::vector<std::uint32_t>> block_cnt(blocks);
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t i0 = b * kBlock, i1 = std::min(n, i0 + kBlock);
    auto& idx = block_idx[b];
    auto& cnt = block_cnt[b];
    cnt.resize(i1 - i0);
    for (std::size_t i = i0; i < i1; ++i) {
      const std::size_t before = idx.size();
      row_fn(i, idx);
      std::sort(idx.begin() + static_cast<std::ptrdiff_t>(before), idx.end());
      cnt[i - i0] = static_cast<std::uint32_t>(idx.size() - before);
    }
  }
  NeighborList nl;
  nl.offsets.assign(n + 1, 0);
  for (std::size_t b = 0, i = 0; b < blocks; ++b)
    for (auto c : block_cnt[b]) {
      nl.offsets[i + 1] = nl.offsets[i] + c;
      ++i;
    }
  nl.indices.resize(nl.offsets[n]);
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < blocks; ++b)
    std::copy(block_idx[b].begin(), block_idx[b].end(),
              nl.indices.begin() + static_cast<std::ptrdiff_t>(nl.offsets[b * kBlock]));
  return nl;
}

}  // namespace

template <int D>
NeighborList find_neighbors(const ParticleSet<D>& ps, double radius) {
  check_input(ps, radius);
  const Grid<D> g = make_grid(ps, radius);
  std::vector<std::uint64_t> key_of;
  const CellTable table = bin(ps, g, key_of);
  const double r2max = radius * radius;
  const bool wrap = ps.has_periodicity();

  return assemble_rows<D>(ps.size(), [&](std::size_t i, std::vector<Index>& out) {
    const auto c = g.cell_of(ps.x[i]);
    std::int64_t axis[D][3];
    int m[D];
    for (int k = 0; k < D; ++k) m[k] = axis_cells(g, k, c[k], axis[k]);
    std::array<int, D> t{};
    while (true) {
      std::array<std::int64_t, D> cc;
      for (int k = 0; k < D; ++k) cc[k] = axis[k][t[k]];
      const auto [s, e] = table.range(g.key(cc));
      for (std::uint64_t p = s; p < e; ++p) {
        const Index j = table.order[p];
        Vec<D> d = ps.x[i] - ps.x[j];
        if (wrap) ps.wrap(d);
        if (d.squaredNorm() < r2max) out.push_back(j);
      }
      int k = 0;
      while (k < D && ++t[k] == m[k]) t[k++] = 0;
      if (k == D) break;
    }
  });
}

template <int D>
NeighborList find_neighbors_brute_force(const ParticleSet<D>& ps, double radius) {
  check_input(ps, radius);
  const double r2max = radius * radius;
  return assemble_rows<D>(ps.size(), [&](std::size_t i, std::vector<Index>& out) {
    for (std::size_t j = 0; j < ps.size(); ++j)
      if (ps.displacement(i, j).squaredNorm() < r2max) out.push_back(static_cast<Index>(j));
  });
}

template NeighborList find_neighbors<2>(const ParticleSet<2>&, double);
template NeighborList find_neighbors<3>(const ParticleSet<3>&, double);
template NeighborList find_neighbors_brute_force<2>(const ParticleSet<2>&, double);
template NeighborList find_neighbors_brute_force<3>(const ParticleSet<3>&, double);

}  // namespace sphv
