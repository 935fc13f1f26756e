// Sensor placement on the car (body frame B: x forward, y left, z up).
// Deliberately not aligned with B, so consumers that ignore the extrinsics fail.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace skyray::sim {

struct VehicleRig {
  Eigen::Quaterniond q_body_lidar;       ///< rotates L -> B
  Eigen::Vector3d lidar_in_body_m;       ///< L origin in B
  Eigen::Vector3d antenna_in_body_m;     ///< GNSS antenna phase centre in B

  static VehicleRig standard() {
    VehicleRig r;
    // Roof rack: LiDAR yawed 2.0 deg, pitched down 1.5 deg, rolled 0.8 deg.
    const double d = 3.141592653589793 / 180.0;
    r.q_body_lidar = Eigen::AngleAxisd(2.0 * d, Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(1.5 * d, Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(0.8 * d, Eigen::Vector3d::UnitX());
    r.q_body_lidar.normalize();
    r.lidar_in_body_m = Eigen::Vector3d(0.45, -0.12, 1.55);
    r.antenna_in_body_m = Eigen::Vector3d(-0.35, 0.20, 1.40);
    return r;
  }
};

}  // namespace skyray::sim
