cmake_minimum_required(VERSION 3.25)
project(sphv VERSION 0.2.0 DESCRIPTION "SPH verification suite" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

option(SPHV_BUILD_TESTS "Build the unit tests and the ctest suite" ON)
option(SPHV_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)
option(SPHV_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(SPHV_WITH_PETSC "Build the PETSc solvers (hypre AMG, GAMG, MUMPS, LSQR) and MPI runs" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(SuiteSparseSPH REQUIRED)
if(SPHV_WITH_PETSC)
  # PETSc 3.18 (Debian: libpetsc-real3.18-dev, MPI-only, OpenMPI). Its
  # pkg-config file gives PETSc's flags but not MPI's, hence MPI::MPI_C.
  include(SphvPETSc)
  # The environment of every test run under mpirun: OpenMPI may run as root (CI
  # containers) and must not pin ranks to cores that concurrent tests share;
  # under the sanitizers, LeakSanitizer unwinds whole stacks so that the
  # suppression of OpenMPI's progress threads (verification/fuzz/lsan.supp)
  # can match (a few small tests: the slow unwinder costs little there).
  set(SPHV_MPI_TEST_ENVIRONMENT
    "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_hwloc_base_binding_policy=none;LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/verification/fuzz/lsan.supp:fast_unwind_on_malloc=0")
endif()

# Warnings for sphv's own targets only (not for consumers of the package).
add_library(sphv_warnings INTERFACE)
target_compile_options(sphv_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${SPHV_WARNINGS_AS_ERRORS}>:-Werror>)

# The commit and build that produced a result are recorded in every output
# file. The commit is read at every build, not at configure time, into
# generated/sphv_git_commit.hpp (SPHV_GIT_COMMIT); a target that records it
# links sphv_git_commit.
set(SPHV_GIT_COMMIT_HEADER "${PROJECT_BINARY_DIR}/generated/sphv_git_commit.hpp")
set(_sphv_write_commit "${CMAKE_COMMAND}" "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "-DOUT=${SPHV_GIT_COMMIT_HEADER}" -P "${PROJECT_SOURCE_DIR}/cmake/write_git_commit.cmake")
execute_process(COMMAND ${_sphv_write_commit})
add_custom_target(sphv_git_commit_header
  COMMAND ${_sphv_write_commit}
  BYPRODUCTS "${SPHV_GIT_COMMIT_HEADER}"
  COMMENT "" VERBATIM)
add_library(sphv_git_commit INTERFACE)
target_include_directories(sphv_git_commit INTERFACE "${PROJECT_BINARY_DIR}/generated")
add_dependencies(sphv_git_commit sphv_git_commit_header)

if(SPHV_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

add_subdirectory(lib)
add_subdirectory(verification)
if(SPHV_BUILD_BENCHMARKS AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/CMakeLists.txt")
  add_subdirectory(benchmarks)
endif()
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/reports/CMakeLists.txt")
  add_subdirectory(reports)
endif()
