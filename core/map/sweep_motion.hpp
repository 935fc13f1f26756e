// Motion of the LiDAR during one sweep, and the de-skew it implies.
//
// A Velodyne sweep takes 0.1 s and each return is measured from wherever the
// sensor was when that laser fired. Placing the whole sweep with the pose of its
// start (a rigid sweep) misplaces a return by the motion since the start: on a
// 10 m-radius corner at 5 m/s (0.5 rad/s) the last returns of a tree 80 m away
// land 3-4 m beside it, and such a ghost sits in the window for N_sw frames,
// blocking LOS rays at 30-60 deg (docs/map.md "Motion compensation"). The paper's
// LOAM odometry de-skews its sweeps for the same reason.
#pragma once
#include <Eigen/Core>

#include "core/common/always_inline.hpp"
#include "core/common/span.hpp"

namespace skyray {

/// Constant motion over the sweep, in the LiDAR frame at the sweep's start:
/// angular rate and linear velocity. A point fired dt after the start is, in
/// the start's frame, p0 = Exp(omega dt) p + v dt.
struct SweepMotion {
  Eigen::Vector3d omega_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();
};

/// Upper bounds a sweep's motion must respect to be applied (a road vehicle
/// stays far inside them; beyond, the motion is a glitch, not a drive).
inline constexpr double kMaxSweepOmega_rad_s = 3.0;
inline constexpr double kMaxSweepVelocity_m_s = 70.0;

/// True when m is finite and within the bounds above.
bool sweep_motion_plausible(const SweepMotion& m);

/// The constant motion that carries the pose (r0, t0) at the sweep start to
/// (r1, t1) dt_s later (both: L -> map). Requires dt_s > 0 and rotations.
SweepMotion sweep_motion_between(const Eigen::Matrix3d& r0, const Eigen::Vector3d& t0, const Eigen::Matrix3d& r1,
                                 const Eigen::Vector3d& t1, double dt_s);

/// A sweep's span: its latest firing time t with |t| <= max_abs_s (a NaN is
/// never usable), or 0 when no time after the start is usable. Exactly the
/// maximum a single running max finds (a maximum does not depend on the order),
/// kept in four independent maxima: one running max is a compare-and-select
/// chain through every return (66 k per HDL-32E sweep, each insert).
double latest_usable_time_s(Span<const float> times_s, double max_abs_s);

/// The map insert's de-skew: Exp(omega dt) to second order,
/// p0 = p + dt w x p + dt^2/2 w x (w x p) + v dt. The error is |w dt|^3 / 6
/// of the range: 1.7 cm at 100 m for 1 rad/s over a 0.1 s sweep, a thirtieth of
/// a voxel, and no sin/cos per point (Rodrigues per return would cost the
/// insert about as much as everything else it does per point).
class SweepDeskew {
 public:
  explicit SweepDeskew(const SweepMotion& m)
      : wx_(m.omega_rad_s.x()), wy_(m.omega_rad_s.y()), wz_(m.omega_rad_s.z()), v_(m.velocity_m_s) {}
  /// The sensor's rotation part applied to p (no translation). Written out in
  /// scalars and forced inline: as an Eigen expression gcc -O2 called it out of
  /// line per return, which tripled the insert's per-point pass.
  SKYRAY_ALWAYS_INLINE Eigen::Vector3d rotate(const Eigen::Vector3d& p, double dt_s) const {
    const double ax = wy_ * p.z() - wz_ * p.y(), ay = wz_ * p.x() - wx_ * p.z(), az = wx_ * p.y() - wy_ * p.x();
    const double bx = wy_ * az - wz_ * ay, by = wz_ * ax - wx_ * az, bz = wx_ * ay - wy_ * ax;
    const double h = 0.5 * dt_s * dt_s;
    return Eigen::Vector3d(p.x() + dt_s * ax + h * bx, p.y() + dt_s * ay + h * by, p.z() + dt_s * az + h * bz);
  }
  /// Where the sensor was dt_s after the start, in the start's frame.
  SKYRAY_ALWAYS_INLINE Eigen::Vector3d origin(double dt_s) const { return v_ * dt_s; }
  SKYRAY_ALWAYS_INLINE Eigen::Vector3d point(const Eigen::Vector3d& p, double dt_s) const {
    const Eigen::Vector3d q = rotate(p, dt_s);
    return Eigen::Vector3d(q.x() + v_.x() * dt_s, q.y() + v_.y() * dt_s, q.z() + v_.z() * dt_s);
  }

 private:
  double wx_, wy_, wz_;
  Eigen::Vector3d v_;
};

}  // namespace skyray
