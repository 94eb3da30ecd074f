# The verification harness, the expression library for manufactured
# solutions, and the `sphv` command line. Sources are globbed per folder so
# that a new case, command or test is one new file.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac)

# Field expressions: parser, fast evaluator, symbolic derivatives (GiNaC).
file(GLOB SPHV_EXPR_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/expr/*.cpp")
add_library(sphv_expr STATIC ${SPHV_EXPR_SOURCES})
target_include_directories(sphv_expr PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(sphv_expr PUBLIC sphv PRIVATE PkgConfig::GINAC sphv_warnings)

# The harness: studies, cases, convergence estimation, baselines, results.
file(GLOB SPHV_HARNESS_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/harness/*.cpp")
# OBJECT, not STATIC: case kinds register themselves from static initialisers
# (harness/case.hpp), which a static archive would drop as unreferenced.
add_library(sphv_harness OBJECT ${SPHV_HARNESS_SOURCES})
target_include_directories(sphv_harness PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(sphv_harness PUBLIC sphv sphv_expr nlohmann_json::nlohmann_json fmt::fmt
  PRIVATE sphv_warnings sphv_git_commit)
target_compile_definitions(sphv_harness PUBLIC
  SPHV_VERSION="${PROJECT_VERSION}"
  SPHV_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  SPHV_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
  SPHV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The command line: main.cpp plus one cmd_*.cpp per subcommand, each
# registering itself (cli/command.hpp).
file(GLOB SPHV_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp")
add_executable(sphv_cli ${SPHV_CLI_SOURCES})
set_target_properties(sphv_cli PROPERTIES OUTPUT_NAME sphv)
target_link_libraries(sphv_cli PRIVATE sphv sphv_expr sphv_harness CLI11::CLI11 sphv_warnings)
install(TARGETS sphv_cli RUNTIME DESTINATION bin)

if(SPHV_BUILD_TESTS)
  add_subdirectory(tests)
endif()

# libFuzzer targets for the particle reader and the expression parser (clang;
# preset `fuzz`, scripts/ci-hardening.sh).
option(SPHV_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
if(SPHV_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
