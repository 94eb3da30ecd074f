// Counting replacements of the C allocation functions (see heap_meter.hpp).
// Linked into each benchmark executable as an object file, never into the
// library: it changes the allocator of the whole process.
#include "heap_meter.hpp"

#include <malloc.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

namespace {

std::atomic<std::int64_t> g_in_use{0};
std::atomic<std::int64_t> g_peak{0};

void count_alloc(void* p) {
  if (p == nullptr) return;
  const auto n = static_cast<std::int64_t>(malloc_usable_size(p));
  const std::int64_t now = g_in_use.fetch_add(n, std::memory_order_relaxed) + n;
  std::int64_t peak = g_peak.load(std::memory_order_relaxed);
  while (now > peak && !g_peak.compare_exchange_weak(peak, now, std::memory_order_relaxed)) {
  }
}

void count_free(void* p) {
  if (p == nullptr) return;
  g_in_use.fetch_sub(static_cast<std::int64_t>(malloc_usable_size(p)), std::memory_order_relaxed);
}

void* aligned(std::size_t alignment, std::size_t size) {
  void* p = __libc_memalign(alignment, size);
  count_alloc(p);
  return p;
}

}  // namespace

extern "C" {

void* malloc(std::size_t size) noexcept {
  void* p = __libc_malloc(size);
  count_alloc(p);
  return p;
}

void* calloc(std::size_t n, std::size_t size) noexcept {
  void* p = __libc_calloc(n, size);
  count_alloc(p);
  return p;
}

void* realloc(void* old, std::size_t size) noexcept {
  count_free(old);
  void* p = __libc_realloc(old, size);
  // realloc(old, 0) frees old; a failed realloc leaves old allocated.
  if (p == nullptr && old != nullptr && size != 0) count_alloc(old);
  count_alloc(p);
  return p;
}

void free(void* p) noexcept {
  count_free(p);
  __libc_free(p);
}

void* memalign(std::size_t alignment, std::size_t size) noexcept { return aligned(alignment, size); }

void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  return aligned(alignment, size);
}

int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0) return EINVAL;
  void* p = aligned(alignment, size);
  if (p == nullptr && size != 0) return ENOMEM;
  *out = p;
  return 0;
}

// Obsolete, but replaced too: an uncounted allocation freed through the
// counting free() would make the figures drift.
void* valloc(std::size_t size) noexcept {
  return aligned(static_cast<std::size_t>(sysconf(_SC_PAGESIZE)), size);
}

void* pvalloc(std::size_t size) noexcept {
  const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  return aligned(page, (size + page - 1) / page * page);
}

}  // extern "C"

namespace sphv::bench {

std::int64_t heap_bytes_in_use() { return g_in_use.load(std::memory_order_relaxed); }
std::int64_t heap_peak_bytes() { return g_peak.load(std::memory_order_relaxed); }
void reset_heap_peak() { g_peak.store(heap_bytes_in_use(), std::memory_order_relaxed); }

}  // namespace sphv::bench
