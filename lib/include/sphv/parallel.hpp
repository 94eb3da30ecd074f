#pragma once
// MPI and PETSc for the whole process (docs/method.md §8).
//
// Create one ParallelSession at the top of main(), before any solver runs,
// and keep it alive until the end of main(). Under `mpirun -n R prog` it
// initialises MPI and PETSc at once; every rank runs the same program, the
// PETSc solvers (solver_names(): petsc-*) solve on all R ranks together, and
// parallel_rank() tells a program which rank it is (only rank 0 should print
// and write files). Started without a launcher, the program is one rank and
// PETSc starts only when a PETSc solver is first used (MPI's start-up takes
// seconds). The session finalises whatever was started.
//
// Without a session the PETSc solvers initialise PETSc themselves on first
// use, on one process, and finalise it at exit: enough for a serial program
// that never calls MPI itself.
//
// sphv built without PETSc: the session does nothing, there is one rank.
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace sphv {

class ParallelSession {
 public:
  /// argc/argv are given to MPI (mpirun's arguments), not to PETSc's options
  /// database: sphv passes PETSc options explicitly (SolverOptions::petsc_options).
  ParallelSession(int& argc, char**& argv);
  ~ParallelSession();
  ParallelSession(const ParallelSession&) = delete;
  ParallelSession& operator=(const ParallelSession&) = delete;
};

/// This process's rank in PETSC_COMM_WORLD (0 without MPI or before a session).
int parallel_rank();
/// The number of ranks (1 without MPI or before a session).
int parallel_size();
/// Every rank's `text`, on rank 0 in rank order (collective: every rank
/// calls it); the other ranks get an empty vector. One rank: {text}.
/// (`mpirun -n R sphv verify` gathers the ranks' rows with it.)
std::vector<std::string> gather_to_rank0(const std::string& text);
/// A ticket counter that every rank shares: next() hands out 0, 1, 2, ...,
/// each number to exactly one rank, in the order the ranks ask. Construction
/// and destruction are collective (every rank, in the same order). It lets
/// ranks take work as they finish it (`mpirun -n R sphv verify` deals a
/// study's geometry groups with it) instead of splitting it up front by an
/// estimate. One rank: a plain counter.
///
/// MPI one-sided (MPI_Fetch_and_op on a window on rank 0). Within one node
/// the counter is shared memory and never waits for rank 0; across nodes an
/// MPI without hardware atomics may answer only when rank 0 next calls MPI,
/// which delays a ticket but cannot lose or repeat one.
class SharedCounter {
 public:
  SharedCounter();
  ~SharedCounter();
  SharedCounter(const SharedCounter&) = delete;
  SharedCounter& operator=(const SharedCounter&) = delete;
  long next();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};
/// A rank's share of an n-row object: rows [first, first + count). The
/// contiguous split PETSc uses (PETSC_DECIDE): the first n % R ranks get one
/// row more. The projection's distributed assembly (projection.hpp) and the
/// petsc-* solvers' matrices and vectors use the same split.
struct RowBlock {
  std::size_t first = 0, count = 0, global = 0;
};
RowBlock parallel_row_block(std::size_t n);
/// Collectives over every rank (each rank calls them, in the same order);
/// one rank: the identity. allgather returns every rank's `mine`
/// concatenated in rank order, on every rank (the sizes may differ).
std::vector<double> allgather(std::span<const double> mine);
std::vector<int> allgather(std::span<const int> mine);
/// Element-wise sum over the ranks, in place; the result is the same bytes
/// on every rank.
void sum_over_ranks(std::span<double> values);
double max_over_ranks(double x);
/// True when sphv was built with PETSc (the petsc-* solvers exist).
bool petsc_available();
/// Why PETSc cannot parse an options string (SolverOptions::petsc_options),
/// or "" when it can. Built without PETSc, any non-empty string is refused.
/// Parsing checks the syntax only: a misspelt option name shows later, as
/// "never used" in the solver's report.
std::string petsc_options_error(const std::string& options);

}  // namespace sphv
