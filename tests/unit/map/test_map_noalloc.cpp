// Done-when 6: zero heap allocations after init in insert, evict, carve,
// march and sweep, counted by tests/common/alloc_counter.hpp (malloc and
// operator new; through the sanitizer's hook under ASan).
#include <gtest/gtest.h>

#include "tests/common/alloc_counter.hpp"
#include "tests/unit/map/map_fixture.hpp"

namespace skyray::test {
namespace {

TEST(MapNoAlloc, HookCountsAllocations) {
  // The hook itself must see an allocation, or the zero below proves nothing.
  long seen = 0;
  {
    AllocationScope a;
    // volatile: at -O1 and above the compiler may drop an unused new/delete or
    // malloc/free pair, which would fail this check for the wrong reason.
    int* volatile p = new int(3);
    delete p;
    void* volatile q = std::malloc(16);
    std::free(q);
    seen = g_allocations;
  }
  EXPECT_EQ(seen, 2);
}

TEST(MapNoAlloc, InsertEvictCarveMarchSweepDoNotAllocate) {
  MapParams prm;  // skyray mode: carving, unobserved, facing all on
  prm.reflector_rule = ReflectorRule::kSpecular;
  prm.downsample_m = 0.1;
  // The 30 m walls are seen only ~10 m up, so every leg over the opposite wall
  // crosses unobserved space; accept such legs so the sweep has candidates to work on.
  prm.clearance_accepts_unobserved = true;
  MapFixture<4, 70000, (1u << 17), true> fx(prm);
  ASSERT_EQ(fx.status, Status::kOk);
  const Scene scene = street_canyon(7, 8.0, 160.0, 8.0, 30.0);
  BeamPattern bp;
  bp.az_step_deg = 0.4;
  // Frames prepared (and allocated) before arming.
  std::vector<ScanFrame> frames;
  for (int i = 0; i < 8; ++i) frames.push_back(scan(scene, Eigen::Vector3d(0, -20.0 + 2.0 * i, 1.9), deg(90), bp));
  const Eigen::Vector3d antenna(0, -6, 1.9);
  std::uint16_t profile[600];
  ReflectorCandidate cands[64];
  long after_insert = -1, after_march = -1;
  std::uint32_t nlos = 0, found = 0;
  {
    AllocationScope a;
    for (const ScanFrame& f : frames) {
      const InsertReport r = fx.map.insert_frame(f.input());  // evicts from the 5th frame on
      EXPECT_NE(r.status, Status::kInvalidArgument);
    }
    fx.map.evict_oldest();
    fx.map.carve_frame(frames[0].input(), 99, nullptr);
    after_insert = g_allocations;
    RayMarcher m(fx.map);
    for (double az = 0; az < 360; az += 10) {
      for (double el : {10.0, 30.0, 60.0}) {
        const MarchResult r = m.march(antenna, enu_dir(deg(az), deg(el)), Span<std::uint16_t>(profile, 600));
        if (r.outcome != RayOutcome::kLos) ++nlos;
      }
    }
    after_march = g_allocations;
    for (double az = 0; az < 360; az += 45) {
      const ReflectorResult rr = search_reflector(m, fx.map, antenna, Eigen::Matrix3d::Identity(), deg(az), deg(15),
                                                  Span<ReflectorCandidate>(cands, 64));
      if (rr.found) ++found;
    }
  }
  EXPECT_EQ(after_insert, 0);
  EXPECT_EQ(after_march, 0);
  EXPECT_EQ(g_allocations.load(), 0);
  // The work was real: the canyon blocks rays and offers reflectors.
  EXPECT_GT(nlos, 10u);
  EXPECT_GT(found, 0u);
}

}  // namespace
}  // namespace skyray::test
