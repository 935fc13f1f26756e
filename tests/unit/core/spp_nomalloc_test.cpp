// Proves that the solve loop performs no heap allocation after initialisation:
// this binary replaces malloc/calloc/realloc/free and operator new/delete with
// counting versions that forward to glibc (not built under ASan, whose runtime
// owns those symbols; the ASan build runs every other test).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "core/solver/spp_solver.hpp"
#include "ports/rinex/rinex_nav_reader.hpp"
#include "ports/rinex/rinex_obs_reader.hpp"
#include "tests/common/test_data.hpp"

extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void __libc_free(void*);

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
void note() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" void* malloc(std::size_t n) {
  note();
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t a, std::size_t b) {
  note();
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, std::size_t n) {
  note();
  return __libc_realloc(p, n);
}
extern "C" void free(void* p) { __libc_free(p); }
void* operator new(std::size_t n) {
  note();
  void* p = __libc_malloc(n ? n : 1);
  if (p == nullptr) std::abort();
  return p;
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }

namespace skyray {
namespace {

TEST(SppNoMalloc, SolveLoopAllocatesNothing) {
  ports::ParseError err;
  ports::NavData nav;
  ASSERT_TRUE(ports::read_rinex_nav(test::bundled_data("rtklib-test-rinex/07590920.05n"), &nav, &err));
  nav.finalize();
  ports::RinexObsReader reader;
  ASSERT_TRUE(reader.open(test::bundled_data("rtklib-test-rinex/07590920.05o"), &err));
  std::vector<ObsEpoch> epochs;
  auto ep = std::make_unique<ObsEpoch>();
  while (reader.next(ep.get(), &err)) epochs.push_back(*ep);
  ASSERT_EQ(epochs.size(), 120u);
  const NavView view = nav.view();
  auto sol = std::make_unique<SppSolution>();
  for (WeightingMode w : {WeightingMode::kRtklib, WeightingMode::kGoGps}) {
    SppOptions o;
    o.weighting = w;
    o.fde_max_exclusions = 3;
    SppSolver solver(o);
    int ok = 0;
    g_allocations = 0;
    g_counting = true;
    for (const ObsEpoch& e : epochs) ok += solver.solve(e, view, {}, sol.get()) == Status::kOk ? 1 : 0;
    g_counting = false;
    EXPECT_EQ(g_allocations.load(), 0) << "heap allocations inside SppSolver::solve";
    EXPECT_GT(ok, 100);
  }
  // The counter itself works (guards against a hook that never fires).
  g_allocations = 0;
  g_counting = true;
  auto* probe = new std::vector<int>(100);
  g_counting = false;
  delete probe;
  EXPECT_GT(g_allocations.load(), 0);
}

}  // namespace
}  // namespace skyray
