#include "core/map/sweep_motion.hpp"

#include <cmath>
#include <limits>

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

SweepMapTransform::SweepMapTransform(const Eigen::Matrix3d& r, const SweepMotion& m, double scale, double hold_s)
    : t0_s_(std::numeric_limits<double>::quiet_NaN()), hold_s_(hold_s) {
  const Eigen::Vector3d& o = m.omega_rad_s;
  Eigen::Matrix3d w;
  w << 0.0, -o.z(), o.y(), o.z(), 0.0, -o.x(), -o.y(), o.x(), 0.0;
  const Eigen::Matrix3d rs = scale * r;
  const Eigen::Matrix3d rw = rs * w;
  const Eigen::Matrix3d rw2 = rw * w;
  const Eigen::Vector3d rv = rs * m.velocity_m_s;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      rs_[3 * i + j] = rs(i, j);
      rw_[3 * i + j] = rw(i, j);
      rw2_[3 * i + j] = rw2(i, j);
    }
    rv_[i] = rv(i);
  }
}

double SweepMapTransform::hold_for_error_s(const SweepMotion& m, double max_error_m, double max_range_m,
                                           double max_abs_s) {
  const double w = m.omega_rad_s.norm(), v = m.velocity_m_s.norm();
  const double rate_m_s = w * max_range_m * (1.0 + w * max_abs_s) + v;
  return rate_m_s > 0.0 ? max_error_m / rate_m_s : std::numeric_limits<double>::infinity();
}

void SweepMapTransform::evaluate(double dt_s) {
  t0_s_ = dt_s;
  ++evaluations_;
  const double h = 0.5 * dt_s * dt_s;
  for (int k = 0; k < 9; ++k) a_[k] = rs_[k] + dt_s * rw_[k] + h * rw2_[k];
  for (int i = 0; i < 3; ++i) b_[i] = dt_s * rv_[i];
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
