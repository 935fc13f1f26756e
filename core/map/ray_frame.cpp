#include "core/map/ray_frame.hpp"

#include <cmath>

namespace skyray {
namespace {

bool good_quat(const Eigen::Quaterniond& q) {
  const double n = q.norm();
  return std::isfinite(n) && std::fabs(n - 1.0) <= 1e-2;
}
bool finite_vec(const Eigen::Vector3d& v) { return v.allFinite(); }

}  // namespace

Eigen::Vector3d enu_direction(double az_rad, double el_rad) {
  const double ce = std::cos(el_rad);
  return Eigen::Vector3d(ce * std::sin(az_rad), ce * std::cos(az_rad), std::sin(el_rad));
}

Result<RayFrame> make_ray_frame(const RayFrameInputs& in) {
  if (!good_quat(in.q_enu_body) || !good_quat(in.q_body_lidar) || !good_quat(in.q_map_lidar) ||
      !finite_vec(in.lidar_in_body_m) || !finite_vec(in.antenna_in_body_m) || !finite_vec(in.t_map_lidar_m)) {
    return Status::kInvalidArgument;
  }
  const Eigen::Matrix3d r_enu_b = in.q_enu_body.normalized().toRotationMatrix();
  const Eigen::Matrix3d r_b_l = in.q_body_lidar.normalized().toRotationMatrix();
  const Eigen::Matrix3d r_map_l = in.q_map_lidar.normalized().toRotationMatrix();
  RayFrame f;
  const Eigen::Matrix3d r_map_b = r_map_l * r_b_l.transpose();
  f.r_map_enu = r_map_b * r_enu_b.transpose();
  f.antenna_map_m = in.t_map_lidar_m + r_map_b * (in.antenna_in_body_m - in.lidar_in_body_m);
  return f;
}

}  // namespace skyray
