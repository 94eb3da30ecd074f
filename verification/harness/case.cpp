#include "harness/case.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include <fmt/format.h>

#include "sphv/operators.hpp"

namespace sphv::harness {

namespace {
std::map<std::string, CaseKind, std::less<>>& kind_registry() {
  static std::map<std::string, CaseKind, std::less<>> r;
  return r;
}
}  // namespace

std::string PathSpec::label() const {
  if (name == "fixed-ratio") return fmt::format("fixed-ratio-{}", ratio);
  if (name == "fixed-h") return fmt::format("fixed-h-{}", h);
  if (name == "h-sqrt-dx") return fmt::format("h-sqrt-dx-{}", c);
  return name;
}

Level level_of(const PathSpec& path, int index) {
  if (index < 0 || index >= static_cast<int>(path.cells.size()))
    throw std::out_of_range(fmt::format("path {} has no level {}", path.label(), index));
  Level l;
  l.index = index;
  l.cells = path.cells[static_cast<std::size_t>(index)];
  l.dx = 1.0 / l.cells;
  if (path.name == "fixed-ratio") {
    l.h = path.ratio * l.dx;
  } else if (path.name == "fixed-h") {
    l.h = path.h;
  } else if (path.name == "h-sqrt-dx") {
    l.h = path.c * std::sqrt(l.dx);
  } else {
    throw std::invalid_argument("unknown refinement path '" + path.name +
                                "' (known: fixed-ratio, fixed-h, h-sqrt-dx)");
  }
  return l;
}

std::string CaseSpec::name() const {
  std::string lay = layout.name;
  if (layout.name == "jittered") lay += fmt::format("-{}", layout.jitter);
  return fmt::format("{}/{}/{}/{}/{}/{}/{}/{}d", op, formula, kernel_name(kernel), field, lay,
                     layout.band ? "band" : "no-band", path.label(), dim);
}

namespace {
LayoutOptions options_for(const LayoutSpec& layout, const Level& lev) {
  LayoutOptions o;
  o.lattice = layout.lattice;
  o.dx = lev.dx;
  o.jitter = layout.jitter;
  o.seed = layout.seed;
  o.band_width = layout.band ? lev.h : 0.0;  // full support for every fluid particle (docs/method.md §4)
  return o;
}

template <int D>
ParticleSystem<D> level_system(const Box<D>& box, const LayoutOptions& options, KernelType type,
                               double h) {
  const Kernel<D> W(type, h);
  return ParticleSystem<D>(make_layout<D>(box, options, W), W);
}

// The interior region: fluid particles with their full support in the box.
template <int D>
std::vector<std::uint8_t> mark_interior(const ParticleSet<D>& ps, const Box<D>& box, double h) {
  std::vector<std::uint8_t> interior(ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i)
    interior[i] = ps.is_fluid(i) && in_interior<D>(box, ps.x[i], h);
  return interior;
}
}  // namespace

template <int D>
LevelGeometry<D>::LevelGeometry(const LayoutSpec& layout, const Level& lev, KernelType type)
    : level(lev),
      box{},
      options(options_for(layout, lev)),
      system(level_system<D>(box, options, type, lev.h)),
      kernel(system.kernel()),
      ps(system.particles()),
      nl(system.neighbors()),
      disc(system.discretization()),
      interior(mark_interior<D>(ps, box, kernel.h())),
      setups(disc) {}

template <int D>
std::vector<ResultRow> error_rows(const CaseSpec& c, const LevelGeometry<D>& g,
                                  std::span<const double> err) {
  if (err.size() != g.ps.size())
    throw std::logic_error(fmt::format("case {}: {} errors for {} particles", c.name(), err.size(),
                                       g.ps.size()));
  std::vector<ResultRow> rows;
  for (const char* region : {"interior", "all"}) {
    const bool only_interior = std::string_view(region) == "interior";
    // Sums in particle order by one thread: deterministic (common.md).
    double sum2 = 0.0, emax = 0.0;
    std::size_t count = 0;
    bool nan = false;
    for (std::size_t i = 0; i < g.ps.size(); ++i) {
      if (!g.ps.is_fluid(i) || (only_interior && !g.interior[i])) continue;
      const double e = err[i];
      if (std::isnan(e)) nan = true;
      sum2 += e * e;
      emax = std::max(emax, std::abs(e));
      ++count;
    }
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    const double l2 = count ? std::sqrt(sum2 / static_cast<double>(count)) : kNaN;
    const double linf = count ? emax : kNaN;
    for (const char* norm : {"l2", "linf"}) {
      ResultRow r;
      r.study = c.study;
      r.case_name = c.name();
      r.op = c.op;
      r.formula = c.formula;
      r.kernel = std::string(kernel_name(c.kernel));
      r.field = c.field;
      r.layout = c.layout.name;
      r.jitter = c.layout.jitter;
      r.path = c.path.name;
      r.level = g.level.index;
      r.n_particles = g.n_fluid();
      r.dx = g.level.dx;
      r.h = g.level.h;
      r.h_over_dx = g.level.h / g.level.dx;
      r.region = region;
      r.norm = norm;
      r.error = nan ? kNaN : (std::string_view(norm) == "l2" ? l2 : linf);
      r.dim = D;
      r.band = c.layout.band;
      r.field_expr = c.field_expr;
      r.field_properties = c.field_properties;
      rows.push_back(std::move(r));
    }
  }
  return rows;
}

CaseRegistration::CaseRegistration(CaseKind kind) {
  auto& r = kind_registry();
  const std::string name = kind.name;
  if (!r.emplace(name, std::move(kind)).second)
    throw std::logic_error("case kind '" + name + "' registered twice");
}

std::vector<const CaseKind*> case_kinds() {
  std::vector<const CaseKind*> out;
  for (const auto& [name, kind] : kind_registry()) out.push_back(&kind);
  return out;
}

const CaseKind& find_case_kind(std::string_view name) {
  const auto& r = kind_registry();
  if (auto it = r.find(name); it != r.end()) return it->second;
  std::string known;
  for (const auto& [n, k] : r) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown case kind '" + std::string(name) + "' (known: " + known +
                              ")");
}

template struct LevelGeometry<2>;
template struct LevelGeometry<3>;
template std::vector<ResultRow> error_rows<2>(const CaseSpec&, const LevelGeometry<2>&,
                                              std::span<const double>);
template std::vector<ResultRow> error_rows<3>(const CaseSpec&, const LevelGeometry<3>&,
                                              std::span<const double>);

}  // namespace sphv::harness
