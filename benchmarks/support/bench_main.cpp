#include <omp.h>

#include <cstring>
#include <string>

#include "bench_main.hpp"
#include "sphv_git_commit.hpp"
#include "sphv/blas.hpp"
#include "sphv/parallel.hpp"

namespace sphv::bench {

namespace {
bool g_failed = false;

/// Ranks other than 0 under mpirun run every benchmark too (the PETSc solvers
/// are collective) but report nothing.
class SilentReporter final : public benchmark::BenchmarkReporter {
 public:
  bool ReportContext(const Context&) override { return true; }
  void ReportRuns(const std::vector<Run>&) override {}
};
}  // namespace

void fail(benchmark::State& state, const std::string& why) {
  g_failed = true;
  state.SkipWithError(why.c_str());
}

void configure(benchmark::internal::Benchmark* b, const Config& cfg,
               const std::vector<std::int64_t>& sizes, const std::vector<std::int64_t>& smoke_sizes) {
  for (auto n : cfg.smoke ? smoke_sizes : sizes) b->Arg(n);
  b->UseRealTime()->Unit(benchmark::kMillisecond);
  // Google Benchmark picks an iteration count from each rank's own timing;
  // ranks that picked different counts would wait for each other's PETSc
  // calls forever. One iteration (plus the untimed first call) on every rank.
  if (parallel_size() > 1) b->Iterations(1);
  if (cfg.complexity) b->Complexity(benchmark::oN);
}

}  // namespace sphv::bench

int main(int argc, char** argv) {
  // Under mpirun (bench_solvers' PETSc families on R ranks) MPI and PETSc
  // start here; alone, nothing happens until a PETSc solver needs it.
  sphv::ParallelSession session(argc, argv);
  const bool reporting = sphv::parallel_rank() == 0;
  sphv::bench::Config cfg;
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    if (!reporting && std::strncmp(argv[i], "--benchmark_out", 15) == 0) {
      continue;  // rank 0 writes the JSON
    } else if (std::strcmp(argv[i], "--sphv_smoke") == 0) {
      cfg.smoke = true;
    } else if (std::strcmp(argv[i], "--sphv_complexity") == 0) {
      cfg.complexity = true;
    } else if (std::strncmp(argv[i], "--sphv_max_n=", 13) == 0) {
      cfg.max_n = std::stoll(argv[i] + 13);
    } else {
      argv[kept++] = argv[i];
    }
  }
  argc = kept;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  // The build that produced the numbers (the runner adds the checkout's
  // commit at run time with --benchmark_context).
  benchmark::AddCustomContext("sphv_build_commit", SPHV_GIT_COMMIT);
  benchmark::AddCustomContext("sphv_compiler", SPHV_BENCH_COMPILER);
  benchmark::AddCustomContext("sphv_cxx_flags", SPHV_BENCH_CXX_FLAGS);
  benchmark::AddCustomContext("sphv_build_type", SPHV_BENCH_BUILD_TYPE);
  benchmark::AddCustomContext("omp_max_threads", std::to_string(omp_get_max_threads()));
  benchmark::AddCustomContext("sphv_blas", sphv::blas_library());
  benchmark::AddCustomContext("sphv_mode", cfg.smoke ? "smoke" : cfg.complexity ? "complexity" : "full");
  benchmark::AddCustomContext("mpi_ranks", std::to_string(sphv::parallel_size()));
  sphv::bench::register_benchmarks(cfg);
  sphv::bench::SilentReporter silent;
  if (reporting) benchmark::RunSpecifiedBenchmarks();
  else benchmark::RunSpecifiedBenchmarks(&silent);
  benchmark::Shutdown();
  return sphv::bench::g_failed ? 1 : 0;
}
