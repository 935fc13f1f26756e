// The fused observed-above marks of core/map/voxel_grid.hpp: add(..., above_free)
// and mark_above_free_occupied() must leave the grid exactly as add() followed by
// mark_above_free() does (the insert and carving paths switched to them to save
// table probes). Checked on random operation sequences against a twin grid that
// uses the plain calls, slot by slot.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "core/map/mark_queue.hpp"
#include "core/map/voxel_grid.hpp"

namespace skyray {
namespace {

struct GridUnderTest {
  std::vector<VoxelSlot> slots = std::vector<VoxelSlot>(1024);
  std::vector<std::uint32_t> bricks = std::vector<std::uint32_t>(kBrickCells);
  std::vector<BrickSlot> brick_slots = std::vector<BrickSlot>(256);
  VoxelGrid grid;
  GridUnderTest() {
    EXPECT_EQ(grid.init(Span<VoxelSlot>(slots.data(), slots.size()),
                        Span<std::uint32_t>(bricks.data(), bricks.size()),
                        Span<BrickSlot>(brick_slots.data(), brick_slots.size()), 32, 0.85),
              Status::kOk);
  }
};

void expect_same_slots(const VoxelGrid& a, const VoxelGrid& b, int step) {
  ASSERT_EQ(a.stats().occupied_voxels, b.stats().occupied_voxels) << "step " << step;
  for (std::size_t i = 0; i < a.slots().size(); ++i) {
    const VoxelSlot& x = a.slots()[i];
    const VoxelSlot& y = b.slots()[i];
    ASSERT_EQ(x.key, y.key) << "step " << step << " slot " << i;
    ASSERT_EQ(x.count, y.count) << "step " << step << " slot " << i;
    ASSERT_EQ(x.hit_seq, y.hit_seq) << "step " << step << " slot " << i;
    ASSERT_EQ(x.above_free_seq, y.above_free_seq) << "step " << step << " slot " << i;
    ASSERT_EQ(x.first_seq, y.first_seq) << "step " << step << " slot " << i;
  }
}

TEST(VoxelGridMarks, NibbleMirrorsTheSaturatedEffectiveCountThroughAddRemoveAndCarve) {
  // add() and remove() skip the brick when the nibble cannot change (saturated
  // and not carved, or carved): random sequences on a few voxels whose counts
  // wander around 15, with carving and re-hits, checked after every step.
  GridUnderTest g;
  std::mt19937 rng(21);
  const VoxelKey keys[4] = {{3, 4, 5}, {4, 4, 5}, {-9, 2, 7}, {3, 4, 6}};
  std::uint32_t count[4] = {0, 0, 0, 0};
  const std::int32_t sum[3] = {0, 0, 0};
  std::uint32_t seq = 1, checked_saturated = 0, checked_carved = 0;
  for (int step = 0; step < 6000; ++step) {
    const int v = static_cast<int>(rng() % 4);
    const auto op = static_cast<std::uint32_t>(rng() % 10), n = static_cast<std::uint32_t>(1 + rng() % 4);
    ++seq;
    if (op < 5) {
      ASSERT_EQ(g.grid.add(keys[v], n, sum, seq, false), Status::kOk);
      count[v] += n;
    } else if (op < 9 && count[v] > 0) {
      const std::uint32_t m = n < count[v] ? n : count[v];
      ASSERT_EQ(g.grid.remove(keys[v], m, sum), Status::kOk);
      count[v] -= m;
    } else if (count[v] > 0) {
      EXPECT_TRUE(g.grid.carve(keys[v], seq));
    }
    // Keep the counts near the saturation point (both sides of 15).
    if (count[v] > 24) {
      ASSERT_EQ(g.grid.remove(keys[v], count[v] - 10, sum), Status::kOk);
      count[v] = 10;
    }
    for (int i = 0; i < 4; ++i) {
      const VoxelSlot* s = g.grid.find(keys[i]);
      ASSERT_EQ(s != nullptr, count[i] > 0) << "step " << step;
      if (s == nullptr) continue;
      ASSERT_EQ(s->count, count[i]);
      const BrickSlot* b = g.grid.find_brick(keys[i]);
      ASSERT_NE(b, nullptr);
      const std::uint32_t eff = VoxelGrid::effective_count(*s);
      ASSERT_EQ(brick_nibble(*b, keys[i]), std::min(eff, kNibbleSaturated)) << "step " << step << " voxel " << i;
      checked_saturated += eff >= kNibbleSaturated ? 1u : 0u;
      checked_carved += s->free_seq != 0 ? 1u : 0u;
    }
  }
  EXPECT_GT(checked_saturated, 1000u);
  EXPECT_GT(checked_carved, 1000u);
}

TEST(VoxelGridMarks, FusedMarksEqualAddThenMarkAboveFree) {
  GridUnderTest fused, plain;
  std::mt19937 rng(11);
  std::uniform_int_distribution<std::int32_t> coord(-12, 12);
  std::uniform_int_distribution<int> op(0, 3);
  const std::int32_t s_cm[3] = {10, 20, 30};
  std::uint32_t seq = 1;
  int marks_on_present = 0, fused_adds = 0;
  for (int step = 0; step < 4000; ++step) {
    if (step % 40 == 39) ++seq;  // a new frame now and then: marks compare seq with the stored one
    const VoxelKey k{coord(rng), coord(rng), coord(rng) / 3};
    switch (op(rng)) {
      case 0: {  // insert with the field-of-view mark, fused vs add + mark
        const Status a = fused.grid.add(k, 2, s_cm, seq, true);
        const Status b = plain.grid.add(k, 2, s_cm, seq);
        ASSERT_EQ(a, b);
        if (b == Status::kOk) plain.grid.mark_above_free(k, seq);
        ++fused_adds;
        break;
      }
      case 1:  // insert without the mark
        ASSERT_EQ(fused.grid.add(k, 1, s_cm, seq, false), plain.grid.add(k, 1, s_cm, seq));
        break;
      case 2:  // a carving beam's mark: the occupied-voxel form only where the voxel is occupied
        if (plain.grid.voxel_occupied(k)) {
          fused.grid.mark_above_free_occupied(k, seq);
          ++marks_on_present;
        } else {
          fused.grid.mark_above_free(k, seq);  // absent: a no-op in both
        }
        plain.grid.mark_above_free(k, seq);
        break;
      default: {  // evict what is there, so voxels come and go
        if (plain.grid.find(k) != nullptr) {
          ASSERT_EQ(plain.grid.remove(k, 1, s_cm), fused.grid.remove(k, 1, s_cm));
        }
        break;
      }
    }
    expect_same_slots(fused.grid, plain.grid, step);
    if (HasFatalFailure()) return;
  }
  EXPECT_GT(marks_on_present, 100);  // the sequence really exercised both forms
  EXPECT_GT(fused_adds, 500);
}

TEST(VoxelGridMarks, FusedAddMarksNewAndExistingVoxelsAndOnlyMovesForward) {
  GridUnderTest g;
  const std::int32_t s_cm[3] = {0, 0, 0};
  const VoxelKey k{3, -4, 5};
  ASSERT_EQ(g.grid.add(k, 1, s_cm, 7, true), Status::kOk);  // new voxel
  ASSERT_NE(g.grid.find(k), nullptr);
  EXPECT_EQ(g.grid.find(k)->above_free_seq, 7u);
  ASSERT_EQ(g.grid.add(k, 1, s_cm, 9, false), Status::kOk);  // hit without the mark keeps the old one
  EXPECT_EQ(g.grid.find(k)->above_free_seq, 7u);
  ASSERT_EQ(g.grid.add(k, 1, s_cm, 12, true), Status::kOk);  // existing voxel, newer frame
  EXPECT_EQ(g.grid.find(k)->above_free_seq, 12u);
  g.grid.mark_above_free_occupied(k, 10);  // older frame: never moves back
  EXPECT_EQ(g.grid.find(k)->above_free_seq, 12u);
  g.grid.mark_above_free_occupied(VoxelKey{50, 50, 50}, 20);  // absent key: nothing created
  EXPECT_EQ(g.grid.find(VoxelKey{50, 50, 50}), nullptr);
  EXPECT_EQ(g.grid.stats().occupied_voxels, 1u);
}

// Carving queues its marks (core/map/mark_queue.hpp): after drain() the grid is
// the one the marks would have made in place, whatever the order the queue
// wrote them in; before it, the newest depth - 1 marks may still be pending.
TEST(VoxelGridMarks, QueuedMarksEqualMarksInPlaceAfterDrain) {
  GridUnderTest queued, direct;
  std::mt19937 rng(23);
  std::uniform_int_distribution<std::int32_t> coord(-12, 12);
  const std::int32_t s_cm[3] = {0, 0, 0};
  for (int i = 0; i < 600; ++i) {
    const VoxelKey k{coord(rng), coord(rng), coord(rng) / 3};
    ASSERT_EQ(queued.grid.add(k, 1, s_cm, 1), direct.grid.add(k, 1, s_cm, 1));
  }
  MarkQueue<4> q;
  EXPECT_TRUE(q.empty());
  int written_late = 0;
  for (std::uint32_t seq = 2; seq < 40; ++seq) {  // one carve_frame() per seq
    for (int m = 0; m < 25; ++m) {
      const VoxelKey k{coord(rng), coord(rng), coord(rng) / 3};
      if (!direct.grid.voxel_occupied(k)) continue;  // carving marks occupied voxels only
      direct.grid.mark_above_free_occupied(k, seq);
      q.push(&queued.grid, pack_voxel_key(k), seq);
      if (queued.grid.find(k)->above_free_seq != seq) ++written_late;
    }
    q.drain(&queued.grid, seq);
    EXPECT_TRUE(q.empty());
    expect_same_slots(queued.grid, direct.grid, static_cast<int>(seq));
    if (HasFatalFailure()) return;
  }
  EXPECT_GT(written_late, 100);  // the queue really deferred writes (not a pass-through)
}

}  // namespace
}  // namespace skyray
