// Allocation counter for "no heap after init" tests. Include in exactly ONE
// translation unit of a test binary: it replaces operator new/delete (all forms)
// and, outside ASan builds, malloc/calloc/realloc with counting versions that
// forward to glibc. Under ASan only operator new is counted (ASan owns malloc).
#pragma once

// Replacing operator new/delete with malloc/free is the point of this file;
// GCC's heuristic flags the replaced pair as "mismatched" once inlined.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

#include <atomic>
#include <cstdlib>
#include <new>

namespace skyray::test {
inline std::atomic<bool> g_alloc_counting{false};
inline std::atomic<long> g_allocations{0};
inline void note_allocation() {
  if (g_alloc_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
/// Counts allocations between construction and count().
class AllocationScope {
 public:
  AllocationScope() {
    g_allocations = 0;
    g_alloc_counting = true;
  }
  ~AllocationScope() { g_alloc_counting = false; }
  long count() const { return g_allocations.load(); }
};
}  // namespace skyray::test

void* operator new(std::size_t n) {
  skyray::test::note_allocation();
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  skyray::test::note_allocation();
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

#if !defined(__SANITIZE_ADDRESS__) && defined(__GLIBC__)
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void* malloc(std::size_t n) {
  skyray::test::note_allocation();
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t a, std::size_t b) {
  skyray::test::note_allocation();
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, std::size_t n) {
  skyray::test::note_allocation();
  return __libc_realloc(p, n);
}
#define SKYRAY_COUNTS_MALLOC 1
#endif
