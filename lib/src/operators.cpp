#include "sphv/operators.hpp"

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace sphv {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

template <class F>
void for_each_particle(std::size_t n, F&& f) {
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) f(i);
}

void check_field_size(std::size_t got, std::size_t n) {
  if (got != n)
    throw std::invalid_argument("field has " + std::to_string(got) + " values for " +
                                std::to_string(n) + " particles");
}
}  // namespace

template <int D>
std::vector<double> summed_density(const ParticleSet<D>& ps, const NeighborList& nl,
                                   const Kernel<D>& W) {
  std::vector<double> rho(ps.size());
  for_each_particle(ps.size(), [&](std::size_t i) {
    double s = 0.0;
    for (Index j : nl.row(i)) s += ps.mass[j] * W.W(ps.displacement(i, j).norm());
    rho[i] = s;
  });
  return rho;
}

template <int D>
void update_density(ParticleSet<D>& ps, const NeighborList& nl, const Kernel<D>& W) {
  const auto rho = summed_density(ps, nl, W);
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (!ps.rho_prescribed[i]) ps.rho[i] = rho[i];
}

template <int D>
std::vector<Vec<D>> density_gradient(const Discretization<D>& d) {
  std::vector<Vec<D>> g(d.ps.size());
  for_each_particle(d.ps.size(), [&](std::size_t i) {
    Vec<D> s = Vec<D>::Zero();
    for (Index j : d.nl.row(i)) s += d.ps.mass[j] * d.W.gradW(d.ps.displacement(i, j));
    g[i] = s;
  });
  return g;
}

template <int D>
std::vector<Vec<D>> gradient(GradientFormula formula, const Discretization<D>& d,
                             std::span<const double> f) {
  const auto& ps = d.ps;
  check_field_size(f.size(), ps.size());
  std::vector<Vec<D>> out(ps.size());
  for_each_particle(ps.size(), [&](std::size_t i) {
    Vec<D> s = Vec<D>::Zero();
    switch (formula) {
      case GradientFormula::Basic:
        for (Index j : d.nl.row(i)) s += d.volume(j) * f[j] * d.W.gradW(ps.displacement(i, j));
        break;
      case GradientFormula::Difference:
        for (Index j : d.nl.row(i))
          s += (f[j] - f[i]) * difference_gradient_weight(d, i, j, ps.displacement(i, j));
        break;
      case GradientFormula::Symmetric: {
        const double a = f[i] / (ps.rho[i] * ps.rho[i]);
        for (Index j : d.nl.row(i))
          s += ps.mass[j] * (a + f[j] / (ps.rho[j] * ps.rho[j])) *
               d.W.gradW(ps.displacement(i, j));
        s *= ps.rho[i];
        break;
      }
      case GradientFormula::Corrected: {
        // L_i = (sum_j V_j gradW_ij (x) (r_j - r_i))^-1 makes the gradient of
        // every linear field exact (Bonet & Lok 1999, method.md §3).
        Mat<D> M = Mat<D>::Zero();
        for (Index j : d.nl.row(i)) {
          const Vec<D> rij = ps.displacement(i, j);
          const Vec<D> g = d.volume(j) * d.W.gradW(rij);
          s += (f[j] - f[i]) * g;
          M -= g * rij.transpose();
        }
        Eigen::FullPivLU<Mat<D>> lu(M);
        s = lu.isInvertible() ? Vec<D>(lu.solve(s)) : Vec<D>::Constant(kNaN);
        break;
      }
    }
    out[i] = s;
  });
  return out;
}

template <int D>
std::vector<double> laplacian(LaplacianFormula formula, const Discretization<D>& d,
                              std::span<const double> f) {
  const auto& ps = d.ps;
  check_field_size(f.size(), ps.size());
  std::vector<double> out(ps.size(), kNaN);
  if (formula_undefined(formula, d.W.type())) return out;
  if (formula == LaplacianFormula::Basic) {
    for_each_particle(ps.size(), [&](std::size_t i) {
      double s = 0.0;
      for (Index j : d.nl.row(i)) s += d.volume(j) * f[j] * d.W.lapW(ps.displacement(i, j).norm());
      out[i] = s;
    });
    return out;
  }
  std::vector<Vec<D>> grad_rho;
  if (formula == LaplacianFormula::Difference) grad_rho = density_gradient(d);
  const Vec<D> zero = Vec<D>::Zero();
  for_each_particle(ps.size(), [&](std::size_t i) {
    const Vec<D>& gr = grad_rho.empty() ? zero : grad_rho[i];
    double s = 0.0;
    for (Index j : d.nl.row(i)) {
      if (j == i) continue;
      s += laplacian_weight(formula, d, i, j, ps.displacement(i, j), gr) * (f[j] - f[i]);
    }
    out[i] = s;
  });
  return out;
}

template <int D>
std::vector<Vec<D>> vector_laplacian(LaplacianFormula formula, const Discretization<D>& d,
                                     std::span<const Vec<D>> w) {
  check_field_size(w.size(), d.ps.size());
  std::vector<Vec<D>> out(w.size());
  std::vector<double> comp(w.size());
  for (int k = 0; k < D; ++k) {
    for (std::size_t i = 0; i < w.size(); ++i) comp[i] = w[i][k];
    const auto lap = laplacian(formula, d, comp);
    for (std::size_t i = 0; i < w.size(); ++i) out[i][k] = lap[i];
  }
  return out;
}

template <int D>
std::vector<double> divergence(DivergenceFormula formula, const Discretization<D>& d,
                               std::span<const Vec<D>> w) {
  const auto& ps = d.ps;
  check_field_size(w.size(), ps.size());
  std::vector<double> out(ps.size());
  for_each_particle(ps.size(), [&](std::size_t i) {
    double s = 0.0;
    if (formula == DivergenceFormula::Basic) {
      for (Index j : d.nl.row(i)) s += d.volume(j) * w[j].dot(d.W.gradW(ps.displacement(i, j)));
    } else {
      for (Index j : d.nl.row(i))
        s += (w[j] - w[i]).dot(difference_gradient_weight(d, i, j, ps.displacement(i, j)));
    }
    out[i] = s;
  });
  return out;
}

#define SPHV_INSTANTIATE(D)                                                                       \
  template std::vector<double> summed_density<D>(const ParticleSet<D>&, const NeighborList&,      \
                                                 const Kernel<D>&);                               \
  template void update_density<D>(ParticleSet<D>&, const NeighborList&, const Kernel<D>&);        \
  template std::vector<Vec<D>> density_gradient<D>(const Discretization<D>&);                     \
  template std::vector<Vec<D>> gradient<D>(GradientFormula, const Discretization<D>&,             \
                                           std::span<const double>);                              \
  template std::vector<double> laplacian<D>(LaplacianFormula, const Discretization<D>&,           \
                                            std::span<const double>);                             \
  template std::vector<Vec<D>> vector_laplacian<D>(LaplacianFormula, const Discretization<D>&,    \
                                                   std::span<const Vec<D>>);                      \
  template std::vector<double> divergence<D>(DivergenceFormula, const Discretization<D>&,         \
                                             std::span<const Vec<D>>);
SPHV_INSTANTIATE(2)
SPHV_INSTANTIATE(3)
#undef SPHV_INSTANTIATE

}  // namespace sphv
