// Interpolation of odometry/attitude tracks against hand-computed poses.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/pipeline/pose_interpolation.hpp"

namespace skyray {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Quaterniond yaw(double deg) { return Eigen::Quaterniond(Eigen::AngleAxisd(deg * kPi / 180.0, Eigen::Vector3d::UnitZ())); }

std::vector<TimedPose> two_poses() {
  TimedPose a, b;
  a.t_s = 100.0;
  a.q = yaw(0.0);
  a.t_m = Eigen::Vector3d(0, 0, 0);
  b.t_s = 102.0;
  b.q = yaw(90.0);
  b.t_m = Eigen::Vector3d(2, 4, 0);
  return {a, b};
}

TEST(PoseInterpolation, MidpointIsLinearInTranslationAndSlerpInRotation) {
  const auto track = two_poses();
  const InterpolatedPose p = interpolate_pose(Span<const TimedPose>(track.data(), track.size()), 100.5);
  ASSERT_EQ(p.status, Status::kOk);
  EXPECT_NEAR(p.t_m.x(), 0.5, 1e-12);
  EXPECT_NEAR(p.t_m.y(), 1.0, 1e-12);
  // A quarter of the way from 0 to 90 deg about z: 22.5 deg.
  EXPECT_NEAR(p.q.angularDistance(yaw(22.5)), 0.0, 1e-12);
  EXPECT_EQ(p.extrapolated_s, 0.0);
}

TEST(PoseInterpolation, OutsideTheTrackHoldsTheEndAndReportsTheGap) {
  const auto track = two_poses();
  const Span<const TimedPose> s(track.data(), track.size());
  const InterpolatedPose late = interpolate_pose(s, 102.3);
  EXPECT_NEAR(late.extrapolated_s, 0.3, 1e-12);
  EXPECT_NEAR(late.t_m.y(), 4.0, 1e-12);
  EXPECT_NEAR(late.q.angularDistance(yaw(90.0)), 0.0, 1e-12);
  const InterpolatedPose early = interpolate_pose(s, 99.95);
  EXPECT_NEAR(early.extrapolated_s, 0.05, 1e-9);
  EXPECT_NEAR(early.t_m.norm(), 0.0, 1e-12);
}

TEST(PoseInterpolation, HintGivesTheSameAnswerOnMonotoneQueries) {
  std::vector<TimedPose> track;
  for (int k = 0; k < 50; ++k) {
    TimedPose p;
    p.t_s = k * 0.1;
    p.q = yaw(k * 2.0);
    p.t_m = Eigen::Vector3d(k * 0.8, 0, 0);
    track.push_back(p);
  }
  const Span<const TimedPose> s(track.data(), track.size());
  std::size_t hint = 1;
  for (double t = 0.0; t < 4.9; t += 0.037) {
    const InterpolatedPose a = interpolate_pose(s, t, &hint);
    // 8 m/s and 20 deg/s along the whole track.
    EXPECT_NEAR(a.t_m.x(), 8.0 * t, 1e-9);
    EXPECT_NEAR(a.q.angularDistance(yaw(20.0 * t)), 0.0, 1e-9);
  }
}

// A hole inside the track is no extrapolation, but a query in it is as far
// from any measurement: nearest_sample_s says how far (docs/pipeline.md "Faults").
TEST(PoseInterpolation, NearestSampleDistanceSeesGapsInsideTheTrack) {
  const auto track = two_poses();  // samples at 100 s and 102 s
  const Span<const TimedPose> s(track.data(), track.size());
  const InterpolatedPose mid = interpolate_pose(s, 101.0);
  EXPECT_EQ(mid.extrapolated_s, 0.0);
  EXPECT_NEAR(mid.nearest_sample_s, 1.0, 1e-12);
  EXPECT_NEAR(interpolate_pose(s, 101.75).nearest_sample_s, 0.25, 1e-12);
  EXPECT_NEAR(interpolate_pose(s, 100.1).nearest_sample_s, 0.1, 1e-12);
  EXPECT_NEAR(interpolate_pose(s, 99.5).nearest_sample_s, 0.5, 1e-12);   // before: = extrapolated_s
  EXPECT_NEAR(interpolate_pose(s, 103.0).nearest_sample_s, 1.0, 1e-12);  // after
  EXPECT_EQ(interpolate_pose(s, 102.0).nearest_sample_s, 0.0);
}

TEST(PoseInterpolation, EmptyTrackIsNotFound) {
  EXPECT_EQ(interpolate_pose(Span<const TimedPose>(), 1.0).status, Status::kNotFound);
}

TEST(PoseInterpolation, OppositeHemisphereQuaternionsTakeTheShortPath) {
  auto track = two_poses();
  track[1].q = Eigen::Quaterniond(-track[1].q.coeffs());  // same rotation, other sign
  const InterpolatedPose p = interpolate_pose(Span<const TimedPose>(track.data(), track.size()), 101.0);
  EXPECT_NEAR(p.q.angularDistance(yaw(45.0)), 0.0, 1e-12);
}

}  // namespace
}  // namespace skyray
