// Done-when 7: bad input has defined, documented behaviour (docs/map.md "Bad input").
#include <gtest/gtest.h>

#include <string>

#include <cmath>
#include <limits>

#include "tests/unit/map/map_fixture.hpp"

namespace skyray::test {
namespace {

using Fx = MapFixture<3, 100, 1024>;
constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

TEST(MapBadInput, NonFiniteAndOutOfRangePointsAreDroppedAndCounted) {
  Fx fx;
  const auto rep = fx.insert(frame_at({0, 0, 1.9}, {{kNan, 1, 1}, {5, kInf, 1}, {5, 1, -kInf}, {200, 0, 0},
                                                    {0.1f, 0.1f, 0.1f}, {5, 5, 1}}));
  EXPECT_EQ(rep.status, Status::kOk);
  EXPECT_EQ(rep.nonfinite, 3u);
  EXPECT_EQ(rep.out_of_range, 2u);  // 200 m > 120 m, 0.17 m < 0.5 m
  EXPECT_EQ(rep.stored_points, 1u);
  EXPECT_EQ(fx.map.grid().stats().occupied_voxels, 1u);
}

TEST(MapBadInput, EgoBoxAndGroundAreDropped) {
  Fx fx;
  const auto rep = fx.insert(frame_at({0, 0, 1.9}, {{1.0f, 0.5f, -0.5f}, {8, 0, -1.85f}, {8, 0, -1.0f}}));
  EXPECT_EQ(rep.ego, 1u);
  EXPECT_EQ(rep.ground, 1u);  // 5 cm above the road plane, inside the 25 cm band
  EXPECT_EQ(rep.stored_points, 1u);
}

TEST(MapBadInput, EmptyFrameTakesAWindowSlot) {
  Fx fx;
  for (int i = 0; i < 3; ++i) fx.insert(frame_at({0, 0, 1.9}, {{5, 5, 1}}));
  EXPECT_EQ(fx.map.grid().stats().occupied_voxels, 1u);
  // Three empty frames push the three real ones out: the window is time, not points.
  for (int i = 0; i < 3; ++i) {
    const auto rep = fx.insert(frame_at({0, 0, 1.9}, {}));
    EXPECT_EQ(rep.status, Status::kOk);
    EXPECT_EQ(rep.stored_points, 0u);
    EXPECT_EQ(rep.evicted_frames, 1u);
  }
  EXPECT_EQ(fx.map.ring().size(), 3u);
  EXPECT_EQ(fx.map.grid().stats().occupied_voxels, 0u);
  RayMarcher m(fx.map);
  EXPECT_EQ(m.march({0, 0, 1.9}, {1, 0, 0}).outcome, RayOutcome::kLos);
}

TEST(MapBadInput, OversizedFrameIsTruncatedCountedReported) {
  Fx fx;
  std::vector<LidarPoint> pts;
  for (int i = 0; i < 250; ++i) pts.push_back({10.0f + 0.01f * static_cast<float>(i), 0.0f, 1.0f});
  const auto rep = fx.insert(frame_at({0, 0, 1.9}, pts));
  EXPECT_EQ(rep.status, Status::kCapacityExceeded);  // inserted, but not whole
  EXPECT_EQ(rep.stored_points, 100u);
  EXPECT_EQ(rep.truncated, 150u);
  EXPECT_EQ(fx.map.ring().size(), 1u);
  EXPECT_EQ(fx.map.stats().points_truncated, 150u);
  std::uint64_t total = 0;
  for (const VoxelSlot& s : fx.map.grid().slots())
    if (s.key != kEmptyVoxelWord) total += s.count;
  EXPECT_EQ(total, 100u);
}

TEST(MapBadInput, QuaternionNormPolicy) {
  Fx fx;
  ScanFrame f = frame_at({0, 0, 1.9}, {{5, 0, 1}});
  f.q = Eigen::Quaterniond(1.005, 0, 0, 0);  // 0.5 % off: renormalised
  EXPECT_EQ(fx.insert(f).status, Status::kOk);
  f.q = Eigen::Quaterniond(1.1, 0, 0, 0);  // 10 % off: rejected, nothing changes
  auto rep = fx.insert(f);
  EXPECT_EQ(rep.status, Status::kInvalidArgument);
  EXPECT_EQ(rep.seq, 0u);
  f.q = Eigen::Quaterniond(0, 0, 0, 0);
  EXPECT_EQ(fx.insert(f).status, Status::kInvalidArgument);
  f.q = Eigen::Quaterniond(std::nan(""), 0, 0, 0);
  EXPECT_EQ(fx.insert(f).status, Status::kInvalidArgument);
  EXPECT_EQ(fx.map.ring().size(), 1u);
  EXPECT_EQ(fx.map.stats().frames_rejected, 3u);
  // The renormalised rotation was applied as a unit rotation: the point sits at (5, 0, 2.9)...
  PackedPoint pp;
  f.q = Eigen::Quaterniond(1.005, 0, 0, 0);
  ASSERT_EQ(fx.map.filter_points(f.input(), Span<PackedPoint>(&pp, 1)), 1u);
  const FrameRecord& rec = fx.map.ring().frame(0);
  EXPECT_LT((SlidingWindowMap::unpack(rec, pp) - Eigen::Vector3d(5, 0, 2.9)).norm(), 0.011);
  // ... and the window's one voxel is that point's.
  ASSERT_EQ(fx.map.ring().frame_voxels(0).size(), 1u);
  const VoxelKey k = FrameRing::key_of(rec, fx.map.ring().frame_voxels(0)[0]);
  EXPECT_EQ(k, (VoxelKey{10, 0, 5}));
  EXPECT_EQ(fx.map.ring().frame_voxels(0)[0].count, 1u);
}

TEST(MapBadInput, PoseFarFromWindowResetsIt) {
  Fx fx;
  fx.insert(frame_at({0, 0, 1.9}, {{5, 0, 1}}));
  fx.insert(frame_at({1, 0, 1.9}, {{5, 0, 1}}));
  const auto rep = fx.insert(frame_at({500, 0, 1.9}, {{5, 0, 1}}));  // > 50 m jump
  EXPECT_TRUE(rep.window_reset);
  EXPECT_EQ(rep.evicted_frames, 2u);
  EXPECT_EQ(fx.map.ring().size(), 1u);
  EXPECT_EQ(fx.map.grid().stats().occupied_voxels, 1u);
  EXPECT_EQ(fx.map.stats().window_resets, 1u);
  // Non-finite or unpackable translations are rejected outright.
  EXPECT_EQ(fx.insert(frame_at({std::nan(""), 0, 0}, {{5, 0, 1}})).status, Status::kInvalidArgument);
  EXPECT_EQ(fx.insert(frame_at({1e9, 0, 0}, {{5, 0, 1}})).status, Status::kInvalidArgument);
  EXPECT_EQ(fx.map.ring().size(), 1u);
}

TEST(MapBadInput, MarchAndSweepRejectBadRays) {
  Fx fx;
  fx.insert(frame_at({0, 0, 1.9}, {{5, 0, 1}}));
  RayMarcher m(fx.map);
  const double nan = std::nan("");
  EXPECT_EQ(m.march({nan, 0, 0}, {1, 0, 0}).status, Status::kInvalidArgument);
  EXPECT_EQ(m.march({0, 0, 0}, {nan, 0, 0}).status, Status::kInvalidArgument);
  EXPECT_EQ(m.march({0, 0, 0}, {0, 0, 0}).status, Status::kInvalidArgument);
  EXPECT_EQ(m.march({0, 0, 0}, {2, 0, 0}).status, Status::kInvalidArgument);
  EXPECT_EQ(m.march({0, 0, 0}, {1.0005, 0, 0}).status, Status::kOk);  // renormalised
  EXPECT_EQ(search_reflector(m, fx.map, {0, 0, 0}, Eigen::Matrix3d::Identity(), nan, 0.3).status,
            Status::kInvalidArgument);
  EXPECT_EQ(search_reflector(m, fx.map, {0, 0, 0}, Eigen::Matrix3d::Identity(), 0.0, 2.0).status,
            Status::kInvalidArgument);
  // Brick torus aliasing (period 512 m at 0.5 m voxels) never creates hits:
  // a wall at x = 5 blocks at x = 5 only, not at x = 517.
  for (int i = 0; i < 20; ++i) fx.insert(frame_at({0, 0, 1.9}, {{5, 0, 1}, {5, 0.1f, 1}, {5, -0.1f, 1}, {5, 0, 1.1f}}));
  EXPECT_EQ(m.march({0, 0, 2.9}, {1, 0, 0}).outcome, RayOutcome::kNlos);
  EXPECT_EQ(m.march({512, 0, 2.9}, {1, 0, 0}).outcome, RayOutcome::kLos);
}

TEST(MapBadInput, InitRejectsBadCapacitiesAndParams) {
  auto st = std::make_unique<StaticMapStorage<2, 10, 64>>();
  SlidingWindowMap map;
  MapParams p;
  p.voxel_size_m = 0.0;
  EXPECT_EQ(map.init(p, st->view()), Status::kInvalidArgument);
  p = MapParams();
  p.max_range_m = 400.0;  // would overflow the 16-bit centimetre storage
  EXPECT_EQ(map.init(p, st->view()), Status::kInvalidArgument);
  p = MapParams();
  MapStorageView v = st->view();
  v.slots = Span<VoxelSlot>(v.slots.data(), 63);  // not a power of two
  EXPECT_EQ(map.init(p, v), Status::kInvalidArgument);
  p.downsample_m = 0.1;  // no downsample scratch in this storage
  EXPECT_EQ(map.init(p, st->view()), Status::kInvalidArgument);
  p.downsample_m = 0.0;
  EXPECT_EQ(map.init(p, st->view()), Status::kOk);
  p.fov_top_margin_voxels = std::nan("");  // would switch the field-of-view rule off unnoticed
  EXPECT_EQ(map.init(p, st->view()), Status::kInvalidArgument);
  p = MapParams();
  p.unobserved_min_distance_m = -1.0;
  EXPECT_EQ(map.init(p, st->view()), Status::kInvalidArgument);
  p.unobserved_min_distance_m = std::nan("");
  EXPECT_EQ(map.init(p, st->view()), Status::kInvalidArgument);
  p = MapParams();
  p.grounded_column_foot_m = std::nan("");  // would make every column "floating" unnoticed
  EXPECT_EQ(map.init(p, st->view()), Status::kInvalidArgument);
  p.grounded_column_foot_m = 2.0;
  p.grounded_column_max_gap_voxels = 1000;
  EXPECT_EQ(map.init(p, st->view()), Status::kInvalidArgument);
}

TEST(MapBadInput, RejectedParamsNameTheirField) {
  MapParams p;
  EXPECT_EQ(map_params_problem(p), nullptr);
  p.voxel_size_m = std::nan("");
  ASSERT_NE(map_params_problem(p), nullptr);
  EXPECT_NE(std::string(map_params_problem(p)).find("map.voxel_size_m"), std::string::npos);
  p = MapParams();
  p.fov_top_margin_voxels = -1.0;
  ASSERT_NE(map_params_problem(p), nullptr);
  EXPECT_NE(std::string(map_params_problem(p)).find("map.fov_top_margin_voxels"), std::string::npos);
  p = MapParams();
  p.max_load = 1.5;
  ASSERT_NE(map_params_problem(p), nullptr);
  EXPECT_NE(std::string(map_params_problem(p)).find("map.max_load"), std::string::npos);
}

}  // namespace
}  // namespace skyray::test
