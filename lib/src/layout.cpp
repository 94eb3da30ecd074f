#include "sphv/layout.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace sphv {

std::string_view lattice_name(LatticeKind k) {
  return k == LatticeKind::Square ? "lattice" : "hexagonal";
}
std::optional<LatticeKind> parse_lattice(std::string_view s) {
  if (s == "lattice" || s == "square") return LatticeKind::Square;
  if (s == "hexagonal") return LatticeKind::Hexagonal;
  return std::nullopt;
}

namespace {

// SplitMix64 (Steele, Lea & Flood 2014): a fixed, portable generator, so a
// seed gives the same jitter with every standard library.
struct SplitMix64 {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform(double a, double b) {  // in [a, b)
    return a + (b - a) * static_cast<double>(next() >> 11) * 0x1.0p-53;
  }
};

void check_options(const LayoutOptions& o, int d) {
  auto bad = [](const std::string& m) { throw std::invalid_argument("layout: " + m); };
  if (!(std::isfinite(o.dx) && o.dx > 0.0)) bad("dx must be finite and positive");
  if (!(o.jitter >= 0.0 && o.jitter < 0.5)) bad("jitter must lie in [0, 0.5)");
  if (!(std::isfinite(o.band_width) && o.band_width >= 0.0)) bad("band width must be >= 0");
  if (!(std::isfinite(o.rho_ref) && o.rho_ref > 0.0)) bad("reference density must be positive");
  if (o.lattice == LatticeKind::Hexagonal && d != 2) bad("the hexagonal lattice is 2D only");
}

// Number of cells along each axis and their spacing.
template <int D>
void cells(const Box<D>& box, const LayoutOptions& o, std::array<long, D>& n, Vec<D>& sp) {
  for (int k = 0; k < D; ++k) {
    const double L = box.hi[k] - box.lo[k];
    if (!(std::isfinite(L) && L > 0.0))
      throw std::invalid_argument("layout: box must have positive, finite sides");
    double target = o.dx;
    if (o.lattice == LatticeKind::Hexagonal && k == 1) target = o.dx * std::sqrt(3.0) / 2.0;
    const double ratio = L / target;
    n[k] = std::lround(ratio);
    if (n[k] < 1) throw std::invalid_argument("layout: dx larger than the box");
    if (n[k] > 100000000L) throw std::invalid_argument("layout: too many particles");
    const bool must_fit = !(o.lattice == LatticeKind::Hexagonal && k == 1);
    if (must_fit && std::abs(ratio - static_cast<double>(n[k])) > 1e-9 * ratio)
      throw std::invalid_argument("layout: box side " + std::to_string(L) +
                                  " is not a whole number of spacings dx = " +
                                  std::to_string(o.dx));
    sp[k] = L / static_cast<double>(n[k]);
  }
}

// Position of lattice site c (cell-centred; hexagonal rows alternate a half
// spacing shift in x).
template <int D>
Vec<D> site(const Box<D>& box, const LayoutOptions& o, const Vec<D>& sp,
            const std::array<long, D>& c) {
  Vec<D> p;
  for (int k = 0; k < D; ++k) p[k] = box.lo[k] + (static_cast<double>(c[k]) + 0.5) * sp[k];
  if (o.lattice == LatticeKind::Hexagonal) {
    const long row = c[1];
    const bool odd = ((row % 2) + 2) % 2 == 1;
    p[0] += (odd ? 0.25 : -0.25) * sp[0];
  }
  return p;
}

}  // namespace

template <int D>
Vec<D> lattice_spacing(const Box<D>& box, const LayoutOptions& opt) {
  check_options(opt, D);
  std::array<long, D> n;
  Vec<D> sp;
  cells<D>(box, opt, n, sp);
  return sp;
}

template <int D>
double uniform_lattice_density(const Box<D>& box, const LayoutOptions& opt,
                               const Kernel<D>& kernel) {
  const Vec<D> sp = lattice_spacing(box, opt);
  const double mass = opt.rho_ref * sp.prod();
  std::array<long, D> m, c;
  for (int k = 0; k < D; ++k) m[k] = static_cast<long>(std::ceil(kernel.h() / sp[k])) + 1;
  for (int k = 0; k < D; ++k) c[k] = -m[k];
  // Sum over sites relative to a particle at the origin, on an even row.
  double rho = 0.0;
  while (true) {
    Vec<D> p;
    for (int k = 0; k < D; ++k) p[k] = static_cast<double>(c[k]) * sp[k];
    if (opt.lattice == LatticeKind::Hexagonal && (((c[1] % 2) + 2) % 2 == 1)) p[0] += 0.5 * sp[0];
    rho += mass * kernel.W(p.norm());
    int k = 0;
    while (k < D) {
      if (++c[k] <= m[k]) break;
      c[k] = -m[k];
      ++k;
    }
    if (k == D) break;
  }
  return rho;
}

template <int D>
ParticleSet<D> make_layout(const Box<D>& box, const LayoutOptions& opt, const Kernel<D>& kernel) {
  check_options(opt, D);
  std::array<long, D> n;
  Vec<D> sp;
  cells<D>(box, opt, n, sp);
  const double mass = opt.rho_ref * sp.prod();
  std::array<long, D> nb{};
  for (int k = 0; k < D; ++k)
    nb[k] = opt.band_width > 0.0 ? static_cast<long>(std::ceil(opt.band_width / sp[k] - 1e-9)) : 0;
  double cnt = 1;
  for (int k = 0; k < D; ++k) cnt *= static_cast<double>(n[k] + 2 * nb[k]);
  if (cnt > 2.0e8) throw std::invalid_argument("layout: more than 2e8 particles requested");

  ParticleSet<D> ps;
  ps.x.reserve(static_cast<std::size_t>(cnt));
  SplitMix64 rng{opt.seed};
  const double rho0 = nb[0] > 0 ? uniform_lattice_density<D>(box, opt, kernel) : 0.0;

  // Two passes over the extended index range: fluid sites, then band sites.
  for (int pass = 0; pass < 2; ++pass) {
    std::array<long, D> c;
    for (int k = 0; k < D; ++k) c[k] = -nb[k];
    while (true) {
      bool inside = true;
      for (int k = 0; k < D; ++k) inside &= (c[k] >= 0 && c[k] < n[k]);
      Vec<D> p = site<D>(box, opt, sp, c);
      if (pass == 0 && inside) {
        if (opt.jitter > 0.0)
          for (int k = 0; k < D; ++k) p[k] += rng.uniform(-opt.jitter, opt.jitter) * sp[k];
        ps.add(p, mass);
      } else if (pass == 1 && !inside) {
        Vec<D> normal = Vec<D>::Zero();
        for (int k = 0; k < D; ++k) {
          if (c[k] < 0) normal[k] = -1.0;
          if (c[k] >= n[k]) normal[k] = 1.0;
        }
        ps.add(p, mass, Kind::Boundary, normal.normalized(), rho0);
      }
      int k = 0;
      while (k < D) {
        if (++c[k] < n[k] + nb[k]) break;
        c[k] = -nb[k];
        ++k;
      }
      if (k == D) break;
    }
  }
  return ps;
}

template <int D>
bool in_interior(const Box<D>& box, const Vec<D>& x, double radius) {
  for (int k = 0; k < D; ++k)
    if (x[k] - box.lo[k] < radius || box.hi[k] - x[k] < radius) return false;
  return true;
}

template ParticleSet<2> make_layout<2>(const Box<2>&, const LayoutOptions&, const Kernel<2>&);
template ParticleSet<3> make_layout<3>(const Box<3>&, const LayoutOptions&, const Kernel<3>&);
template double uniform_lattice_density<2>(const Box<2>&, const LayoutOptions&, const Kernel<2>&);
template double uniform_lattice_density<3>(const Box<3>&, const LayoutOptions&, const Kernel<3>&);
template Vec<2> lattice_spacing<2>(const Box<2>&, const LayoutOptions&);
template Vec<3> lattice_spacing<3>(const Box<3>&, const LayoutOptions&);
template bool in_interior<2>(const Box<2>&, const Vec<2>&, double);
template bool in_interior<3>(const Box<3>&, const Vec<3>&, double);

}  // namespace sphv
