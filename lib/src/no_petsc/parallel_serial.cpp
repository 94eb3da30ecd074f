// sphv built without PETSc (SPHV_WITH_PETSC=OFF): one process, no petsc-*
// solvers. CMake compiles this folder instead of lib/src/petsc/.
#include <stdexcept>

#include "../solver_impl.hpp"
#include "sphv/parallel.hpp"

namespace sphv {

ParallelSession::ParallelSession(int&, char**&) {}
ParallelSession::~ParallelSession() = default;
int parallel_rank() { return 0; }
int parallel_size() { return 1; }
std::vector<std::string> gather_to_rank0(const std::string& text) { return {text}; }
struct SharedCounter::Impl {
  long value = 0;
};
SharedCounter::SharedCounter() : impl_(std::make_unique<Impl>()) {}
SharedCounter::~SharedCounter() = default;
long SharedCounter::next() { return impl_->value++; }
RowBlock parallel_row_block(std::size_t n) { return {0, n, n}; }
std::vector<double> allgather(std::span<const double> mine) { return {mine.begin(), mine.end()}; }
std::vector<int> allgather(std::span<const int> mine) { return {mine.begin(), mine.end()}; }
void sum_over_ranks(std::span<double>) {}
double max_over_ranks(double x) { return x; }
bool petsc_available() { return false; }
std::string petsc_options_error(const std::string& options) {
  return options.empty() ? std::string() : "sphv was built without PETSc (SPHV_WITH_PETSC=OFF)";
}

std::span<const detail::SolverEntry> detail::petsc_solver_entries() { return {}; }
double detail::distributed_relative_asymmetry(const SparseMatrixR&, Eigen::Index) {
  throw std::logic_error("distributed rows without MPI (sphv was built without PETSc)");
}

}  // namespace sphv
