#include "support/allocation_counter.hpp"

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

namespace mpcue::test_support {
long allocations() { return g_allocations.load(std::memory_order_relaxed); }
}  // namespace mpcue::test_support

// Replaceable global allocation functions, counting every allocation.
void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

// Eigen allocates its dynamic matrices with std::malloc, not operator new: a copy of a
// run-time-sized matrix or vector in the tick would escape the count above. glibc's malloc is
// interposed too (counting, then glibc's own), except under AddressSanitizer, whose malloc
// must stay its own.
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MPCUE_TEST_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define MPCUE_TEST_ASAN 1
#endif
#if defined(__GLIBC__) && !defined(MPCUE_TEST_ASAN)
bool mpcue::test_support::counts_malloc() { return true; }
extern "C" {
void* __libc_malloc(std::size_t size);            // NOLINT(bugprone-reserved-identifier)
void* __libc_realloc(void* p, std::size_t size);  // NOLINT(bugprone-reserved-identifier)
void* malloc(std::size_t size) {  // NOLINT(readability-inconsistent-declaration-parameter-name)
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* realloc(void* p, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, size);
}
}
#else
bool mpcue::test_support::counts_malloc() { return false; }
#endif
