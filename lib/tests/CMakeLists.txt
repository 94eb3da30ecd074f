# Unit tests of the core library (label `unit`). One binary; each test file
# covers one concept. gtest_discover_tests makes every TEST a ctest test.
file(GLOB SPHV_UNIT_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
add_executable(sphv_unit_tests ${SPHV_UNIT_TEST_SOURCES})
target_link_libraries(sphv_unit_tests PRIVATE sphv GTest::gtest GTest::gtest_main sphv_warnings)
gtest_discover_tests(sphv_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
include("${CMAKE_CURRENT_SOURCE_DIR}/consumer.cmake")
