#pragma once
// The BLAS under SuiteSparse and PETSc. Debian picks it at run time
// (update-alternatives libblas.so.3): the reference BLAS, or OpenBLAS when
// installed, which scripts/install-deps.sh does. Their level-3 kernels round
// differently, so results are byte-identical for one BLAS and differ between
// BLAS libraries by round-off (README, "Performance").
#include <string>

namespace sphv {

/// While it lives, the BLAS runs on one thread. The solvers that call the
/// BLAS (spqr, cholmod, the petsc-* ones: Solver::calls_blas) factorise and
/// solve inside one; sphv's parallelism is its own OpenMP loops and MPI ranks.
/// Why: OpenBLAS's threaded level-3 routines round differently at different
/// thread counts (without this, spqr's and cholmod's q differed between 1 and
/// 2 threads: SolverThreads.*), and on these matrices' small fronts its
/// threads were slower (a 3D SPQR case: 1.5 s on 2 threads, 1.1 s on one).
/// How: OpenBLAS's OpenMP build (Debian's libopenblas0-openmp) takes its
/// thread count from omp_get_max_threads() at every call, so the scope sets
/// that to 1 and restores it on exit; OpenBLAS's pthreads build is set to one
/// thread with openblas_set_num_threads, once. Not thread-safe: open it from
/// the thread that runs the solver, outside any parallel region.
class SerialBlasScope {
 public:
  SerialBlasScope();
  ~SerialBlasScope();
  SerialBlasScope(const SerialBlasScope&) = delete;
  SerialBlasScope& operator=(const SerialBlasScope&) = delete;

 private:
  int saved_threads_;
};

/// The file of the BLAS this process runs (the library providing dgemm_,
/// symbolic links resolved), or "" when none is loaded. Every result file
/// records it (build.blas, docs/formats.md §0).
std::string blas_library();

}  // namespace sphv
