// libFuzzer entry point for sphv::fuzz::field_expression (fuzz_targets.hpp): any broken
// property traps, so libFuzzer records the input as a crash.
//   build/fuzz/verification/fuzz/fuzz_field_expression verification/fuzz/corpus/field_expression -max_total_time=60
#include <cstdio>

#include "fuzz/fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string problem = sphv::fuzz::field_expression(data, size);
  if (!problem.empty()) {
    std::fprintf(stderr, "fuzz_field_expression: %s\n", problem.c_str());
    __builtin_trap();
  }
  return 0;
}
