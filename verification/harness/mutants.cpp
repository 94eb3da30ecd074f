#include "harness/mutants.hpp"

namespace sphv::harness {

bool is_known_mutation(std::string_view name) { return name == kMutationDropGradRho; }

template <int D>
std::vector<double> difference_laplacian_without_grad_rho(const Discretization<D>& d,
                                                          std::span<const double> f) {
  std::vector<double> out(d.ps.size());
  for (std::size_t i = 0; i < d.ps.size(); ++i) {
    double s = 0.0;
    for (Index j : d.nl.row(i)) {
      const double r = d.ps.displacement(i, j).norm();
      s += d.ps.mass[j] / d.ps.rho[i] * (f[j] - f[i]) * d.W.lapW(r);
    }
    out[i] = s;
  }
  return out;
}

template std::vector<double> difference_laplacian_without_grad_rho<2>(const Discretization<2>&,
                                                                      std::span<const double>);
template std::vector<double> difference_laplacian_without_grad_rho<3>(const Discretization<3>&,
                                                                      std::span<const double>);

}  // namespace sphv::harness
