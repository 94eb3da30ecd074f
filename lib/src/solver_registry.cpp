// The registry of solvers by name (solvers.hpp): the Eigen/SuiteSparse
// solvers here, the PETSc ones from petsc_solver_entries().
#include <stdexcept>
#include <string>

#include "solver_impl.hpp"

namespace sphv {

namespace {

const detail::SolverEntry kCoreSolvers[] = {
    {"auto",
     "Picks a solver from the matrix (docs/method.md §8): a direct solver when N is small, "
     "AMG (PETSc) when no diagonal is zero and each outweighs its row's off-diagonals of the "
     "same sign (M-matrix rows, the mirrored boundary's), a direct solver otherwise; falls back "
     "to the direct solver if AMG has not converged in 200 iterations. The report says which and why.",
     false, detail::make_auto},
    {"cgnr",
     "CG on the normal equations A^T A q = A^T b (CGLS form, unpreconditioned): the thesis's "
     "choice. Least squares; default cap 50 N iterations. Its stopping rule bounds the backward "
     "error, NOT the error of q: on the thesis's case (Brookshaw rows) it stops at the default "
     "1e-12 and reports success while q differs from the least-squares q by percents (2.6% in "
     "the max norm; how much moves with rounding in A: 20% before sphv 0.2 changed A's last "
     "bits); a smaller --tol (1e-14, 1e-15) brings q close. sphv project's direct_check reports "
     "the error.",
     false, detail::make_cgnr},
    {"gauss-seidel",
     "Gauss-Seidel sweeps on A q = b' (b projected onto range(A)). Converges on M-matrix rows "
     "(Brookshaw, no Neumann rows); the thesis's rows are not diagonally dominant and its Neumann "
     "rows have zero diagonals: refused or diverges, reported as a status. Default 5000 sweeps.",
     false, detail::make_gauss_seidel},
    {"gauss-seidel-normal",
     "Gauss-Seidel on the normal equations A^T A q = A^T b, column by column without forming "
     "A^T A (converges for any A, at the rate of cond(A)^2: small sets only). Default 5000 "
     "sweeps.",
     false, detail::make_gauss_seidel_normal},
    {"cholmod",
     "CHOLMOD supernodal Cholesky of A^T A with one unknown pinned to zero (the constant null "
     "space), plus iterative refinement. Least squares; the reference direct solution.",
     true, detail::make_cholmod},
    {"spqr",
     "SuiteSparseQR rank-revealing least squares on A (rank N-1, basic solution), plus "
     "iterative refinement. Accuracy of cond(A), not cond(A)^2; memory-hungry.",
     true, detail::make_spqr},
    {"bicgstab",
     "BiCGSTAB with an ILUT preconditioner on A q = b' (Eigen). Default cap 10 N iterations.",
     false, detail::make_bicgstab},
    {"gmres",
     "Restarted GMRES(30) with an ILUT preconditioner on A q = b' (Eigen unsupported). "
     "Default cap 10 N iterations.",
     false, detail::make_gmres},
    {"cg",
     "CG on -A q = -b' where A is symmetric (Brookshaw rows without Neumann rows and with one "
     "volume m/rho on coupled pairs); refuses any other matrix.",
     false, detail::make_cg},
};

template <class F>
void for_each_entry(F&& f) {
  for (const auto& e : detail::core_solver_entries()) f(e);
  for (const auto& e : detail::petsc_solver_entries()) f(e);
}

const detail::SolverEntry* find(std::string_view name) {
  const detail::SolverEntry* found = nullptr;
  for_each_entry([&](const detail::SolverEntry& e) {
    if (e.name == name) found = &e;
  });
  return found;
}

}  // namespace

std::span<const detail::SolverEntry> detail::core_solver_entries() { return kCoreSolvers; }

std::vector<std::string_view> solver_names() {
  std::vector<std::string_view> n;
  for_each_entry([&](const detail::SolverEntry& e) { n.push_back(e.name); });
  return n;
}

std::string_view solver_description(std::string_view name) {
  const auto* e = find(name);
  return e ? e->description : std::string_view{};
}

bool is_direct_solver(std::string_view name) {
  const auto* e = find(name);
  return e != nullptr && e->direct;
}

std::unique_ptr<Solver> make_solver(std::string_view name, const SolverOptions& opt) {
  if (const auto* e = find(name)) {
    auto s = e->make();
    s->configure(opt);
    return s;
  }
  std::string known;
  for_each_entry([&](const detail::SolverEntry& e) {
    known += (known.empty() ? "" : ", ") + std::string(e.name);
  });
  throw std::invalid_argument("unknown solver '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace sphv
