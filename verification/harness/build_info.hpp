#pragma once
// What produced a result file: version, commit, build type, compiler,
// threads, the BLAS, time. Every output of the harness records it (style.md, MFEM).
#include <nlohmann/json.hpp>
#include <string>

namespace sphv::harness {

struct BuildInfo {
  std::string version, commit, build_type, compiler;
  std::string blas;  ///< sphv::blas_library(): results differ by round-off between BLAS libraries
  int threads = 1;
};

BuildInfo build_info();
/// The build info plus an ISO-8601 UTC time stamp, as JSON.
nlohmann::json build_info_json();

}  // namespace sphv::harness
