#pragma once
// Deliberately WRONG formulas, used only to prove that the verification
// checks can fail (issue 3: "changing a formula -- say, dropping the grad rho
// term of the difference Laplacian -- makes ctest fail with a message naming
// the case"). They are reachable only through the hidden developer option
// `sphv verify --mutate NAME`, never from a study's formula names, and the
// real formulas stay in lib/include/sphv/formulas.hpp.
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sphv/formulas.hpp"

namespace sphv::harness {

/// Known mutations: "drop-grad-rho" (the difference Laplacian without its
/// -(2/rho_i) gradW_ij . grad rho_i term).
bool is_known_mutation(std::string_view name);
inline constexpr std::string_view kMutationDropGradRho = "drop-grad-rho";

/// The difference Laplacian with the grad rho term dropped:
/// (1/rho_i) sum_j m_j (f_j - f_i) lapW_ij. WRONG on purpose (see above).
template <int D>
std::vector<double> difference_laplacian_without_grad_rho(const Discretization<D>& d,
                                                          std::span<const double> f);

}  // namespace sphv::harness
