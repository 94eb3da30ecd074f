// The cell-list neighbour search and its brute-force reference; the
// algorithm is described in sphv/neighbors.hpp, the grid and the binning are
// in cell_grid.hpp.
#include "sphv/neighbors.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "cell_grid.hpp"

namespace sphv {

namespace {

using cells::CellTable;
using cells::Grid;

/// Cells handed to a thread at a time: enough work (~100 particles) to make
/// the dynamic schedule's bookkeeping negligible, small enough to balance
/// clustered sets.
constexpr std::size_t kCellsPerTask = 64;
/// A row search costs ~0.1-1 us; below this many particles per thread a
/// second thread costs more than it saves.
constexpr std::size_t kMinRowsPerThread = 2048;
/// Rows longer than this are sorted by std::sort, shorter ones by insertion
/// sort (linear on the nearly sorted rows of cell-ordered input).
constexpr std::size_t kInsertionSortMax = 64;
/// Rows per work item of the brute-force reference.
constexpr std::size_t kBruteBlock = 64;

template <int D>
void check_input(const ParticleSet<D>& ps, double radius, const cells::Bounds<D>& box) {
  if (!std::isfinite(radius) || radius <= 0.0)
    throw std::invalid_argument("neighbour search radius must be finite and positive, got " +
                                std::to_string(radius));
  if (ps.size() >= static_cast<std::size_t>(std::numeric_limits<Index>::max()))
    throw std::invalid_argument("too many particles for 32-bit neighbour indices");
  if (box.first_bad < ps.size())
    throw std::invalid_argument("particle " + std::to_string(box.first_bad) +
                                " has a non-finite position");
  for (int k = 0; k < D; ++k) {
    const double L = ps.periodic.period[k];
    if (L > 0.0 && L < 2.0 * radius)
      throw std::invalid_argument("periodic length in direction " + std::to_string(k) +
                                  " must be at least twice the search radius");
  }
}

/// A position, or a period per direction (0: not periodic), as plain numbers.
template <int D>
using Point = std::array<double, D>;

/// |r_i - r_j|^2 < r2, with r_i - r_j by the minimum image in periodic
/// directions (ParticleSet::wrap's arithmetic): the one definition of a
/// neighbour (docs/method.md §1) that both searches use, term by term in
/// the same order, so that they agree to the last bit.
template <int D, bool Wrap>
inline bool within(const Point<D>& xi, const Point<D>& xj, double r2, const Point<D>& period) {
  static_assert(D == 2 || D == 3);
  const auto term = [&](int k) {
    double d = xi[k] - xj[k];
    if constexpr (Wrap) {
      if (period[k] > 0.0) d -= period[k] * std::round(d / period[k]);
    }
    return d * d;
  };
  // Written out (no loop over k), which lets the distance loops vectorise.
  double s = term(0) + term(1);
  if constexpr (D == 3) s += term(2);
  return s < r2;
}

template <int D>
Point<D> point(const Vec<D>& v) {
  Point<D> p;
  for (int k = 0; k < D; ++k) p[k] = v[k];
  return p;
}

/// Cells per search radius along x (1: cells of side h), and across (along
/// y and z). Along x a cell row's cells are consecutive in memory, so long
/// cells cost nothing there. In 3D, cells of side h/2 across (5 x 5 rows of
/// cells instead of 3 x 3 of side h) cover 3 x 2.5 x 2.5 h^3 instead of
/// 27 h^3, 31% fewer candidates, and on a row-major lattice at h/dx = 2 a
/// row of cells then holds one lattice row, so candidates arrive in
/// ascending input order and the rows need almost no sorting: callgrind
/// counts half the mispredicted branches, 3% fewer instructions, and the
/// search is ~13% faster. In 2D the same split gave 20% more instructions
/// (more, shorter runs) for no gain in time, so 2D keeps cells of side h.
constexpr int kReachX = 1;
template <int D>
constexpr int kReachAcross = D == 3 ? 2 : 1;
constexpr int kMaxAxisCells = 2 * 2 + 1;  // 2 kReachAcross + 1 at most

template <int D>
std::array<int, D> search_reach() {
  std::array<int, D> r{};
  r.fill(kReachAcross<D>);
  r[0] = kReachX;
  return r;
}

/// The cells within reach of c in direction k, ascending. A periodic
/// direction wraps, and with fewer than 2 reach + 1 cells it would visit a
/// cell twice: repeats are removed there. (Without wrapping the cells
/// c - reach .. c + reach inside the grid are distinct already.)
template <int D>
int axis_cells(const Grid<D>& g, int k, std::int64_t c, std::int64_t out[kMaxAxisCells]) {
  int m = 0;
  if (!g.periodic[k]) {
    for (std::int64_t v = std::max<std::int64_t>(0, c - g.reach[k]);
         v <= std::min<std::int64_t>(g.n[k] - 1, c + g.reach[k]); ++v)
      out[m++] = v;
    return m;
  }
  for (std::int64_t d = -g.reach[k]; d <= g.reach[k]; ++d) {
    const std::int64_t v = ((c + d) % g.n[k] + g.n[k]) % g.n[k];
    bool seen = false;
    for (int t = 0; t < m; ++t) seen |= out[t] == v;
    if (!seen) out[m++] = v;
  }
  for (int a = 1; a < m; ++a)  // ascending (a few entries)
    for (int b = a; b > 0 && out[b - 1] > out[b]; --b) std::swap(out[b - 1], out[b]);
  return m;
}

/// A cell's candidates: the particles of the cells within reach of it, as
/// runs [first, second) of the cell order. Along x the cells are
/// consecutive keys (one run, two where a periodic x wraps), so there are at
/// most two runs per (y[, z]) row of cells.
template <int D>
struct Stencil {
  static constexpr int kRows = D == 2 ? kMaxAxisCells : kMaxAxisCells * kMaxAxisCells;
  std::pair<Index, Index> runs[2 * kRows];
  int count = 0;
  std::size_t candidates = 0;
};

template <int D>
void stencil(const Grid<D>& g, const CellTable<D>& t, const cells::CellCoords<D>& c,
             Stencil<D>& st) {
  std::array<std::array<std::int64_t, kMaxAxisCells>, D> axis{};
  std::array<int, D> m{};
  for (int k = 0; k < D; ++k) m[k] = axis_cells(g, k, c[k], axis[k].data());
  // The x cells (ascending) as runs of consecutive cells [first, second]:
  // one, or two where a periodic x wraps.
  std::array<std::pair<std::int64_t, std::int64_t>, kMaxAxisCells> xruns{};
  int nx = 0;
  for (int a = 0; a < m[0]; ++a) {
    if (nx > 0 && axis[0][a] == xruns[nx - 1].second + 1) {
      xruns[nx - 1].second = axis[0][a];
    } else {
      xruns[nx++] = {axis[0][a], axis[0][a]};
    }
  }
  st.count = 0;
  st.candidates = 0;
  const auto add_row = [&](cells::CellCoords<D> lo) {
    for (int x = 0; x < nx; ++x) {
      cells::CellCoords<D> hi = lo;
      lo[0] = xruns[x].first;
      hi[0] = xruns[x].second;
      const auto r = t.range(g, lo, hi);
      if (r.second > r.first) {
        st.runs[st.count++] = r;
        st.candidates += r.second - r.first;
      }
    }
  };
  // Rows of cells in the cell order (z slowest), so that on cell-ordered
  // input the candidates arrive ascending.
  cells::CellCoords<D> lo{};
  for (int a = 0; a < m[D - 1]; ++a) {
    lo[D - 1] = axis[D - 1][a];
    if constexpr (D == 2) {
      add_row(lo);
    } else {
      for (int b = 0; b < m[1]; ++b) {
        lo[1] = axis[1][b];
        add_row(lo);
      }
    }
  }
}

/// Calls row(i, p, stencil) for every particle i (at position p of the cell
/// order), cell by cell, in parallel; each row is handled by exactly one
/// thread.
template <int D, class RowFn>
void for_each_row(const ParticleSet<D>& ps, const Grid<D>& g, const CellTable<D>& t, RowFn&& row) {
  const std::size_t slots = t.slots();
  const int threads = cells::chunks_for(ps.size(), kMinRowsPerThread);
#pragma omp parallel num_threads(threads)
  {
    Stencil<D> st;
#pragma omp for schedule(dynamic, kCellsPerTask)
    for (std::size_t s = 0; s < slots; ++s) {
      const auto [b, e] = t.slot_range(s);
      if (b == e) continue;
      stencil<D>(g, t, t.slot_cell(g, s), st);
      for (Index p = b; p < e; ++p) row(t.order[p], p, st);
    }
  }
}

/// The positions in cell order, as plain pointers (lets the distance loops
/// vectorise). at(q) is the position of the q-th particle of the cell order.
template <int D>
struct Coords {
  const double* x0;
  const double* x1;
  const double* x2;  // D == 3 only
  explicit Coords(const CellTable<D>& t)
      : x0(t.xs[0].data()), x1(t.xs[1].data()), x2(t.xs[D - 1].data()) {}
  Point<D> at(std::size_t q) const {
    if constexpr (D == 2) {
      return {x0[q], x1[q]};
    } else {
      return {x0[q], x1[q], x2[q]};
    }
  }
};

template <int D, bool Wrap>
std::uint64_t count_row(const Coords<D>& xs, std::size_t p, const Stencil<D>& st, double r2,
                        const Point<D>& period) {
  const Point<D> xi = xs.at(p);
  // Counted in a double (exact below 2^53): baseline x86-64 (SSE2) has no
  // vector compare-and-count of 64-bit integers, so an integer count would
  // not vectorise.
  double hits = 0.0;
  for (int r = 0; r < st.count; ++r) {
    const std::size_t a = st.runs[r].first, b = st.runs[r].second;
    for (std::size_t q = a; q < b; ++q) hits += within<D, Wrap>(xi, xs.at(q), r2, period) ? 1.0 : 0.0;
  }
  return static_cast<std::uint64_t>(hits);
}

/// Writes the first `length` hits of a row, in cell order, to `out` (the
/// row's place in the result) and returns how many it found. Branch-free:
/// every candidate is stored at out[h] and h advances on a hit; once the row
/// is full, stores go to a sink, so nothing is written past the row, and the
/// scan stops after the run that completed the row.
template <int D, bool Wrap>
std::size_t fill_row(const Coords<D>& xs, const Index* order, std::size_t p, const Stencil<D>& st,
                     double r2, const Point<D>& period, Index* out, std::size_t length) {
  const Point<D> xi = xs.at(p);
  Index sink = 0;
  std::size_t h = 0;
  for (int r = 0; r < st.count && h < length; ++r) {
    const std::size_t a = st.runs[r].first, b = st.runs[r].second;
    for (std::size_t q = a; q < b; ++q) {
      *(h < length ? out + h : &sink) = order[q];
      h += within<D, Wrap>(xi, xs.at(q), r2, period) ? 1 : 0;
    }
  }
  return h;
}

void sort_row(Index* a, std::size_t n) {
  if (n > kInsertionSortMax) {
    std::sort(a, a + n);
    return;
  }
  for (std::size_t k = 1; k < n; ++k) {
    const Index v = a[k];
    std::size_t p = k;
    for (; p > 0 && a[p - 1] > v; --p) a[p] = a[p - 1];
    a[p] = v;
  }
}

/// a[0] = 0 and a[i] (i >= 1) a row length on entry; offsets on exit. Parts
/// of the array are summed in parallel, then offset by the parts before.
void prefix_sum(BulkVector<std::uint64_t>& a) {
  const std::size_t n = a.size();
  const int parts = cells::chunks_for(n);
  std::vector<std::uint64_t> base(static_cast<std::size_t>(parts) + 1, 0);
#pragma omp parallel num_threads(parts)
  {
#pragma omp for schedule(static, 1)
    for (int t = 0; t < parts; ++t) {
      const auto [b, e] = cells::part(n, parts, t);
      for (std::size_t i = b + 1; i < e; ++i) a[i] += a[i - 1];
      base[static_cast<std::size_t>(t) + 1] = e > b ? a[e - 1] : 0;
    }
#pragma omp single
    for (std::size_t t = 0; t < static_cast<std::size_t>(parts); ++t) base[t + 1] += base[t];
#pragma omp for schedule(static, 1)
    for (int t = 1; t < parts; ++t) {
      const auto [b, e] = cells::part(n, parts, t);
      for (std::size_t i = b; i < e; ++i) a[i] += base[static_cast<std::size_t>(t)];
    }
  }
}

template <int D, bool Wrap>
void search(const ParticleSet<D>& ps, const Grid<D>& g, const CellTable<D>& t, double radius,
            NeighborList& nl) {
  const double r2 = radius * radius;
  const Point<D> period = point<D>(ps.periodic.period);
  nl.offsets.resize(ps.size() + 1);
  nl.offsets[0] = 0;
  const Coords<D> xs(t);
  for_each_row(ps, g, t, [&](Index i, Index p, const Stencil<D>& st) {
    nl.offsets[i + 1] = count_row<D, Wrap>(xs, p, st, r2, period);
  });
  prefix_sum(nl.offsets);
  nl.indices.resize(nl.offsets.back());
  std::atomic<bool> disagree{false};
  for_each_row(ps, g, t, [&](Index i, Index p, const Stencil<D>& st) {
    Index* row = nl.indices.data() + nl.offsets[i];
    const std::size_t length = nl.offsets[i + 1] - nl.offsets[i];
    // Both passes run the same arithmetic, so the fill finds every hit the
    // count found; the check guards against a broken build.
    if (fill_row<D, Wrap>(xs, t.order.data(), p, st, r2, period, row, length) != length) {
      disagree.store(true, std::memory_order_relaxed);
      return;
    }
    sort_row(row, length);
  });
  if (disagree.load()) throw std::logic_error("neighbour search: counting and filling passes disagree");
}

}  // namespace

template <int D>
void find_neighbors(const ParticleSet<D>& ps, double radius, NeighborList& out) {
  const auto box = cells::scan_bounds(ps);
  check_input(ps, radius, box);
  if (ps.size() == 0) {
    out.offsets.assign(1, 0);
    out.indices.clear();
    return;
  }
  const Grid<D> g = cells::make_grid<D>(ps, radius, search_reach<D>(), box);
  const CellTable<D> table = cells::bin(ps, g);
  if (ps.has_periodicity())
    search<D, true>(ps, g, table, radius, out);
  else
    search<D, false>(ps, g, table, radius, out);
}

template <int D>
NeighborList find_neighbors(const ParticleSet<D>& ps, double radius) {
  NeighborList nl;
  find_neighbors(ps, radius, nl);
  return nl;
}

template <int D>
NeighborList find_neighbors_brute_force(const ParticleSet<D>& ps, double radius) {
  check_input(ps, radius, cells::scan_bounds(ps));
  const std::size_t n = ps.size();
  const double r2 = radius * radius;
  const bool wrap = ps.has_periodicity();
  const Point<D> period = point<D>(ps.periodic.period);
  // One pass into per-block buffers (rows come out sorted, j ascending),
  // concatenated in block order: the reference stays as simple as possible.
  const std::size_t blocks = (n + kBruteBlock - 1) / kBruteBlock;
  std::vector<std::vector<Index>> block_idx(blocks);
  NeighborList nl;
  nl.offsets.resize(n + 1);
  nl.offsets[0] = 0;
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t b = 0; b < blocks; ++b) {
    for (std::size_t i = b * kBruteBlock; i < std::min(n, (b + 1) * kBruteBlock); ++i) {
      const std::size_t before = block_idx[b].size();
      for (std::size_t j = 0; j < n; ++j) {
        const Point<D> xi = point<D>(ps.x[i]), xj = point<D>(ps.x[j]);
        if (wrap ? within<D, true>(xi, xj, r2, period) : within<D, false>(xi, xj, r2, period))
          block_idx[b].push_back(static_cast<Index>(j));
      }
      nl.offsets[i + 1] = block_idx[b].size() - before;
    }
  }
  prefix_sum(nl.offsets);
  nl.indices.resize(nl.offsets.back());
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < blocks; ++b)
    std::copy(block_idx[b].begin(), block_idx[b].end(),
              nl.indices.begin() + static_cast<std::ptrdiff_t>(nl.offsets[b * kBruteBlock]));
  return nl;
}

template NeighborList find_neighbors<2>(const ParticleSet<2>&, double);
template NeighborList find_neighbors<3>(const ParticleSet<3>&, double);
template void find_neighbors<2>(const ParticleSet<2>&, double, NeighborList&);
template void find_neighbors<3>(const ParticleSet<3>&, double, NeighborList&);
template NeighborList find_neighbors_brute_force<2>(const ParticleSet<2>&, double);
template NeighborList find_neighbors_brute_force<3>(const ParticleSet<3>&, double);

}  // namespace sphv
