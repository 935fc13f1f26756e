// What the map is fed per LiDAR frame: the returns in the sensor frame, the
// beams without a return (free space up to the maximum range, used only for
// carving), and the pose of the sensor in the odometry/map frame.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/common/span.hpp"

namespace skyray {

struct LidarPoint {
  float x_m = 0.0f, y_m = 0.0f, z_m = 0.0f;  ///< LiDAR frame L [m]
};

struct LidarFrameInput {
  Span<const LidarPoint> points;          ///< returns, LiDAR frame
  Span<const LidarPoint> no_return_dirs;  ///< beam directions (any length > 0) without a return
  Eigen::Quaterniond q_map_lidar = Eigen::Quaterniond::Identity();  ///< rotation L -> map
  Eigen::Vector3d t_map_lidar_m = Eigen::Vector3d::Zero();          ///< L origin in the map frame [m]
};

/// A point in the map frame as centimetre offsets from its frame's sensor
/// origin: the insert derives its voxel and in-voxel offsets from these
/// integers (so they do not depend on float rounding of the pose), and
/// SlidingWindowMap::filter_points() hands them to peers.
struct PackedPoint {
  std::int16_t x_cm = 0, y_cm = 0, z_cm = 0;
};

}  // namespace skyray
