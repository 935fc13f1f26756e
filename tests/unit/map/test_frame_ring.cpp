// The window keeps frames as voxel records (FrameRing): the records of a frame
// are its voxels' counts and offset sums, split when 16 bits cannot hold them,
// a frame with more voxels than its slot keeps the first ones (and counts the
// rest), and evicting a frame subtracts exactly what inserting it added.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "core/map/map_storage.hpp"
#include "tests/unit/map/analytic_scene.hpp"

namespace skyray::test {
namespace {

MapParams plain_params() {
  MapParams p;
  p.carving = false;  // counts only: no carve stamps
  p.transient_removal = false;
  p.carve_ego_volume = false;
  return p;
}

std::uint64_t grid_points(const SlidingWindowMap& m) {
  std::uint64_t n = 0;
  for (const VoxelSlot& s : m.grid().slots())
    if (s.key != kEmptyVoxelWord) n += s.count;
  return n;
}

TEST(FrameVoxelSplit, SpreadsCountAndSumsExactlyOverRecordsOf16Bits) {
  const std::int32_t sums[3] = {1750000, 0, 65535};
  const std::uint32_t count = 70000;
  const std::uint32_t n = frame_voxel_records(count, sums);
  EXPECT_EQ(n, 27u);  // ceil(1750000 / 65535): the x sum decides, not the count (2)
  std::vector<FrameVoxel> rec(n);
  frame_voxel_split(VoxelKey{-3, 7, 1}, count, sums, n, rec.data());
  std::uint64_t c = 0, s[3] = {0, 0, 0};
  for (const FrameVoxel& v : rec) {
    EXPECT_EQ(v.dk[0], -3);
    EXPECT_EQ(v.dk[1], 7);
    EXPECT_EQ(v.dk[2], 1);
    c += v.count;
    for (int a = 0; a < 3; ++a) s[a] += v.sum_cm[a];
  }
  EXPECT_EQ(c, count);
  EXPECT_EQ(s[0], 1750000u);
  EXPECT_EQ(s[1], 0u);
  EXPECT_EQ(s[2], 65535u);
  const std::int32_t small[3] = {10, 20, 30};
  EXPECT_EQ(frame_voxel_records(3, small), 1u);
  const std::int32_t negative[3] = {10, -1, 30};
  EXPECT_EQ(frame_voxel_records(3, negative), 0u);  // unstorable: the insert refuses the voxel
}

TEST(FrameRing, ItsTwoRunsAreTheWindowOldestFirstWhereverTheRingWraps) {
  // 5 frame slots, 0..12 frames inserted (the window evicts the oldest when
  // full): run(0) then run(1) must list exactly frame(0) .. frame(size - 1).
  using Storage = StaticMapStorage<5, 16, 64>;
  auto st = std::make_unique<Storage>();
  SlidingWindowMap m;
  ASSERT_EQ(m.init(plain_params(), st->view()), Status::kOk);
  for (int n = 0; n <= 12; ++n) {
    std::vector<const FrameRecord*> runs;
    for (int part = 0; part < 2; ++part)
      for (const FrameRecord& f : m.ring().run(part)) runs.push_back(&f);
    ASSERT_EQ(runs.size(), m.ring().size()) << n;
    for (std::uint32_t i = 0; i < m.ring().size(); ++i) EXPECT_EQ(runs[i], &m.ring().frame(i)) << n << " " << i;
    ASSERT_EQ(m.insert_frame(frame_at({1.0 * n, 0, 1.9}, {{5.0f, 0.0f, 0.0f}}).input()).status, Status::kOk);
  }
  EXPECT_EQ(m.ring().size(), 5u);
  EXPECT_EQ(m.ring().frame(0).origin_m.x(), 8.0);
}

TEST(FrameRing, AVoxelWithMoreThan16BitsOfPointsRoundTripsThroughEvict) {
  // 70 000 points of one frame in one 0.5 m voxel: the count needs two records,
  // the offset sums (about 25 cm each) 27; evict must take all of them out again.
  using Storage = StaticMapStorage<2, 70000, 1024>;
  auto st = std::make_unique<Storage>();
  SlidingWindowMap m;
  ASSERT_EQ(m.init(plain_params(), st->view()), Status::kOk);
  std::vector<LidarPoint> pts;
  for (int i = 0; i < 70000; ++i) {
    const float d = 0.01f * static_cast<float>(i % 40);  // spread over the voxel (10.0-10.39 m)
    pts.push_back({10.0f + d, 0.1f + 0.5f * d, 0.2f + 0.25f * d});
  }
  const InsertReport r = m.insert_frame(frame_at({0, 0, 1.9}, pts).input());
  EXPECT_EQ(r.status, Status::kOk);
  EXPECT_EQ(r.stored_points, 70000u);
  EXPECT_GT(r.stored_voxels, 2u);  // split by the sums
  EXPECT_EQ(m.grid().stats().occupied_voxels, 1u);
  EXPECT_EQ(grid_points(m), 70000u);
  std::uint64_t c = 0;
  for (const FrameVoxel& v : m.ring().frame_voxels(0)) c += v.count;
  EXPECT_EQ(c, 70000u);
  EXPECT_TRUE(m.evict_oldest());
  EXPECT_EQ(m.grid().stats().occupied_voxels, 0u);
  EXPECT_EQ(m.stats().inconsistencies, 0u);
}

TEST(FrameRing, AFrameWithMoreVoxelsThanItsSlotKeepsTheFirstAndCountsTheRest) {
  // Slot of 4 voxel records for frames of up to 100 points.
  using Storage = StaticMapStorage<3, 100, 1024, false, 128, 4>;
  auto st = std::make_unique<Storage>();
  SlidingWindowMap m;
  ASSERT_EQ(m.init(plain_params(), st->view()), Status::kOk);
  // Six voxels 1 m apart; the first holds three points.
  std::vector<LidarPoint> pts = {{10.1f, 0.1f, 0.1f}, {10.2f, 0.2f, 0.1f}, {10.3f, 0.1f, 0.2f}};
  for (int i = 1; i < 6; ++i) pts.push_back({10.1f + static_cast<float>(i), 0.1f, 0.1f});
  const InsertReport r = m.insert_frame(frame_at({0, 0, 1.9}, pts).input());
  EXPECT_EQ(r.status, Status::kCapacityExceeded);
  EXPECT_EQ(r.stored_voxels, 4u);
  EXPECT_EQ(r.stored_points, 6u);  // the first voxel's 3 + three single points
  EXPECT_EQ(r.truncated, 2u);      // the last two voxels' points
  EXPECT_EQ(m.stats().points_truncated, 2u);
  EXPECT_EQ(grid_points(m), 6u);
  EXPECT_EQ(m.ring().frame(0).point_count, 6u);
  // The voxels kept are the first four in input order.
  const FrameRecord& f = m.ring().frame(0);
  for (std::uint32_t i = 0; i < 4; ++i) {
    const VoxelKey k = FrameRing::key_of(f, m.ring().frame_voxels(0)[i]);
    EXPECT_EQ(k.x, 20 + 2 * static_cast<std::int32_t>(i)) << i;
  }
  EXPECT_EQ(m.ring().frame_voxels(0)[0].count, 3u);
  EXPECT_TRUE(m.evict_oldest());
  EXPECT_EQ(grid_points(m), 0u);
  EXPECT_EQ(m.stats().inconsistencies, 0u);
}

TEST(FrameRing, FilterPointsGivesWhatTheInsertKeeps) {
  using Storage = StaticMapStorage<2, 100, 1024>;
  auto st = std::make_unique<Storage>();
  SlidingWindowMap m;
  ASSERT_EQ(m.init(MapParams(), st->view()), Status::kOk);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  ScanFrame f = frame_at({3, -2, 1.9}, {{5, 0, 1}, {nan, 0, 0}, {200, 0, 0}, {0.5f, 0, 0}, {6, 1, -1.8f}, {7, 2, 3}});
  f.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  PackedPoint out[8];
  const std::uint32_t n = m.filter_points(f.input(), Span<PackedPoint>(out, 8));
  // Kept: (5, 0, 1) and (7, 2, 3); NaN, beyond range, inside the ego box, ground: dropped.
  ASSERT_EQ(n, 2u);
  const InsertReport r = m.insert_frame(f.input());
  EXPECT_EQ(r.stored_points, n);
  const Eigen::Matrix3d rot = f.q.toRotationMatrix();
  const Eigen::Vector3d want = rot * Eigen::Vector3d(7, 2, 3);
  EXPECT_LT((SlidingWindowMap::unpack(m.ring().frame(0), out[1]) - (want + f.t)).norm(), 0.01);
  // Truncated at the span's size; an unusable pose gives nothing.
  EXPECT_EQ(m.filter_points(f.input(), Span<PackedPoint>(out, 1)), 1u);
  f.q = Eigen::Quaterniond(2, 0, 0, 0);
  EXPECT_EQ(m.filter_points(f.input(), Span<PackedPoint>(out, 8)), 0u);
}

}  // namespace
}  // namespace skyray::test
