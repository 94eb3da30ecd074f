# The core library: kernels, particles, layouts, neighbour search, operators,
# projection and solvers. Sources are globbed so that adding a formula, kernel
# or solver is one new file (README "Extending sphv").
file(GLOB SPHV_LIB_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
# The parallel backend: lib/src/petsc/ (the petsc-* solvers, MPI) or, built
# without PETSc, lib/src/no_petsc/ (one rank, no petsc-* solvers).
if(SPHV_WITH_PETSC)
  file(GLOB SPHV_BACKEND_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/petsc/*.cpp")
else()
  file(GLOB SPHV_BACKEND_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/no_petsc/*.cpp")
endif()
add_library(sphv ${SPHV_LIB_SOURCES} ${SPHV_BACKEND_SOURCES})
add_library(sphv::sphv ALIAS sphv)
target_include_directories(sphv PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(sphv
  PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE SuiteSparse::cholmod SuiteSparse::spqr $<BUILD_INTERFACE:sphv_warnings>)
if(SPHV_WITH_PETSC)
  target_link_libraries(sphv PRIVATE PkgConfig::PETSC MPI::MPI_CXX)
endif()
target_compile_features(sphv PUBLIC cxx_std_20)
set_target_properties(sphv PROPERTIES POSITION_INDEPENDENT_CODE ON)
# operators.cpp instantiates every formula with every kernel shape, so it is
# a large unit, and GCC lets inlining grow a large unit by 40 % only
# (--param inline-unit-growth). Past that budget the per-pair calls of the
# loops (the pair's constructor, gradW, a formula's combine) stay out of
# line, and which ones depends on everything else in the unit: with the rows
# taken in pairs (formulas/evaluate.hpp) the 2D corrected divergence went
# 40 -> 59 ms without its code changing. Lifting the budget keeps every
# loop's code independent of its neighbours' (README, "the eleventh pass").
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties("${CMAKE_CURRENT_SOURCE_DIR}/src/operators.cpp"
    PROPERTIES COMPILE_OPTIONS "--param=inline-unit-growth=1000")
endif()

# --- install and export: find_package(sphv) gives sphv::sphv ---------------
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS sphv EXPORT sphvTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/sphv DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT sphvTargets NAMESPACE sphv:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sphv)
install(FILES "${PROJECT_SOURCE_DIR}/cmake/FindSuiteSparseSPH.cmake"
  "${PROJECT_SOURCE_DIR}/cmake/SphvPETSc.cmake"
  "${PROJECT_SOURCE_DIR}/cmake/SphvVerification.cmake"
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sphv)
configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/sphvConfig.cmake.in"
  "${CMAKE_CURRENT_BINARY_DIR}/sphvConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sphv)
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/sphvConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/sphvConfig.cmake"
  "${CMAKE_CURRENT_BINARY_DIR}/sphvConfigVersion.cmake"
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sphv)

if(SPHV_BUILD_TESTS)
  add_subdirectory(tests)
endif()
