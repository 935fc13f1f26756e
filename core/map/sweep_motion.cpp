#include "core/map/sweep_motion.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace skyray {

bool sweep_motion_plausible(const SweepMotion& m) {
  const double w = m.omega_rad_s.norm(), v = m.velocity_m_s.norm();
  return std::isfinite(w) && std::isfinite(v) && w <= kMaxSweepOmega_rad_s && v <= kMaxSweepVelocity_m_s;
}

SweepMotion sweep_motion_between(const Eigen::Matrix3d& r0, const Eigen::Vector3d& t0, const Eigen::Matrix3d& r1,
                                 const Eigen::Vector3d& t1, double dt_s) {
  SweepMotion m;
  // Relative pose of L(end) in L(start); its rotation as an axis-angle vector.
  const Eigen::AngleAxisd aa(r0.transpose() * r1);
  m.omega_rad_s = aa.axis() * (aa.angle() / dt_s);
  m.velocity_m_s = r0.transpose() * (t1 - t0) / dt_s;
  return m;
}

}  // namespace skyray
