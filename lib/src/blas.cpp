#include "sphv/blas.hpp"

#include <dlfcn.h>
#include <omp.h>

#include <climits>
#include <cstdlib>
#include <mutex>

namespace sphv {

SerialBlasScope::SerialBlasScope() : saved_threads_(omp_get_max_threads()) {
  static std::once_flag once;
  std::call_once(once, [] {
    using SetThreads = void (*)(int);
    // OpenBLAS's OpenMP build also calls omp_set_num_threads here: the
    // destructor restores the caller's count.
    if (void* f = dlsym(RTLD_DEFAULT, "openblas_set_num_threads")) reinterpret_cast<SetThreads>(f)(1);
  });
  omp_set_num_threads(1);
}

SerialBlasScope::~SerialBlasScope() { omp_set_num_threads(saved_threads_); }

std::string blas_library() {
  void* symbol = dlsym(RTLD_DEFAULT, "dgemm_");
  Dl_info info{};
  if (symbol == nullptr || dladdr(symbol, &info) == 0 || info.dli_fname == nullptr) return "";
  char resolved[PATH_MAX];
  return realpath(info.dli_fname, resolved) != nullptr ? std::string(resolved) : std::string(info.dli_fname);
}

}  // namespace sphv
