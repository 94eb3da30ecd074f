# libFuzzer targets (clang only; SPHV_BUILD_FUZZERS=ON, preset `fuzz`). The
# whole build is instrumented by the preset's flags
# (-fsanitize=fuzzer-no-link,address,undefined); only these executables link
# the libFuzzer driver. scripts/ci-hardening.sh runs each for a bounded time
# on its seed corpus (corpus/<target>/).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SPHV_BUILD_FUZZERS needs clang (libFuzzer): configure with "
                      "-DCMAKE_CXX_COMPILER=/usr/bin/clang++ or `cmake --preset fuzz`")
endif()
foreach(target IN ITEMS particle_csv field_expression)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE sphv sphv_expr sphv_warnings)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
