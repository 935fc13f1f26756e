// What the map is fed per LiDAR frame: the returns in the sensor frame, the
// beams without a return (free space up to the maximum range, used only for
// carving), the pose of the sensor in the odometry/map frame at the sweep's
// start and, optionally, each return's firing time and the sensor's motion
// over the sweep, for motion compensation (core/map/sweep_motion.hpp).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/common/span.hpp"
#include "core/map/sweep_motion.hpp"

namespace skyray {

struct LidarPoint {
  float x_m = 0.0f, y_m = 0.0f, z_m = 0.0f;  ///< LiDAR frame L [m]
};

struct LidarFrameInput {
  Span<const LidarPoint> points;          ///< returns, LiDAR frame
  Span<const LidarPoint> no_return_dirs;  ///< beam directions (any length > 0) without a return
  Eigen::Quaterniond q_map_lidar = Eigen::Quaterniond::Identity();  ///< rotation L -> map
  Eigen::Vector3d t_map_lidar_m = Eigen::Vector3d::Zero();          ///< L origin in the map frame [m]
  /// Per return, seconds after the sweep start (the pose above); empty = a
  /// rigid sweep. Non-empty: one per point, else the frame is refused.
  Span<const float> point_time_s;
  SweepMotion motion;  ///< used with point_time_s; must be sweep_motion_plausible()
};

/// A point in the map frame as centimetre offsets from its frame's sensor
/// origin: the insert derives its voxel and in-voxel offsets from these
/// integers (so they do not depend on float rounding of the pose), and
/// SlidingWindowMap::filter_points() hands them to peers.
struct PackedPoint {
  std::int16_t x_cm = 0, y_cm = 0, z_cm = 0;
};

}  // namespace skyray
