// Paper eq. 1-2, applied to rays instead of points: the map stays in the
// odometry/map frame and each epoch transforms one antenna position and the
// satellite directions (ENU, from azimuth/elevation) into it.
//   R_map_enu = R_map_L * R_B_L^T * R_ENU_B^T   (AHRS gives R_ENU_B)
//   antenna_map = t_map_L + R_map_L * R_B_L^T * (antenna_B - t_L_in_B)
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/common/result.hpp"

namespace skyray {

struct RayFrameInputs {
  Eigen::Quaterniond q_enu_body = Eigen::Quaterniond::Identity();   ///< AHRS attitude, B -> ENU
  Eigen::Quaterniond q_body_lidar = Eigen::Quaterniond::Identity(); ///< extrinsic, L -> B
  Eigen::Vector3d lidar_in_body_m = Eigen::Vector3d::Zero();        ///< L origin in B [m]
  Eigen::Vector3d antenna_in_body_m = Eigen::Vector3d::Zero();      ///< antenna phase centre in B [m]
  Eigen::Quaterniond q_map_lidar = Eigen::Quaterniond::Identity();  ///< odometry pose, L -> map
  Eigen::Vector3d t_map_lidar_m = Eigen::Vector3d::Zero();          ///< L origin in the map frame [m]
};

struct RayFrame {
  Eigen::Matrix3d r_map_enu = Eigen::Matrix3d::Identity();   ///< ENU vector -> map-frame vector
  Eigen::Vector3d antenna_map_m = Eigen::Vector3d::Zero();   ///< march origin [m]
};

/// kInvalidArgument for non-finite input or a quaternion whose norm is off by more than 1e-2.
Result<RayFrame> make_ray_frame(const RayFrameInputs& in);
/// ENU unit vector toward azimuth az (clockwise from north) and elevation el.
Eigen::Vector3d enu_direction(double az_rad, double el_rad);

}  // namespace skyray
