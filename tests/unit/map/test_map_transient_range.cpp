// Beyond-paper (a), the transient-return pass at its range limit: a voxel hit
// by one frame only is retired when its centre lies within
// transient_max_range_m of that frame's sensor, and kept when it lies beyond,
// whatever the distance of the points inside it. The pass drops far points
// before voxelising them (core/map/sliding_window_map.cpp), which is exact only
// if it keeps every point of a voxel whose centre is in range: here a point
// 30.3 m away sits in a voxel whose centre is 29.9 m away.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/unit/map/map_fixture.hpp"

namespace skyray {
namespace {

using test::MapFixture;
using test::ScanFrame;

ScanFrame frame_at_origin(const std::vector<Eigen::Vector3d>& pts) {
  ScanFrame f;
  for (const auto& p : pts)
    f.points.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
  return f;
}

TEST(MapTransientRange, RetiresByVoxelCentreNotByPointDistance) {
  MapParams p;
  p.voxel_size_m = 0.5;
  p.carving = false;  // only the transient rule may clear a voxel here
  p.transient_removal = true;
  p.transient_max_range_m = 30.0;
  p.transient_delay_frames = 3;
  MapFixture<8, 64, 1024> fx(p);
  ASSERT_EQ(fx.status, Status::kOk);

  // Voxel (34, 34, 34): centre (17.25, 17.25, 17.25), 29.88 m from the sensor;
  // its point at (17.49, 17.49, 17.49) is 30.29 m away.
  const Eigen::Vector3d in_range(17.49, 17.49, 17.49);
  // Voxel (35, 35, 35): centre 30.74 m away, point 30.76 m away.
  const Eigen::Vector3d beyond(17.76, 17.76, 17.76);
  // Voxel (60, 0, 0): centre 30.25 m away, its point only 30.20 m: kept by the centre test.
  const Eigen::Vector3d centre_beyond(30.2, 0.1, 0.1);
  ASSERT_GT(in_range.norm(), 30.0);
  ASSERT_LT(std::sqrt(3.0) * 17.25, 30.0);
  ASSERT_GT(std::sqrt(3.0) * 17.75, 30.0);
  // A wall every frame sees, so the later frames are not empty.
  const Eigen::Vector3d wall(-8.0, 3.0, 1.0);

  const VoxelKey k_in{34, 34, 34}, k_beyond{35, 35, 35}, k_centre_beyond{60, 0, 0};
  fx.insert(frame_at_origin({in_range, beyond, centre_beyond, wall}));
  for (int i = 0; i < 2; ++i) fx.insert(frame_at_origin({wall}));
  // Frames 2 and 3 did not hit either voxel, but the pass looks 3 frames back: not yet.
  EXPECT_GT(fx.map.grid().effective_count(k_in), 0u);
  EXPECT_GT(fx.map.grid().effective_count(k_beyond), 0u);

  const InsertReport rep = fx.insert(frame_at_origin({wall}));
  EXPECT_EQ(fx.map.grid().effective_count(k_in), 0u) << "centre within range: retired";
  EXPECT_GT(fx.map.grid().effective_count(k_beyond), 0u) << "centre beyond range: kept";
  EXPECT_GT(fx.map.grid().effective_count(k_centre_beyond), 0u) << "centre beyond range, point within: kept";
  EXPECT_EQ(rep.retired_transient, 1u);
  // The wall was hit by every frame: a long presence, never transient.
  EXPECT_GT(fx.map.grid().effective_count(VoxelKey{-16, 6, 2}), 0u);
}

}  // namespace
}  // namespace skyray
