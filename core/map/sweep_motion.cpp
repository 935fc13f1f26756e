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

namespace {

SKYRAY_ALWAYS_INLINE void take_if_later(float t, double max_abs_s, double* best_s) {
  const double d = t;
  if (std::fabs(d) <= max_abs_s && d > *best_s) *best_s = d;
}

}  // namespace

double latest_usable_time_s(Span<const float> times_s, double max_abs_s) {
  double m0 = 0.0, m1 = 0.0, m2 = 0.0, m3 = 0.0;
  const std::size_t n = times_s.size();
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    take_if_later(times_s[i], max_abs_s, &m0);
    take_if_later(times_s[i + 1], max_abs_s, &m1);
    take_if_later(times_s[i + 2], max_abs_s, &m2);
    take_if_later(times_s[i + 3], max_abs_s, &m3);
  }
  for (; i < n; ++i) take_if_later(times_s[i], max_abs_s, &m0);
  const double a = m0 > m1 ? m0 : m1, b = m2 > m3 ? m2 : m3;
  return a > b ? a : b;
}

}  // namespace skyray
