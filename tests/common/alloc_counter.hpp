// Allocation counter for "no heap after init" tests. Include in exactly ONE
// translation unit of a test binary. It counts every heap allocation while an
// AllocationScope is alive:
//  - normal builds: malloc/calloc/realloc/free and every operator new/delete
//    are replaced by versions that count and forward to glibc's __libc_*;
//  - ASan builds: the sanitizer owns the allocator (replacing malloc would
//    bypass its instrumentation), so the count comes through its malloc hook,
//    which sees operator new too.
// Tests first check that the counter sees a known allocation, so a zero proves something.
#pragma once

// Replacing operator new/delete with malloc/free is the point of this file;
// GCC's heuristic flags the replaced pair as "mismatched" once inlined.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

#include <atomic>
#include <cstdlib>
#include <new>

#if !defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
#error "alloc_counter.hpp needs glibc (__libc_malloc) or ASan (its malloc hook)"
#endif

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

// Both builds count malloc as well as operator new (hal_sensors checks this).
#define SKYRAY_COUNTS_MALLOC 1

#if defined(__SANITIZE_ADDRESS__)
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace skyray::test {
inline void sanitizer_malloc_hook(const volatile void*, std::size_t) { note_allocation(); }
inline void sanitizer_free_hook(const volatile void*) {}
inline const int g_sanitizer_hooks_installed =
    __sanitizer_install_malloc_and_free_hooks(sanitizer_malloc_hook, sanitizer_free_hook);
}  // namespace skyray::test
#else
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void __libc_free(void*);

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
extern "C" void free(void* p) { __libc_free(p); }

void* operator new(std::size_t n) {
  skyray::test::note_allocation();
  if (void* p = __libc_malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  skyray::test::note_allocation();
  return __libc_malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
#endif
