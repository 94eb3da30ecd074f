// Moving-least-squares point interpolation (point_sampler.hpp).
#include "sphv/point_sampler.hpp"

#include <Eigen/LU>
#include <stdexcept>

#include "sphv/neighbors.hpp"

namespace sphv {

template <int D>
PointSampler<D>::PointSampler(const ParticleSet<D>& ps, std::span<const std::uint8_t> use_source,
                              const Kernel<D>& W, std::span<const Vec<D>> points) {
  if (use_source.size() != ps.size())
    throw std::invalid_argument("PointSampler: source mask has " +
                                std::to_string(use_source.size()) + " entries for " +
                                std::to_string(ps.size()) + " particles");
  // One neighbour search over sources and points together (so that the
  // cell list and the periodic minimum image are those of find_neighbors).
  ParticleSet<D> all;
  all.periodic = ps.periodic;
  all.update_periodicity();
  std::vector<std::uint32_t> src;
  for (std::size_t j = 0; j < ps.size(); ++j)
    if (use_source[j]) {
      src.push_back(static_cast<std::uint32_t>(j));
      all.add(ps.x[j], 1.0);
    }
  const std::size_t ns = src.size();
  for (const auto& p : points) all.add(p, 1.0);
  const NeighborList nl = find_neighbors(all, W.h());

  using Mom = Eigen::Matrix<double, D + 1, D + 1>;
  using Ext = Eigen::Matrix<double, D + 1, 1>;
  offsets_.assign(points.size() + 1, 0);
  std::vector<std::uint32_t> js;
  std::vector<Ext> ext;
  std::vector<double> base;
  for (std::size_t p = 0; p < points.size(); ++p) {
    const std::size_t row = ns + p;
    js.clear();
    ext.clear();
    base.clear();
    Mom M = Mom::Zero();
    double wsum = 0.0;
    for (Index k : nl.row(row)) {
      if (k >= ns) continue;  // another point
      const std::size_t j = src[k];
      const Vec<D> d = -all.displacement(row, k);  // x_j - p, minimum image
      const double w = ps.mass[j] / ps.rho[j] * W.W(d.norm());
      if (!(w > 0.0)) continue;
      Ext e;
      e[0] = 1.0;
      e.template tail<D>() = d;
      M += w * e * e.transpose();
      wsum += w;
      js.push_back(static_cast<std::uint32_t>(j));
      ext.push_back(e);
      base.push_back(w);
    }
    if (!js.empty()) {
      Eigen::FullPivLU<Mom> lu(M);
      const bool linear = js.size() > static_cast<std::size_t>(D) &&
                          lu.rcond() > kMlsMinReciprocalCondition;
      Ext row0 = Ext::Zero();
      if (linear) {
        // First row of M^-1 (M is symmetric): solve M x = e_0.
        row0 = lu.solve(Ext::Unit(0));
      } else {
        ++fallbacks_;
      }
      for (std::size_t t = 0; t < js.size(); ++t) {
        source_.push_back(js[t]);
        weight_.push_back(linear ? base[t] * row0.dot(ext[t]) : base[t] / wsum);
      }
    }
    offsets_[p + 1] = source_.size();
  }
}

template <int D>
std::vector<double> PointSampler<D>::interpolate(std::span<const double> f) const {
  std::vector<double> out(size(), 0.0);
  for (std::size_t p = 0; p < size(); ++p) {
    double s = 0.0;
    for (std::uint64_t k = offsets_[p]; k < offsets_[p + 1]; ++k) s += weight_[k] * f[source_[k]];
    out[p] = s;
  }
  return out;
}

template <int D>
std::vector<Vec<D>> PointSampler<D>::interpolate(std::span<const Vec<D>> f) const {
  std::vector<Vec<D>> out(size(), Vec<D>::Zero());
  for (std::size_t p = 0; p < size(); ++p) {
    Vec<D> s = Vec<D>::Zero();
    for (std::uint64_t k = offsets_[p]; k < offsets_[p + 1]; ++k) s += weight_[k] * f[source_[k]];
    out[p] = s;
  }
  return out;
}

template class PointSampler<2>;
template class PointSampler<3>;

}  // namespace sphv
