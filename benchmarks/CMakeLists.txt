# Google Benchmark binaries, one per subject (README "Performance").
# Each bench_*.cpp is one binary sharing support/ (main with the JSON
# context, peak-heap meter, shared particle sets); adding a subject is one
# new bench_NAME.cpp (re-run cmake). benchmarks/run.sh runs them all with
# the fixed protocol at 1 and 2 threads and writes
# reports/benchmarks/<binary>-<T>t.json; benchmarks/compare.sh compares two
# such runs.
find_package(benchmark REQUIRED)
find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp REQUIRED)

# The build that produced each number, recorded in every JSON context.
string(TOUPPER "${CMAKE_BUILD_TYPE}" _sphv_bt)
set(SPHV_BENCH_FLAGS "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_sphv_bt}}")
string(STRIP "${SPHV_BENCH_FLAGS}" SPHV_BENCH_FLAGS)

# The shared main and the heap meter. An OBJECT library, not a static one:
# the malloc replacements must be linked into every executable even though
# nothing references them by name.
add_library(sphv_bench_support OBJECT support/bench_main.cpp support/heap_meter.cpp)
target_include_directories(sphv_bench_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}"
  "${NANOFLANN_INCLUDE_DIR}")
target_link_libraries(sphv_bench_support PUBLIC sphv benchmark::benchmark PRIVATE sphv_warnings
  sphv_git_commit)
target_compile_definitions(sphv_bench_support PRIVATE
  SPHV_BENCH_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
  SPHV_BENCH_CXX_FLAGS="${SPHV_BENCH_FLAGS}"
  SPHV_BENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")

file(GLOB SPHV_BENCH_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp")
set(SPHV_BENCH_TARGETS "")
foreach(src IN LISTS SPHV_BENCH_SOURCES)
  get_filename_component(name "${src}" NAME_WE)
  add_executable(${name} "${src}")
  target_link_libraries(${name} PRIVATE sphv_bench_support sphv_warnings)
  list(APPEND SPHV_BENCH_TARGETS ${name})
  if(SPHV_BUILD_TESTS)
    # bench-smoke: every family once at its tiniest size, so the benchmarks
    # cannot rot (a few seconds in all).
    add_test(NAME bench_smoke.${name}
      COMMAND ${name} --sphv_smoke --benchmark_min_time=0.001 --benchmark_repetitions=1)
    set_tests_properties(bench_smoke.${name} PROPERTIES LABELS bench-smoke TIMEOUT 60
      ENVIRONMENT "OMP_NUM_THREADS=2")
  endif()
endforeach()
if(SPHV_BUILD_TESTS AND SPHV_WITH_PETSC)
  # The PETSc families on 2 MPI ranks (support/bench_main.hpp): every rank
  # must make the same collective calls, which a deadlock here would show.
  add_test(NAME bench_smoke.bench_solvers_2_ranks
    COMMAND ${SPHV_MPIEXEC} -n 2 $<TARGET_FILE:bench_solvers> --sphv_smoke
      --benchmark_filter=petsc --benchmark_repetitions=1)
  set_tests_properties(bench_smoke.bench_solvers_2_ranks PROPERTIES LABELS "bench-smoke;mpi"
    TIMEOUT 120 PROCESSORS 2 ENVIRONMENT "${SPHV_MPI_TEST_ENVIRONMENT};OMP_NUM_THREADS=1")
endif()
add_custom_target(sphv_benchmarks DEPENDS ${SPHV_BENCH_TARGETS})
