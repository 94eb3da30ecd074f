# Tests of the harness, the expression library and the command line.
# *_test.cpp files are GoogleTest units (label `unit`); *.cmake files in this
# folder add further ctest tests (CLI runs, studies, cross-checks), one concept each.
file(GLOB SPHV_HARNESS_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
if(SPHV_HARNESS_TEST_SOURCES)
  add_executable(sphv_harness_tests ${SPHV_HARNESS_TEST_SOURCES})
  target_link_libraries(sphv_harness_tests PRIVATE sphv sphv_expr sphv_harness
    GTest::gtest GTest::gtest_main sphv_warnings)
  target_compile_definitions(sphv_harness_tests PRIVATE
    SPHV_CLI_PATH="$<TARGET_FILE:sphv_cli>" SPHV_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  gtest_discover_tests(sphv_harness_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endif()
file(GLOB SPHV_TEST_MODULES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cmake")
foreach(m IN LISTS SPHV_TEST_MODULES)
  include("${m}")
endforeach()
