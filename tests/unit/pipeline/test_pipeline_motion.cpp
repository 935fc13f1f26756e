// NlosPipeline::insert_frame with firing times: the sweep's motion comes from
// the odometry track (over the sweep, or at the track's end over the span just
// before it) and the map stores the returns where the world has them.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "core/map/map_storage.hpp"
#include "core/map/voxel_key.hpp"
#include "core/pipeline/nlos_pipeline.hpp"
#include "core/pipeline/sweep_motion_track.hpp"

namespace skyray {
namespace {

using Storage = StaticMapStorage<2, 4096, 1u << 14>;
constexpr double kT0 = 1000.0;         // sweep start [s]
constexpr double kOmega = 0.8;         // yaw rate [rad/s]
constexpr double kSpeed = 5.0;         // along the start's x [m/s]

/// Pose of L at time t: turning about z, driving along the map's x (the
/// constant motion SweepMotion describes, in the frame at kT0).
TimedPose pose_at(double t) {
  TimedPose p;
  p.t_s = t;
  p.q = Eigen::Quaterniond(Eigen::AngleAxisd(kOmega * (t - kT0), Eigen::Vector3d::UnitZ()));
  p.t_m = Eigen::Vector3d(kSpeed * (t - kT0), 0.0, 1.9);
  return p;
}

class PipelineMotion : public ::testing::Test {
 protected:
  /// A pole 60 m to the left measured late in the sweep by the moving sensor.
  void SetUp() override {
    for (int i = 0; i < 40; ++i) {
      const Eigen::Vector3d w(0.25, 60.25, 2.25 + 0.5 * (i % 10));
      const double dt = 0.06 + 0.001 * i;
      const TimedPose p = pose_at(kT0 + dt);
      const Eigen::Vector3d l = p.q.toRotationMatrix().transpose() * (w - p.t_m);
      world_.push_back(w);
      points_.push_back({static_cast<float>(l.x()), static_cast<float>(l.y()), static_cast<float>(l.z())});
      times_.push_back(static_cast<float>(dt));
    }
  }
  InsertReport insert(const std::vector<double>& track_times, Span<const float> times, PipelineParams params = {}) {
    track_.clear();
    for (const double t : track_times) track_.push_back(pose_at(t));
    PipelineSensors sensors;
    sensors.odometry = Span<const TimedPose>(track_.data(), track_.size());
    sensors.attitude = Span<const TimedPose>(track_.data(), track_.size());
    EXPECT_EQ(pipeline_->init(params, storage_->view(), sensors), Status::kOk);
    return pipeline_->insert_frame(kT0, Span<const LidarPoint>(points_.data(), points_.size()), nullptr, times);
  }
  Span<const float> times() const { return Span<const float>(times_.data(), times_.size()); }
  /// Pole voxels the map holds (of 10).
  int pole_voxels() const {
    const double inv = 1.0 / pipeline_->map().params().voxel_size_m;
    int n = 0;
    for (int i = 0; i < 10; ++i) {
      const Eigen::Vector3d& w = world_[static_cast<std::size_t>(i)];
      n += pipeline_->map().grid().voxel_occupied(
          VoxelKey{voxel_index(w.x(), inv), voxel_index(w.y(), inv), voxel_index(w.z(), inv)});
    }
    return n;
  }

  std::vector<Eigen::Vector3d> world_;
  std::vector<LidarPoint> points_;
  std::vector<float> times_;
  std::vector<TimedPose> track_;
  std::unique_ptr<Storage> storage_ = std::make_unique<Storage>();
  std::unique_ptr<NlosPipeline> pipeline_ = std::make_unique<NlosPipeline>();
};

TEST_F(PipelineMotion, OdometryOverTheSweepDeskewsIt) {
  const InsertReport r = insert({kT0 - 0.1, kT0, kT0 + 0.1, kT0 + 0.2}, times());
  ASSERT_EQ(r.status, Status::kOk);
  EXPECT_TRUE(r.motion_compensated);
  EXPECT_EQ(pole_voxels(), 10);
  EXPECT_EQ(pipeline_->map().grid().stats().occupied_voxels, 10u);
}

TEST_F(PipelineMotion, AtTheTracksEndTheMotionJustBeforeIsUsed) {
  // Online, the pose at the sweep's end is not known yet.
  const InsertReport r = insert({kT0 - 0.2, kT0 - 0.1, kT0}, times());
  ASSERT_EQ(r.status, Status::kOk);
  EXPECT_TRUE(r.motion_compensated);
  EXPECT_EQ(pole_voxels(), 10);
}

TEST_F(PipelineMotion, WithoutTimesOrSwitchedOffTheSweepIsRigidAndSmeared) {
  InsertReport r = insert({kT0, kT0 + 0.1}, Span<const float>());
  EXPECT_FALSE(r.motion_compensated);
  EXPECT_EQ(pole_voxels(), 0);  // 0.8 rad/s x 0.06-0.1 s at 60 m: metres beside the pole
  PipelineParams p;
  p.map.motion_compensation = false;
  r = insert({kT0, kT0 + 0.1}, times(), p);
  EXPECT_FALSE(r.motion_compensated);
  EXPECT_EQ(pole_voxels(), 0);
}

TEST_F(PipelineMotion, ATrackOfOnePoseGivesNoMotionAndARigidSweep) {
  const InsertReport r = insert({kT0}, times());
  EXPECT_EQ(r.status, Status::kOk);
  EXPECT_FALSE(r.motion_compensated);
}

TEST_F(PipelineMotion, TimesNotOnePerPointRefuseTheFrame) {
  const InsertReport r = insert({kT0, kT0 + 0.1}, Span<const float>(times_.data(), times_.size() - 1));
  EXPECT_EQ(r.status, Status::kInvalidArgument);
  EXPECT_EQ(pipeline_->map().ring().size(), 0u);
}

// The motion itself, both ways of getting it. Over [t, t + 0.1] in L at t:
// yaw rate kOmega and the map-x velocity kSpeed turned into L at t.
class SweepMotionFromTrack : public ::testing::Test {
 protected:
  SweepMotion motion(const std::vector<double>& track_times, double t_s, bool* ok) {
    std::vector<TimedPose> track;
    for (const double t : track_times) track.push_back(pose_at(t));
    const Span<const TimedPose> tr(track.data(), track.size());
    const InterpolatedPose start = interpolate_pose(tr, t_s);
    SweepMotion m;
    *ok = sweep_motion_from_track(tr, start, t_s, 0.1, 0, &m);
    return m;
  }
  static void expect_true_motion(const SweepMotion& m, double t_s) {
    const double yaw = kOmega * (t_s - kT0);
    EXPECT_NEAR((m.omega_rad_s - Eigen::Vector3d(0, 0, kOmega)).norm(), 0.0, 1e-9);
    EXPECT_NEAR((m.velocity_m_s - Eigen::Vector3d(kSpeed * std::cos(yaw), -kSpeed * std::sin(yaw), 0)).norm(), 0.0, 1e-9);
  }
};

TEST_F(SweepMotionFromTrack, InsideTheTrackItIsTheRelativePoseOverTheSweep) {
  bool ok = false;
  const double t = kT0 + 0.3;
  const SweepMotion m = motion({kT0, kT0 + 0.1, kT0 + 0.2, kT0 + 0.3, kT0 + 0.4, kT0 + 0.5}, t, &ok);
  ASSERT_TRUE(ok);
  expect_true_motion(m, t);
}

TEST_F(SweepMotionFromTrack, AtTheTracksEndThePreviousSpanIsTurnedIntoTheStartFrame) {
  // The velocity over [t - 0.1, t] is expressed in L at t - 0.1: 0.08 rad of yaw
  // (0.4 m/s of a 5 m/s velocity) away from L at t unless it is turned.
  bool ok = false;
  const double t = kT0 + 0.3;
  const SweepMotion m = motion({kT0, kT0 + 0.1, kT0 + 0.2, kT0 + 0.3}, t, &ok);
  ASSERT_TRUE(ok);
  expect_true_motion(m, t);
}

TEST_F(SweepMotionFromTrack, NoNeighbouringPoseOrAGlitchGivesNoMotion) {
  bool ok = true;
  motion({kT0}, kT0, &ok);
  EXPECT_FALSE(ok);
  // A 30 m jump between two poses 0.1 s apart: 300 m/s is no road vehicle.
  std::vector<TimedPose> track{pose_at(kT0), pose_at(kT0 + 0.1)};
  track[1].t_m.x() += 30.0;
  const Span<const TimedPose> tr(track.data(), track.size());
  SweepMotion m;
  EXPECT_FALSE(sweep_motion_from_track(tr, interpolate_pose(tr, kT0), kT0, 0.1, 0, &m));
}

}  // namespace
}  // namespace skyray
