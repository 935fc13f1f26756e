// RecentKeyFilter (core/map/recent_key_filter.hpp): the carving beams skip a
// column-top mark when the filter says the same carve_frame() call already made
// it, so the filter must never say "seen" for a key that was not set since the
// last clear(). Forgetting (a slot taken by another key) is allowed: it only
// costs the probe the filter would have saved.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <set>

#include "core/map/recent_key_filter.hpp"
#include "core/map/voxel_key.hpp"

namespace skyray {
namespace {

TEST(RecentKeyFilter, RemembersASetKeyAndForgetsOnClear) {
  RecentKeyFilter<12> f;
  const std::uint64_t w = pack_voxel_key(VoxelKey{3, -7, 11});
  EXPECT_FALSE(f.test_and_set(w));
  EXPECT_TRUE(f.test_and_set(w));
  EXPECT_TRUE(f.test_and_set(w));
  f.clear();
  EXPECT_FALSE(f.test_and_set(w));
}

TEST(RecentKeyFilter, NeverClaimsAKeyThatWasNotSet) {
  // A 16-slot filter over a few thousand neighbouring voxel keys: collisions
  // all the time, so every "seen" answer is checked against the keys set since
  // the last clear, and a key that lost its slot must be answered "not seen".
  RecentKeyFilter<4> f;
  std::set<std::uint64_t> set_since_clear;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> coord(-20, 20);
  std::uniform_int_distribution<int> op(0, 199);
  int seen = 0, forgotten = 0;
  for (int i = 0; i < 20000; ++i) {
    if (op(rng) == 0) {
      f.clear();
      set_since_clear.clear();
      continue;
    }
    const std::uint64_t w = pack_voxel_key(VoxelKey{coord(rng), coord(rng), coord(rng) / 8});
    const bool was_set = set_since_clear.count(w) != 0;
    const bool said_seen = f.test_and_set(w);
    ASSERT_TRUE(!said_seen || was_set) << "claimed a key never set, step " << i;
    seen += said_seen ? 1 : 0;
    forgotten += (was_set && !said_seen) ? 1 : 0;
    set_since_clear.insert(w);
    ASSERT_TRUE(f.test_and_set(w)) << "a key just set must be remembered, step " << i;
  }
  // Both branches were exercised: repeats found and keys forgotten.
  EXPECT_GT(seen, 0);
  EXPECT_GT(forgotten, 0);
}

TEST(RecentKeyFilter, SpreadsNeighbouringColumnsOverTheSlots) {
  // The carving marks come in runs of neighbouring (x, y) columns; a hash that
  // piled them onto a few slots would forget most of them. 3000 distinct keys
  // of a 60 x 50 patch into 4096 slots: a uniform hash keeps one per used slot,
  // 4096 (1 - e^(-3000/4096)) / 3000 = 71 % of them (a single Fibonacci
  // multiply of the packed word kept 47 %).
  RecentKeyFilter<12> f;
  for (int x = 0; x < 60; ++x)
    for (int y = 0; y < 50; ++y) f.test_and_set(pack_voxel_key(VoxelKey{x, y, 4}));
  int remembered = 0;
  for (int x = 0; x < 60; ++x)
    for (int y = 0; y < 50; ++y) remembered += f.contains(pack_voxel_key(VoxelKey{x, y, 4})) ? 1 : 0;
  EXPECT_GT(remembered, 3000 * 65 / 100);
}

}  // namespace
}  // namespace skyray
