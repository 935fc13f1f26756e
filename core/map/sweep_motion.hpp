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
#include <cmath>
#include <cstdint>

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

/// The insert's de-skew and rotation into the map frame as one affine map,
/// m = s R (I + dt W + dt^2/2 W^2) p + s dt R v (W = [omega]x, s the output
/// scale: 100 for cm): SweepDeskew::point followed by the rotation R, to the
/// same second order. The map is evaluated at a return's firing time and
/// reused for the returns fired within hold_s of that time; a Velodyne fires
/// its 32 lasers within 37 us and sends them in that order, so one
/// evaluation serves from half a firing (a 0.6 rad/s corner: 22 us) to
/// several (driving straight: 185 us). That leaves 9 multiplies and 9 adds
/// per return where the de-skew and the rotation took about 53 operations
/// (the largest part of the insert's per-point pass, docs/map.md).
///
/// Reusing the map of time t0 at time t moves a return by at most
/// |t - t0| max|dm/dt|, and |dm/dt| = s |(W + t W^2) p + v| <= s (|w| |p|
/// (1 + |w| |t|) + |v|). hold_for_error_s() turns an error budget into hold_s
/// with |p| <= max_range_m and |t| <= max_abs_s, the insert's own bounds.
class SweepMapTransform {
 public:
  /// r: rotation L -> map; m: the sweep's motion (sweep_motion_plausible);
  /// scale: output units per metre; hold_s >= 0 (0: evaluated at every new time).
  SweepMapTransform(const Eigen::Matrix3d& r, const SweepMotion& m, double scale, double hold_s);

  /// Longest reuse that keeps every return within max_error_m of the map at
  /// its own firing time (+infinity for a sensor at rest).
  static double hold_for_error_s(const SweepMotion& m, double max_error_m, double max_range_m, double max_abs_s);

  /// p (LiDAR frame, as measured at firing time dt_s) in the map frame's
  /// orientation relative to the sweep start's origin, times scale. dt_s finite.
  SKYRAY_ALWAYS_INLINE void apply(double x, double y, double z, double dt_s, double* ox, double* oy, double* oz) {
    // False for the NaN time of the first call: every sweep starts with an evaluation.
    if (!(std::fabs(dt_s - t0_s_) <= hold_s_)) evaluate(dt_s);
    *ox = a_[0] * x + a_[1] * y + a_[2] * z + b_[0];
    *oy = a_[3] * x + a_[4] * y + a_[5] * z + b_[1];
    *oz = a_[6] * x + a_[7] * y + a_[8] * z + b_[2];
  }
  /// How many times the map was evaluated so far (tests and benchmarks).
  std::uint32_t evaluations() const { return evaluations_; }

 private:
  void evaluate(double dt_s);
  double rs_[9], rw_[9], rw2_[9];  ///< s R, s R W, s R W^2 (row-major)
  double rv_[3];                   ///< s R v
  double a_[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0}, b_[3] = {0, 0, 0};
  double t0_s_, hold_s_;
  std::uint32_t evaluations_ = 0;
};

}  // namespace skyray
