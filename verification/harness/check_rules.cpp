// The theory checks: one rule per statement of method.md §3 (the thesis's
// findings) and §6 (the literature), each with its source. A rule selects the
// cases it speaks about by their table columns and judges their error
// sequences; expected values come from mathematics (exactness, linearity,
// scale invariance, lattice sums and Fourier transforms computed from the
// kernel alone in lattice_theory.cpp), never from a previous run.
//
// Tolerances, and why they are what they are:
//  * kRoundoff: an "exact" formula is held to roundoff. Each pair term of a
//    particle sum has size ~|f| V |gradW| ~ |f| / h; a sum of N ~ 10^2 terms
//    carries ~N eps |f| / h; 1e-10 |f| / h is 10^4 times that and still orders
//    of magnitude below the truncation error of every inexact formula here.
//  * kNotExact: "not exact" means at least 10^3 times the roundoff bound.
//  * kIdentityRelTol: two computations of one number that differ only by
//    summation order (lattice sums, scale-invariant patterns): 1e-6 relative,
//    plus the roundoff bound.
#include <cmath>
#include <numbers>
#include <set>

#include <fmt/format.h>

#include "harness/check_rules.hpp"
#include "harness/convergence.hpp"
#include "harness/lattice_theory.hpp"

namespace sphv::harness {
namespace {

constexpr double kRoundoff = 1e-10;
constexpr double kNotExact = 1e3;
constexpr double kIdentityRelTol = 1e-6;
constexpr double kPi = std::numbers::pi;

bool starts_with(const std::string& s, const char* p) { return s.rfind(p, 0) == 0; }
bool one_of(const std::string& s, std::initializer_list<const char*> v) {
  for (const char* x : v)
    if (s == x) return true;
  return false;
}
bool is_constant(const ResultRow& m) { return starts_with(m.field, "constant-"); }
bool jittered(const ResultRow& m) { return m.layout == "jittered"; }
// The built-in field, not a user's expression of the same name.
bool builtin(const ResultRow& m, const char* name, const char* expr2, const char* expr3) {
  return m.field == name && m.field_expr == (m.dim == 2 ? expr2 : expr3);
}
bool is_linear(const ResultRow& m) {
  return builtin(m, "linear", "x + 2*y + 1", "x + 2*y + 3*z + 1");
}
bool is_trig(const ResultRow& m) {
  return builtin(m, "trig", "sin(pi*x)*sin(pi*y)", "sin(pi*x)*sin(pi*y)*sin(pi*z)");
}
double constant_value(const ResultRow& m) { return std::stod(m.field.substr(9)); }
// The basic Laplacian has no value with spiky (formula_undefined): NaN rows, judged by no rule.
bool undefined(const ResultRow& m) {
  const auto k = parse_kernel(m.kernel);
  const auto f = parse_laplacian_formula(m.formula);
  return m.op == "laplacian" && k && f && formula_undefined(*f, *k).has_value();
}
// Kernels that are smooth (at least C^1 with W(h) = W'(h) = 0) at the support
// edge and have W'(0) = 0. The truncated Gaussian jumps at r = h (W(h) =
// sigma e^-9): on a lattice with integer h/dx, whether a neighbour at exactly
// r = h counts is decided by roundoff, so no lattice prediction holds for it;
// spiky has a cusp at r = 0 (W'(0) != 0). Both converge to the smoothed
// operator more slowly under fixed-h refinement, as Quinlan et al. (2006)
// predict for kernels of low smoothness; their numbers are reported, not judged.
bool smooth_kernel(const ResultRow& m) { return m.kernel != "gaussian" && m.kernel != "spiky"; }

// max |f| over the unit box, for the roundoff bound.
double field_scale(const ResultRow& m) {
  if (is_constant(m)) return constant_value(m);
  if (m.field == "linear") return m.dim == 2 ? 4.0 : 7.0;
  if (m.field == "vec-constant") return m.dim == 2 ? std::sqrt(5.0) : std::sqrt(14.0);
  return 10.0;
}
double roundoff_bound(const ResultRow& r) { return kRoundoff * field_scale(r) / r.h; }

std::string sci(double v) { return fmt::format("{:.4e}", v); }

const std::vector<const ResultRow*>& rows_of(const CaseView& v, const char* region,
                                             const char* norm) {
  static const std::vector<const ResultRow*> none;
  auto it = v.series.find(std::string(region) + "/" + norm);
  return it == v.series.end() ? none : it->second;
}

CheckOutcome outcome(int level, bool passed, std::string expected, std::string observed,
                     std::string case_name = "") {
  CheckOutcome o;
  o.level = level;
  o.passed = passed;
  o.expected = std::move(expected);
  o.observed = std::move(observed);
  o.case_name = std::move(case_name);
  return o;
}

// Keeps every failure, or one passing outcome (the last tested) per case.
std::vector<CheckOutcome> summarise(std::vector<CheckOutcome> all) {
  std::vector<CheckOutcome> out;
  for (auto& o : all)
    if (!o.passed) out.push_back(o);
  if (out.empty() && !all.empty()) out.push_back(all.back());
  return out;
}

// ---- exactness -------------------------------------------------------------

std::vector<CheckOutcome> exact_at_every_level(const CaseView& v) {
  std::vector<CheckOutcome> all;
  for (const char* region : {"interior", "all"})
    for (const auto* r : rows_of(v, region, "linf")) {
      const double bound = roundoff_bound(*r);
      all.push_back(outcome(r->level, std::isfinite(r->error) && r->error <= bound,
                            fmt::format("exact: {} linf error <= {} (roundoff)", region, sci(bound)),
                            sci(r->error)));
    }
  return summarise(std::move(all));
}

// ---- cross-formula comparisons (thesis §2.2.1) --------------------------------

// e(A) > e(B) at every level, region and norm where B is not exact.
std::vector<CheckOutcome> ordered(const CaseView& a, const CaseView* b, const CaseView* c,
                                  const std::vector<const char*>& regions, const char* what) {
  std::vector<CheckOutcome> all;
  if (!b) return all;
  for (const char* region : regions)
    for (const char* norm : {"l2", "linf"}) {
      const auto& ra = rows_of(a, region, norm);
      const auto& rb = rows_of(*b, region, norm);
      for (std::size_t k = 0; k < std::min(ra.size(), rb.size()); ++k) {
        if (!(rb[k]->error > kNotExact * roundoff_bound(*rb[k]))) continue;  // exact by symmetry
        bool ok = ra[k]->error > rb[k]->error;
        std::string obs = fmt::format("{} {}: {} vs {}", region, norm, sci(ra[k]->error),
                                      sci(rb[k]->error));
        if (c) {
          const auto& rc = rows_of(*c, region, norm);
          if (k < rc.size()) {
            ok = ok && rb[k]->error > rc[k]->error;
            obs += fmt::format(" vs {}", sci(rc[k]->error));
          }
        }
        all.push_back(outcome(ra[k]->level, ok, what, obs));
      }
    }
  return summarise(std::move(all));
}

// ---- convergence behaviour (method.md §6) ------------------------------------

std::vector<double> errors(const std::vector<const ResultRow*>& rows) {
  std::vector<double> e;
  for (auto* r : rows) e.push_back(r->error);
  return e;
}
std::vector<double> dxs(const std::vector<const ResultRow*>& rows) {
  std::vector<double> e;
  for (auto* r : rows) e.push_back(r->dx);
  return e;
}

std::vector<CheckOutcome> last_order_within(const CaseView& v, double lo, double hi) {
  const auto& rows = rows_of(v, "interior", "l2");
  if (rows.size() < 3) return {};
  const auto p = pairwise_orders(dxs(rows), errors(rows));
  const auto& last = p.back();
  return {outcome(rows.back()->level, last && *last >= lo && *last <= hi,
                  fmt::format("interior l2 pairwise order at the finest level in [{}, {}]", lo, hi),
                  last ? fmt::format("{:.3f} (error {})", *last, sci(rows.back()->error))
                       : std::string("undefined"))};
}

std::vector<CheckOutcome> fitted_order_at_least(const CaseView& v, double lo) {
  const auto& rows = rows_of(v, "interior", "l2");
  const auto f = fit_order(dxs(rows), errors(rows));
  return {outcome(-1, f && f->order >= lo,
                  fmt::format("interior l2 least-squares order in dx >= {}", lo),
                  f ? fmt::format("{:.3f} over {} levels ({} -> {})", f->order, f->levels,
                                  sci(rows.front()->error), sci(rows.back()->error))
                    : std::string("undefined"))};
}

std::vector<CheckOutcome> fitted_order_at_most(const CaseView& v, double hi, const char* why) {
  const auto& rows = rows_of(v, "interior", "l2");
  const auto f = fit_order(dxs(rows), errors(rows));
  return {outcome(-1, f && f->order <= hi,
                  fmt::format("interior l2 least-squares order in dx <= {} ({})", hi, why),
                  f ? fmt::format("{:.3f} over {} levels ({} -> {})", f->order, f->levels,
                                  sci(rows.front()->error), sci(rows.back()->error))
                    : std::string("undefined"))};
}

std::vector<CheckOutcome> grows(const CaseView& v) {
  const auto& rows = rows_of(v, "interior", "l2");
  if (rows.size() < 2) return {};
  const double a = rows.front()->error, b = rows.back()->error;
  return {outcome(rows.back()->level, b > a,
                  "no convergence: interior l2 error at the finest level > at the coarsest",
                  fmt::format("{} -> {}", sci(a), sci(b)))};
}

// Every level equals the prediction (relative kIdentityRelTol + roundoff).
std::vector<CheckOutcome> equals_prediction(const CaseView& v, double predicted,
                                            const std::vector<const char*>& regions,
                                            const std::string& what) {
  std::vector<CheckOutcome> all;
  for (const char* region : regions)
    for (const char* norm : {"l2", "linf"})
      for (const auto* r : rows_of(v, region, norm)) {
        const double tol = kIdentityRelTol * predicted + roundoff_bound(*r);
        all.push_back(outcome(r->level, std::abs(r->error - predicted) <= tol,
                              fmt::format("{} {} error = {} ({})", region, norm, sci(predicted), what),
                              sci(r->error)));
      }
  return summarise(std::move(all));
}

// The error times h^p is the same at every level (scale invariance).
std::vector<CheckOutcome> scale_invariant(const CaseView& v, int p, const char* what) {
  std::vector<CheckOutcome> all;
  const auto& rows = rows_of(v, "all", "linf");
  if (rows.empty()) return all;
  const double ref = rows.front()->error * std::pow(rows.front()->h, p);
  for (const auto* r : rows) {
    const double x = r->error * std::pow(r->h, p);
    all.push_back(outcome(r->level, std::abs(x - ref) <= kIdentityRelTol * std::abs(ref),
                          fmt::format("all linf error x h^{} = {} at every level ({})", p, sci(ref), what),
                          sci(x)));
  }
  return summarise(std::move(all));
}

double ratio_of(const ResultRow& m) { return std::round(m.h_over_dx * 1e6) / 1e6; }
KernelType kernel_of(const ResultRow& m) { return *parse_kernel(m.kernel); }

// Sum over the interior lattice points of a level of g(x)^2, as an rms.
template <class G>
double interior_lattice_rms(const ResultRow& r, G&& g) {
  const long n = std::lround(1.0 / r.dx);
  double s = 0.0;
  long count = 0;
  auto inside = [&](double x) { return x >= r.h && 1.0 - x >= r.h; };
  if (r.dim == 2) {
    for (long i = 0; i < n; ++i)
      for (long j = 0; j < n; ++j) {
        const double x = (i + 0.5) * r.dx, y = (j + 0.5) * r.dx;
        if (!inside(x) || !inside(y)) continue;
        const double v = g(x, y, 0.0);
        s += v * v;
        ++count;
      }
  } else {
    for (long i = 0; i < n; ++i)
      for (long j = 0; j < n; ++j)
        for (long k = 0; k < n; ++k) {
          const double x = (i + 0.5) * r.dx, y = (j + 0.5) * r.dx, z = (k + 0.5) * r.dx;
          if (!inside(x) || !inside(y) || !inside(z)) continue;
          const double v = g(x, y, z);
          s += v * v;
          ++count;
        }
  }
  return count ? std::sqrt(s / static_cast<double>(count)) : 0.0;
}

// Relative tolerance of the fixed-h plateau: at the finest fixed-h level
// (h/dx = 8 in the quick study, 11.2 in the default one) the lattice
// quadrature of the smoothed operator is not yet exact; for the gradient its
// relative error is the lattice floor |m(h/dx) - 1| (lattice-gradient-floor),
// below 1e-2 there. 3 % bounds it with a margin, while a wrong smoothing limit
// (a wrong kernel constant or derivative) moves the plateau by far more.
constexpr double kPlateauRelTol = 0.03;

std::vector<CheckOutcome> fixed_h_plateau(const CaseView& v) {
  const auto& rows = rows_of(v, "interior", "l2");
  if (rows.empty()) return {};
  const ResultRow& r = *rows.back();
  const int d = r.dim;
  const double k = kPi * std::sqrt(static_cast<double>(d));  // |k| of sin(pi x) sin(pi y) [sin(pi z)]
  const KernelType kt = kernel_of(r);
  const double what = d == 2 ? kernel_fourier<2>(kt, r.h, k) : kernel_fourier<3>(kt, r.h, k);
  auto f = [d](double x, double y, double z) {
    return std::sin(kPi * x) * std::sin(kPi * y) * (d == 3 ? std::sin(kPi * z) : 1.0);
  };
  double predicted;
  std::string how;
  if (r.op == "gradient") {
    const double rms = interior_lattice_rms(r, [&](double x, double y, double z) {
      const double sx = std::sin(kPi * x), cx = std::cos(kPi * x), sy = std::sin(kPi * y),
                   cy = std::cos(kPi * y), sz = d == 3 ? std::sin(kPi * z) : 1.0,
                   cz = d == 3 ? std::cos(kPi * z) : 0.0;
      const double gx = kPi * cx * sy * sz, gy = kPi * sx * cy * sz, gz = kPi * sx * sy * cz;
      return std::sqrt(gx * gx + gy * gy + gz * gz);
    });
    predicted = std::abs(1.0 - what) * rms;
    how = fmt::format("|1 - W^(k)| rms|grad f|, W^(k) = {:.6f}", what);
  } else if (r.formula == "brookshaw") {
    const double B = d == 2 ? brookshaw_fourier<2>(kt, r.h, k) : brookshaw_fourier<3>(kt, r.h, k);
    predicted = std::abs(B + k * k) * interior_lattice_rms(r, f);
    how = fmt::format("|B(k) + k^2| rms|f|, B(k) = {:.6f}", B);
  } else {
    predicted = std::abs(1.0 - what) * k * k * interior_lattice_rms(r, f);
    how = fmt::format("|1 - W^(k)| k^2 rms|f|, W^(k) = {:.6f}", what);
  }
  const bool ok = std::abs(r.error - predicted) <= kPlateauRelTol * predicted;
  return {outcome(r.level, ok,
                  fmt::format("finest-level interior l2 error = smoothing error {} +- {}% ({})",
                              sci(predicted), 100 * kPlateauRelTol, how),
                  sci(r.error))};
}

// ---- the rules -----------------------------------------------------------

std::vector<CheckRule> make_rules() {
  std::vector<CheckRule> rules;

  // Thesis (paper §2.2.1, method.md §3).
  rules.push_back(
      {{"dgaf-exact-on-constants",
        "the difference gradient (DGAF) of f = C is exactly zero at every level, layout and path",
        "Lin 2005, paper §2.2.1 (method.md §3): (f_j - f_i) = 0"},
       [](const ResultRow& m) { return m.op == "gradient" && m.formula == "difference" && is_constant(m); },
       [](const CaseView& v, const CaseTable&) { return exact_at_every_level(v); }});

  rules.push_back(
      {{"bgaf-sgaf-not-exact-on-constants",
        "BGAF and SGAF of f = C are not exact on disordered particles or at a free surface "
        "(on a lattice with a band they are exact by symmetry)",
        "Lin 2005, paper §2.2.1 (method.md §3)"},
       [](const ResultRow& m) {
         return m.op == "gradient" && one_of(m.formula, {"basic", "symmetric"}) && is_constant(m) &&
                (jittered(m) || !m.band);
       },
       [](const CaseView& v, const CaseTable&) {
         std::vector<CheckOutcome> all;
         for (const auto* r : rows_of(v, "all", "linf")) {
           const double bound = kNotExact * roundoff_bound(*r);
           all.push_back(outcome(r->level, r->error > bound,
                                 fmt::format("all linf error > {} (not exact)", sci(bound)),
                                 sci(r->error)));
         }
         return summarise(std::move(all));
       }});

  rules.push_back(
      {{"bgaf-sgaf-error-proportional-to-C",
        "the BGAF and SGAF errors on f = C grow with C, exactly in proportion (the formulas are "
        "linear in f)",
        "Lin 2005, paper §2.2.1 (method.md §3); linearity"},
       [](const ResultRow& m) {
         return m.op == "gradient" && one_of(m.formula, {"basic", "symmetric"}) && is_constant(m) &&
                m.field != "constant-1";
       },
       [](const CaseView& v, const CaseTable& t) {
         std::vector<CheckOutcome> all;
         const CaseView* one = t.find(case_with_field(*v.meta, v.meta->formula, "constant-1"));
         if (!one) return all;
         const double C = constant_value(*v.meta);
         for (const char* region : {"interior", "all"})
           for (const char* norm : {"l2", "linf"}) {
             const auto& a = rows_of(v, region, norm);
             const auto& b = rows_of(*one, region, norm);
             for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k) {
               if (!(b[k]->error > kNotExact * roundoff_bound(*b[k]))) continue;
               const double q = a[k]->error / b[k]->error;
               all.push_back(outcome(a[k]->level, std::abs(q - C) <= kIdentityRelTol * C,
                                     fmt::format("{} {} error(C={}) / error(C=1) = {}", region,
                                                 norm, C, C),
                                     fmt::format("{:.9g}", q)));
             }
           }
         return summarise(std::move(all));
       }});

  rules.push_back(
      {{"sgaf-worse-than-bgaf-worse-than-dgaf",
        "error(SGAF) > error(BGAF) > error(DGAF) for f = C, x + 2y + 1 and Ax^2 + By^2 + C, on "
        "disordered particles (both regions) and at a free surface (region all), wherever BGAF "
        "is not exact",
        "Lin 2005, paper §2.2.1 (method.md §3)"},
       [](const ResultRow& m) {
         return m.op == "gradient" && m.formula == "symmetric" &&
                (is_constant(m) || m.field == "linear" || m.field == "quadratic-abc") &&
                (jittered(m) || !m.band);
       },
       [](const CaseView& v, const CaseTable& t) {
         const CaseView* b = t.find(case_with_field(*v.meta, "basic", v.meta->field));
         const CaseView* d = t.find(case_with_field(*v.meta, "difference", v.meta->field));
         const std::vector<const char*> regions =
             jittered(*v.meta) ? std::vector<const char*>{"interior", "all"}
                               : std::vector<const char*>{"all"};
         return ordered(v, b, d, regions, "error(SGAF) > error(BGAF) > error(DGAF)");
       }});

  rules.push_back(
      {{"difference-laplacian-beats-basic-on-quadratic",
        "the thesis's difference Laplacian of x^2 + y^2 is more accurate than BLAF at every "
        "level, layout, region and norm",
        "Lin 2005, paper §2.2.2 (method.md §3)"},
       [](const ResultRow& m) {
         return m.op == "laplacian" && m.formula == "basic" && m.field == "quadratic";
       },
       [](const CaseView& v, const CaseTable& t) {
         std::vector<CheckOutcome> all;
         const CaseView* d = t.find(case_with_field(*v.meta, "difference", "quadratic"));
         if (!d) return all;
         for (const char* region : {"interior", "all"})
           for (const char* norm : {"l2", "linf"}) {
             const auto& a = rows_of(v, region, norm);
             const auto& b = rows_of(*d, region, norm);
             for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k)
               all.push_back(outcome(a[k]->level, b[k]->error < a[k]->error,
                                     fmt::format("{} {}: error(difference) < error(basic)", region, norm),
                                     fmt::format("{} vs {}", sci(b[k]->error), sci(a[k]->error)),
                                     d->meta->case_name + " vs basic"));
           }
         return summarise(std::move(all));
       }});

  // Exactness that follows from the form of a formula.
  rules.push_back(
      {{"corrected-exact-on-linear",
        "the corrected gradient of a linear field is exact at every particle, layout and path, "
        "with or without a band",
        "Bonet & Lok 1999 (method.md §3): L_i makes the gradient of linear fields exact"},
       [](const ResultRow& m) {
         return m.op == "gradient" && m.formula == "corrected" && (is_linear(m) || is_constant(m));
       },
       [](const CaseView& v, const CaseTable&) { return exact_at_every_level(v); }});

  rules.push_back(
      {{"difference-laplacians-exact-on-constants",
        "the difference and Brookshaw Laplacians of f = C are exactly zero",
        "method.md §3: sums of (f_j - f_i) terms, invariant under f -> f + C"},
       [](const ResultRow& m) {
         return m.op == "laplacian" && one_of(m.formula, {"difference", "brookshaw"}) && is_constant(m);
       },
       [](const CaseView& v, const CaseTable&) { return exact_at_every_level(v); }});

  rules.push_back(
      {{"difference-divergence-exact-on-constants",
        "the difference divergence of a constant vector field is exactly zero",
        "method.md §3: a sum of (w_j - w_i) terms"},
       [](const ResultRow& m) {
         return m.op == "divergence" && m.formula == "difference" && m.field == "vec-constant";
       },
       [](const CaseView& v, const CaseTable&) { return exact_at_every_level(v); }});

  rules.push_back(
      {{"difference-laplacian-is-the-thesis-derivation",
        "the difference Laplacian equals (1/rho)[lap(rho f) - f lap rho - 2 grad f . grad rho] "
        "built from SPH estimates and the DGAF gradient, on every particle set (residual = "
        "roundoff)",
        "Lin 2005 (method.md §3): the derivation of the difference Laplacian"},
       [](const ResultRow& m) { return m.op == "laplacian-derivation"; },
       [](const CaseView& v, const CaseTable&) {
         std::vector<CheckOutcome> all;
         for (const auto* r : rows_of(v, "all", "linf")) {
           // Second derivatives: the pair terms are ~|f| / h^2, not |f| / h.
           const double bound = kRoundoff * field_scale(*r) / (r->h * r->h);
           all.push_back(outcome(r->level, std::isfinite(r->error) && r->error <= bound,
                                 fmt::format("all linf residual <= {} (roundoff)", sci(bound)),
                                 sci(r->error)));
         }
         return summarise(std::move(all));
       }});

  // Quinlan, Basa & Lastiwka 2006: fixed dx/h on a lattice.
  rules.push_back(
      {{"corrected-gradient-h2-on-lattices",
        "on a lattice with a band at fixed h/dx the corrected gradient of sin(pi x) sin(pi y) "
        "converges like h^2 (the smoothing error; no lattice floor for a first-order-consistent "
        "operator)",
        "Quinlan, Basa & Lastiwka 2006 (method.md §6); Taylor expansion of W * grad f"},
       [](const ResultRow& m) {
         return m.op == "gradient" && m.formula == "corrected" && is_trig(m) && m.band &&
                m.path == "fixed-ratio" && !jittered(m);
       },
       [](const CaseView& v, const CaseTable&) { return last_order_within(v, 1.8, 2.2); }});

  rules.push_back(
      {{"lattice-gradient-floor",
        "on a square lattice at fixed h/dx the DGAF error of a linear field is the floor set by "
        "dx/h: |m(h/dx) - 1| |grad f| at every level, m the lattice sum of lattice_theory.hpp",
        "Quinlan, Basa & Lastiwka 2006 (method.md §6); lattice sum"},
       [](const ResultRow& m) {
         return m.op == "gradient" && m.formula == "difference" && is_linear(m) &&
                m.layout == "lattice" && m.path == "fixed-ratio" && m.kernel != "gaussian";
       },
       [](const CaseView& v, const CaseTable&) {
         const ResultRow& m = *v.meta;
         const double mm = m.dim == 2 ? lattice_gradient_m<2>(kernel_of(m), ratio_of(m))
                                      : lattice_gradient_m<3>(kernel_of(m), ratio_of(m));
         const double g = m.dim == 2 ? std::sqrt(5.0) : std::sqrt(14.0);
         return equals_prediction(v, std::abs(mm - 1.0) * g, {"interior"},
                                  fmt::format("m = {:.10f}", mm));
       }});

  rules.push_back(
      {{"lattice-laplacian-floor",
        "on a square lattice at fixed h/dx the difference (and, with a band, Brookshaw) "
        "Laplacian error of a quadratic field is the same at every level and equals the lattice "
        "sum prediction: a floor set by dx/h (smoothing error is zero for quadratics)",
        "Quinlan, Basa & Lastiwka 2006 (method.md §6); lattice sum"},
       [](const ResultRow& m) {
         return m.op == "laplacian" &&
                (m.formula == "difference" || (m.formula == "brookshaw" && m.band)) &&
                (builtin(m, "quadratic", "x^2 + y^2", "x^2 + y^2 + z^2") ||
                 builtin(m, "quadratic-abc", "3*x^2 + 2*y^2 + 5", "3*x^2 + 2*y^2 + z^2 + 5")) &&
                m.layout == "lattice" && m.path == "fixed-ratio" && m.kernel != "gaussian";
       },
       [](const CaseView& v, const CaseTable&) {
         const ResultRow& m = *v.meta;
         const double sum_a = m.field == "quadratic" ? m.dim : (m.dim == 2 ? 5.0 : 6.0);
         const bool brook = m.formula == "brookshaw";
         const KernelType k = kernel_of(m);
         const double S = m.dim == 2 ? (brook ? lattice_brookshaw_of_r2<2>(k, ratio_of(m))
                                              : lattice_difference_laplacian_of_r2<2>(k, ratio_of(m)))
                                     : (brook ? lattice_brookshaw_of_r2<3>(k, ratio_of(m))
                                              : lattice_difference_laplacian_of_r2<3>(k, ratio_of(m)));
         // f = sum_d a_d x_d^2 + c: the lattice value is (sum a_d) S / D, the exact one 2 sum a_d.
         const double predicted = std::abs(sum_a * (S / m.dim - 2.0));
         return equals_prediction(v, predicted, {"interior"},
                                  fmt::format("lattice sum S = {:.10f}, exact {}", S, 2 * m.dim));
       }});

  rules.push_back(
      {{"basic-laplacian-diverges-like-h-2",
        "BLAF is not invariant under f -> f + C: on a square lattice at fixed h/dx its error "
        "grows like h^-2 (f_i sum_j V_j lapW_ij, a lattice constant over h^2; the hexagonal "
        "lattice, whose row spacing is rounded to fit the box, is not exactly scale-invariant "
        "and is reported, not judged)",
        "method.md §3; Quinlan, Basa & Lastiwka 2006 (method.md §6)"},
       [](const ResultRow& m) {
         return m.op == "laplacian" && m.formula == "basic" && m.band && m.layout == "lattice" &&
                m.path == "fixed-ratio" && !undefined(m);
       },
       [](const CaseView& v, const CaseTable&) { return last_order_within(v, -2.2, -1.8); }});

  rules.push_back(
      {{"fixed-h-plateau-is-smoothing-error",
        "with h fixed and dx -> 0 on a lattice with a band, the gradient and Brookshaw errors of "
        "sin(pi x) sin(pi y) stop falling at the kernel's smoothing error, predicted by its "
        "Fourier transform (the basic and difference Laplacians approach it too slowly to judge "
        "at h/dx <= 11: their lattice error decays at a rate set by lapW's smoothness at r = h)",
        "Quinlan, Basa & Lastiwka 2006 (method.md §6); Fourier analysis of W * f"},
       [](const ResultRow& m) {
         return (m.op == "gradient" || (m.op == "laplacian" && m.formula == "brookshaw")) &&
                is_trig(m) && m.band && m.layout == "lattice" && m.path == "fixed-h" &&
                smooth_kernel(m);
       },
       [](const CaseView& v, const CaseTable&) { return fixed_h_plateau(v); }});

  // Disorder: Quinlan et al. 2006, Fatehi & Manzari 2011.
  rules.push_back(
      {{"jittered-laplacian-does-not-converge",
        "on jittered particles at fixed h/dx no Laplacian converges: the error at the finest "
        "level exceeds the error at the coarsest",
        "Fatehi & Manzari 2011; Quinlan, Basa & Lastiwka 2006 (method.md §6)"},
       [](const ResultRow& m) {
         return m.op == "laplacian" && jittered(m) && m.path == "fixed-ratio" && !is_constant(m) &&
                !undefined(m);
       },
       [](const CaseView& v, const CaseTable&) { return grows(v); }});

  rules.push_back(
      {{"jittered-uncorrected-gradients-diverge",
        "on jittered particles at fixed h/dx BGAF and SGAF errors grow as h shrinks",
        "Quinlan, Basa & Lastiwka 2006 (method.md §6)"},
       [](const ResultRow& m) {
         return m.op == "gradient" && one_of(m.formula, {"basic", "symmetric"}) && jittered(m) &&
                m.path == "fixed-ratio";
       },
       [](const CaseView& v, const CaseTable&) { return grows(v); }});

  rules.push_back(
      {{"jittered-dgaf-stagnates",
        "on jittered particles at fixed h/dx DGAF does not converge (its discretization error is "
        "scale-invariant: order ~0)",
        "Quinlan, Basa & Lastiwka 2006 (method.md §6)"},
       [](const ResultRow& m) {
         return m.op == "gradient" && m.formula == "difference" && jittered(m) &&
                m.path == "fixed-ratio" && !is_constant(m);
       },
       [](const CaseView& v, const CaseTable&) {
         return fitted_order_at_most(v, 0.5, "0 expected, 1 would be convergence");
       }});

  rules.push_back(
      {{"corrected-gradient-converges-on-disorder",
        "on jittered particles at fixed h/dx the corrected (first-order-consistent) gradient "
        "still converges, at least like h",
        "Quinlan, Basa & Lastiwka 2006; Bonet & Lok 1999 (method.md §6)"},
       [](const ResultRow& m) {
         return m.op == "gradient" && m.formula == "corrected" && jittered(m) &&
                m.path == "fixed-ratio" && !is_constant(m) && !is_linear(m);
       },
       // Expected asymptotic order 1 (the Hessian term is not corrected). The
       // threshold 0.7 leaves room for the coarse, pre-asymptotic levels of the
       // quick study (h = 0.3 at h/dx = 3 and 10 cells: the fit over its five
       // levels gives 0.77 while the default study's nine levels give 0.86
       // overall and 1.0 pairwise at the end); it still separates convergence
       // from DGAF's stagnation (<= 0.5) and the divergence of BGAF/SGAF.
       [](const CaseView& v, const CaseTable&) { return fitted_order_at_least(v, 0.7); }});

  rules.push_back(
      {{"h-sqrt-dx-gradient-converges-on-disorder",
        "convergence needs both h -> 0 and dx/h -> 0: along h ~ sqrt(dx) DGAF and the corrected "
        "gradient converge on jittered particles (order >= 1/2 in dx expected: h^2 = dx and "
        "dx/h = sqrt(dx))",
        "Quinlan, Basa & Lastiwka 2006 (method.md §6)"},
       [](const ResultRow& m) {
         return m.op == "gradient" && one_of(m.formula, {"difference", "corrected"}) &&
                jittered(m) && m.path == "h-sqrt-dx" && !is_constant(m) &&
                !(m.formula == "corrected" && is_linear(m));
       },
       [](const CaseView& v, const CaseTable&) { return fitted_order_at_least(v, 0.4); }});

  // The free surface (no band): scale invariance of the truncated support.
  rules.push_back(
      {{"free-surface-error-does-not-converge",
        "without a band, on a square lattice at fixed h/dx the edge error is scale-invariant: "
        "DGAF of a linear field has the same linf error at every level, the difference and "
        "Brookshaw Laplacians of it grow exactly like 1/h, BGAF/SGAF of f = C like 1/h",
        "method.md §4 (why the band exists); scale invariance of the lattice at the wall"},
       [](const ResultRow& m) {
         if (m.band || m.layout != "lattice" || m.path != "fixed-ratio") return false;
         if (m.op == "gradient" && m.formula == "difference") return is_linear(m);
         if (m.op == "gradient" && one_of(m.formula, {"basic", "symmetric"})) return is_constant(m);
         return m.op == "laplacian" && one_of(m.formula, {"difference", "brookshaw"}) && is_linear(m);
       },
       [](const CaseView& v, const CaseTable&) {
         const bool order0 = v.meta->op == "gradient" && v.meta->formula == "difference";
         return scale_invariant(v, order0 ? 0 : 1, order0 ? "O(1) edge error" : "O(1/h) edge error");
       }});

  return rules;
}

}  // namespace

const std::vector<CheckRule>& check_rules() {
  static const std::vector<CheckRule> rules = make_rules();
  return rules;
}

}  // namespace sphv::harness
