#include "harness/build_info.hpp"

#include <omp.h>

#include <ctime>

#include "sphv/blas.hpp"
#include "sphv_git_commit.hpp"

namespace sphv::harness {

BuildInfo build_info() {
  return {SPHV_VERSION, SPHV_GIT_COMMIT, SPHV_BUILD_TYPE, SPHV_COMPILER, blas_library(), omp_get_max_threads()};
}

nlohmann::json build_info_json() {
  const auto b = build_info();
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return {{"version", b.version}, {"commit", b.commit},     {"build_type", b.build_type},
          {"compiler", b.compiler}, {"threads", b.threads}, {"blas", b.blas}, {"time", stamp}};
}

}  // namespace sphv::harness
