#include "harness/convergence.hpp"

#include <algorithm>
#include <cmath>

namespace sphv::harness {

namespace {
bool usable(double x, double e) { return std::isfinite(x) && x > 0.0 && std::isfinite(e) && e > 0.0; }
}  // namespace

std::optional<double> pairwise_order(double x0, double e0, double x1, double e1) {
  if (!usable(x0, e0) || !usable(x1, e1) || x0 == x1) return std::nullopt;
  return std::log(e1 / e0) / std::log(x1 / x0);
}

std::vector<std::optional<double>> pairwise_orders(std::span<const double> x,
                                                   std::span<const double> e) {
  std::vector<std::optional<double>> p(std::min(x.size(), e.size()));
  for (std::size_t k = 1; k < p.size(); ++k) p[k] = pairwise_order(x[k - 1], e[k - 1], x[k], e[k]);
  return p;
}

std::optional<OrderFit> fit_order(std::span<const double> x, std::span<const double> e) {
  std::vector<double> lx, le;
  for (std::size_t k = 0; k < std::min(x.size(), e.size()); ++k)
    if (usable(x[k], e[k])) {
      lx.push_back(std::log(x[k]));
      le.push_back(std::log(e[k]));
    }
  const auto n = static_cast<double>(lx.size());
  if (lx.size() < 2) return std::nullopt;
  double mx = 0, me = 0;
  for (std::size_t k = 0; k < lx.size(); ++k) mx += lx[k], me += le[k];
  mx /= n, me /= n;
  double sxx = 0, sxe = 0, see = 0;
  for (std::size_t k = 0; k < lx.size(); ++k) {
    sxx += (lx[k] - mx) * (lx[k] - mx);
    sxe += (lx[k] - mx) * (le[k] - me);
    see += (le[k] - me) * (le[k] - me);
  }
  if (sxx == 0.0) return std::nullopt;
  OrderFit f;
  f.order = sxe / sxx;
  f.constant = std::exp(me - f.order * mx);
  // A perfect power law (see == 0 only for a flat one) has r2 = 1.
  f.r2 = see > 0.0 ? (sxe * sxe) / (sxx * see) : 1.0;
  f.levels = static_cast<int>(lx.size());
  return f;
}

bool in_asymptotic_range(std::span<const std::optional<double>> p) {
  if (p.size() < 3 || !p[p.size() - 1] || !p[p.size() - 2]) return false;
  const double a = *p[p.size() - 1], b = *p[p.size() - 2];
  return std::abs(a - b) <= kAsymptoticOrderSpread * std::max(std::abs(a), 1.0);
}

std::optional<RichardsonEstimate> richardson(double x1, double phi1, double x2, double phi2,
                                             double x3, double phi3) {
  const double r21 = x2 / x1, r32 = x3 / x2;
  const double e21 = phi2 - phi1, e32 = phi3 - phi2;
  if (!(r21 > 1.0 && r32 > 1.0) || e21 == 0.0 || e32 == 0.0) return std::nullopt;
  if (!std::isfinite(e21) || !std::isfinite(e32)) return std::nullopt;
  RichardsonEstimate out;
  const double ratio = e32 / e21;
  const double s = ratio < 0.0 ? -1.0 : 1.0;  // Celik eq. (3c)
  out.oscillatory = s < 0.0;
  // Celik eq. (3a-b): p = |ln|e32/e21| + q(p)| / ln r21,
  // q(p) = ln((r21^p - s) / (r32^p - s)); q = 0 for a constant ratio.
  double p = std::abs(std::log(std::abs(ratio))) / std::log(r21);
  for (out.iterations = 1; out.iterations <= kRichardsonMaxIterations; ++out.iterations) {
    const double q = std::log((std::pow(r21, p) - s) / (std::pow(r32, p) - s));
    const double next = std::abs(std::log(std::abs(ratio)) + q) / std::log(r21);
    if (!std::isfinite(next)) return std::nullopt;
    const bool done = std::abs(next - p) < kRichardsonOrderTolerance;
    p = next;
    if (done) break;
  }
  if (out.iterations > kRichardsonMaxIterations || p == 0.0) return std::nullopt;
  out.order = p;
  const double rp = std::pow(r21, p);
  out.extrapolated = (rp * phi1 - phi2) / (rp - 1.0);  // eq. (4)
  out.rel_error_fine = std::abs(e21 / phi1);            // eq. (5a)
  out.rel_error_extrap = std::abs((out.extrapolated - phi1) / out.extrapolated);  // (5b)
  out.gci_fine = kGciSafetyFactor * out.rel_error_fine / (rp - 1.0);            // (5c)
  return out;
}

}  // namespace sphv::harness
