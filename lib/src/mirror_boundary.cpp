// The mirrored boundary (mirror_boundary.hpp, docs/method.md §8.2).
#include "sphv/mirror_boundary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "sphv/point_sampler.hpp"
#include "sphv/projection.hpp"

namespace sphv {

namespace {

using SI = SparseMatrixR::StorageIndex;

/// A normal component below this (a unit normal's) means "no face along this
/// axis": the layout's corner normals have components 1/sqrt(D) >= 0.577.
constexpr double kNormalAxisThreshold = 1e-6;

/// Row p of the interpolation: a copy when a fluid source sits on the point,
/// else the sampler's weights. Returns whether it was a copy.
template <int D>
bool interpolation_row(const ParticleSet<D>& ps, const PointSampler<D>& s, std::size_t p,
                       const Vec<D>& m, double h, const std::vector<std::int64_t>& unknown,
                       MirrorMap& map) {
  const auto src = s.sources(p);
  const auto wts = s.weights(p);
  for (std::uint32_t j : src)
    if ((ps.x[j] - m).norm() <= kMirrorCopyTolerance * h) {
      map.column.push_back(static_cast<std::uint32_t>(unknown[j]));
      map.weight.push_back(1.0);
      return true;
    }
  for (std::size_t t = 0; t < src.size(); ++t) {
    map.column.push_back(static_cast<std::uint32_t>(unknown[src[t]]));
    map.weight.push_back(wts[t]);
  }
  return false;
}

}  // namespace

template <int D>
MirrorPoints mirror_points_of(const Layout<D>& layout) {
  MirrorPoints out;
  out.reserve(layout.band.size() * D);
  for (const auto& b : layout.band)
    for (int k = 0; k < D; ++k) out.push_back(b.mirror[k]);
  return out;
}

template <int D>
MirrorPoints mirror_points_from_normals(const ParticleSet<D>& ps, const Box<D>& box) {
  MirrorPoints out;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.is_fluid(i)) continue;
    Vec<D> m = ps.x[i];
    bool any = false;
    for (int k = 0; k < D; ++k) {
      const double nk = ps.normal[i][k];
      if (!(std::abs(nk) > kNormalAxisThreshold)) continue;
      const double wall = nk > 0.0 ? box.hi[k] : box.lo[k];
      const bool beyond = nk > 0.0 ? ps.x[i][k] > wall : ps.x[i][k] < wall;
      if (!beyond)
        throw std::invalid_argument(
            "boundary particle " + std::to_string(i) + " has a normal through the " +
            (nk > 0.0 ? "upper" : "lower") + " wall of axis " + std::to_string(k) + " at " +
            std::to_string(wall) + " but does not lie beyond it (coordinate " +
            std::to_string(ps.x[i][k]) + "): no mirror point");
      m[k] = 2.0 * wall - ps.x[i][k];
      any = true;
    }
    if (!any)
      throw std::invalid_argument("boundary particle " + std::to_string(i) +
                                  " has no normal (no wall to mirror it across)");
    for (int k = 0; k < D; ++k) out.push_back(m[k]);
  }
  return out;
}

template <int D>
MirrorMap build_mirror_map(const Discretization<D>& d, std::span<const double> mirror) {
  const auto& ps = d.ps;
  const std::size_t n = ps.size();
  MirrorMap map;
  map.unknown.assign(n, -1);
  std::vector<std::uint8_t> is_source(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (ps.is_fluid(i)) {
      map.unknown[i] = static_cast<std::int64_t>(map.fluid.size());
      map.fluid.push_back(static_cast<Index>(i));
      is_source[i] = 1;
    } else {
      map.band.push_back(static_cast<Index>(i));
    }
  }
  if (mirror.size() != map.band.size() * D)
    throw std::invalid_argument("the mirrored boundary needs " + std::to_string(D) +
                                " mirror coordinates for each of the " +
                                std::to_string(map.band.size()) + " boundary particles, got " +
                                std::to_string(mirror.size()) + " numbers");
  std::vector<Vec<D>> points(map.band.size());
  for (std::size_t r = 0; r < points.size(); ++r)
    for (int k = 0; k < D; ++k) {
      points[r][k] = mirror[r * D + static_cast<std::size_t>(k)];
      if (!std::isfinite(points[r][k]))
        throw std::invalid_argument("the mirror point of boundary particle " +
                                    std::to_string(map.band[r]) + " is not finite");
    }
  if (map.fluid.empty()) {
    if (points.empty()) return map;
    throw std::invalid_argument("the mirrored boundary needs fluid particles");
  }
  const PointSampler<D> sampler(ps, is_source, d.W, points);
  map.shepard_fallbacks = sampler.shepard_fallbacks();
  for (std::size_t r = 0; r < points.size(); ++r) {
    if (!sampler.has_sources(r))
      throw std::invalid_argument(
          "no fluid particle lies within h of the mirror point of boundary particle " +
          std::to_string(map.band[r]) + ": the band is deeper than the fluid beyond its wall");
    map.copies += interpolation_row(ps, sampler, r, points[r], d.W.h(), map.unknown, map) ? 1 : 0;
    map.offsets.push_back(map.column.size());
  }
  return map;
}

SparseMatrixR fold_mirror_columns(const SparseMatrixR& rows, const MirrorMap& map) {
  const auto m = static_cast<std::size_t>(rows.rows());
  if (static_cast<std::size_t>(rows.cols()) != map.unknown.size())
    throw std::invalid_argument("fold_mirror_columns: the rows have " + std::to_string(rows.cols()) +
                                " columns for " + std::to_string(map.unknown.size()) + " particles");
  // The band row of each band particle (its row of P).
  std::vector<std::int64_t> band_row(map.unknown.size(), -1);
  for (std::size_t r = 0; r < map.band.size(); ++r) band_row[map.band[r]] = static_cast<std::int64_t>(r);
  const SI* outer = rows.outerIndexPtr();
  const SI* inner = rows.innerIndexPtr();
  const double* val = rows.valuePtr();
  // Pass 1: an upper bound of each folded row's length (before merging).
  std::vector<std::uint64_t> bound(m + 1, 0);
  for (std::size_t k = 0; k < m; ++k) {
    std::uint64_t c = 0;
    for (SI e = outer[k]; e < outer[k + 1]; ++e) {
      const std::int64_t r = band_row[static_cast<std::size_t>(inner[e])];
      c += r < 0 ? 1 : map.offsets[static_cast<std::size_t>(r) + 1] - map.offsets[static_cast<std::size_t>(r)];
    }
    bound[k + 1] = bound[k] + c;
  }
  // Pass 2: each row's (column, value) pairs, sorted and merged in place.
  std::vector<std::pair<std::uint32_t, double>> buf(bound[m]);
  std::vector<std::uint64_t> length(m, 0);
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < m; ++k) {
    auto* b = buf.data() + bound[k];
    std::uint64_t c = 0;
    for (SI e = outer[k]; e < outer[k + 1]; ++e) {
      const auto j = static_cast<std::size_t>(inner[e]);
      const std::int64_t r = band_row[j];
      if (r < 0) {
        b[c++] = {static_cast<std::uint32_t>(map.unknown[j]), val[e]};
        continue;
      }
      for (std::uint64_t t = map.offsets[static_cast<std::size_t>(r)];
           t < map.offsets[static_cast<std::size_t>(r) + 1]; ++t)
        b[c++] = {map.column[t], val[e] * map.weight[t]};
    }
    std::stable_sort(b, b + c, [](const auto& x, const auto& y) { return x.first < y.first; });
    std::uint64_t out = 0;
    for (std::uint64_t t = 0; t < c; ++t) {
      if (out > 0 && b[out - 1].first == b[t].first) b[out - 1].second += b[t].second;
      else b[out++] = b[t];
    }
    length[k] = out;
  }
  std::uint64_t nnz = 0;
  for (auto l : length) nnz += l;
  if (nnz > static_cast<std::uint64_t>(std::numeric_limits<SI>::max()))
    throw std::invalid_argument("the mirrored system would have " + std::to_string(nnz) +
                                " non-zeros, more than its index type addresses");
  SparseMatrixR A(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(map.unknowns()));
  A.resizeNonZeros(static_cast<Eigen::Index>(nnz));
  SI* o = A.outerIndexPtr();
  o[0] = 0;
  for (std::size_t k = 0; k < m; ++k) o[k + 1] = o[k] + static_cast<SI>(length[k]);
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < m; ++k)
    for (std::uint64_t t = 0; t < length[k]; ++t) {
      A.innerIndexPtr()[o[k] + static_cast<SI>(t)] = static_cast<SI>(buf[bound[k] + t].first);
      A.valuePtr()[o[k] + static_cast<SI>(t)] = buf[bound[k] + t].second;
    }
  return A;
}

std::vector<double> expand_mirrored(const MirrorMap& map, std::size_t particles,
                                    std::span<const double> q_fluid) {
  if (q_fluid.size() != map.unknowns() || particles != map.unknown.size())
    throw std::invalid_argument("expand_mirrored: " + std::to_string(q_fluid.size()) +
                                " values for " + std::to_string(map.unknowns()) + " unknowns");
  std::vector<double> q(particles, 0.0);
  for (std::size_t k = 0; k < map.fluid.size(); ++k) q[map.fluid[k]] = q_fluid[k];
  for (std::size_t r = 0; r < map.band.size(); ++r) {
    double s = 0.0;
    for (std::uint64_t t = map.offsets[r]; t < map.offsets[r + 1]; ++t)
      s += map.weight[t] * q_fluid[map.column[t]];
    q[map.band[r]] = s;
  }
  return q;
}

template <int D>
ProjectionSystem assemble_mirrored_projection(const ProjectionScheme& scheme,
                                              const Discretization<D>& d,
                                              std::span<const Vec<D>> w, const MirrorMap& map) {
  const RowSelection fluid_rows{std::span<const Index>(map.fluid)};
  ProjectionSystem rows = assemble_projection(scheme, d, w, fluid_rows);
  return {fold_mirror_columns(rows.A, map), std::move(rows.b)};
}

template <int D>
ProjectionSystem assemble_mirrored_projection(const ProjectionScheme& scheme,
                                              const Discretization<D>& d, std::span<const Vec<D>> w,
                                              const MirrorMap& map, std::span<const Index> unknowns) {
  std::vector<Index> particles(unknowns.size());
  for (std::size_t r = 0; r < unknowns.size(); ++r) {
    if (unknowns[r] >= map.unknowns())
      throw std::invalid_argument("assemble_mirrored_projection: unknown " + std::to_string(unknowns[r]) +
                                  " of " + std::to_string(map.unknowns()));
    particles[r] = map.fluid[unknowns[r]];
  }
  ProjectionSystem rows = assemble_projection(scheme, d, w, RowSelection(std::span<const Index>(particles)));
  return {fold_mirror_columns(rows.A, map), std::move(rows.b)};
}

#define SPHV_INSTANTIATE(D)                                                                      \
  template MirrorPoints mirror_points_of<D>(const Layout<D>&);                                  \
  template MirrorPoints mirror_points_from_normals<D>(const ParticleSet<D>&, const Box<D>&);    \
  template MirrorMap build_mirror_map<D>(const Discretization<D>&, std::span<const double>);    \
  template ProjectionSystem assemble_mirrored_projection<D>(                                     \
      const ProjectionScheme&, const Discretization<D>&, std::span<const Vec<D>>, const MirrorMap&); \
  template ProjectionSystem assemble_mirrored_projection<D>(const ProjectionScheme&,             \
                                                            const Discretization<D>&,            \
                                                            std::span<const Vec<D>>,             \
                                                            const MirrorMap&, std::span<const Index>);
SPHV_INSTANTIATE(2)
SPHV_INSTANTIATE(3)
#undef SPHV_INSTANTIATE

}  // namespace sphv
