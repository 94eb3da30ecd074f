#pragma once
// The shared main() of every sphv benchmark binary (bench_main.cpp).
//
// Each binary defines register_benchmarks(); main() strips sphv's own flags,
// records the build in the JSON "context" (commit, compiler, flags, threads)
// and runs Google Benchmark as usual, so every standard --benchmark_* flag
// works and the output stays readable by compare.py.
//
//   --sphv_smoke       register only the tiniest size of every family
//                      (the ctest `bench-smoke` tests): proves it still runs.
//   --sphv_complexity  register the families of a stage with ->Complexity(),
//                      named "Scaling/..."; their _BigO/_RMS rows go to a
//                      separate JSON file (dashboard importers cannot
//                      read them).
//   --sphv_max_n=N     lift (or lower) every per-family size cap to N, e.g.
//                      to see how far a slow solver gets.
//
// Under `mpirun -n R` every rank runs the selected benchmarks, each once
// (Iterations(1): the ranks must make the same collective calls), and rank 0
// alone reports; the PETSc solvers distribute their rows over the ranks, the
// rest (assembly, non-PETSc solvers) is replicated. The JSON context records
// mpi_ranks. Filter to the petsc families: a serial solver on every rank
// only competes for the cores.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <string>
#include <vector>

namespace sphv::bench {

struct Config {
  bool smoke = false;
  bool complexity = false;
  std::int64_t max_n = 0;  ///< 0: each family's own size cap
};

/// Defined once per benchmark binary.
void register_benchmarks(const Config& cfg);

/// The name prefix of a family: "Scaling/<stage>" in complexity mode, else
/// "<stage>", so a dashboard groups by the first component.
inline std::string family_name(const Config& cfg, const std::string& stage_variant) {
  return cfg.complexity ? "Scaling/" + stage_variant : stage_variant;
}

/// Marks this run as failed (SkipWithError) and makes the binary exit
/// non-zero, so a smoke test catches a wrong result, not only a crash.
void fail(benchmark::State& state, const std::string& why);

/// Applies the shared options of a family: its sizes, UseRealTime (every
/// stage is OpenMP-threaded or calls threaded code), and in complexity mode
/// the O(N) fit.
void configure(benchmark::internal::Benchmark* b, const Config& cfg,
               const std::vector<std::int64_t>& sizes, const std::vector<std::int64_t>& smoke_sizes);

}  // namespace sphv::bench
