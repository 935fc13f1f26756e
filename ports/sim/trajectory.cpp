#include "ports/sim/trajectory.hpp"

#include <algorithm>
#include <cmath>

#include "ports/sim/sim_rng.hpp"

namespace skyray::sim {

namespace {

/// 0 while standing at a stop, 1 away from every stop, a cosine ramp between.
double stop_envelope(const TrajectoryParams& p, double t_s) {
  double g = 1.0;
  for (int k = 0; k < p.stops; ++k) {
    const double c = (k + 0.5) * p.duration_s / p.stops;
    const double d = std::fabs(t_s - c) - 0.5 * p.stop_duration_s;  // time outside the standstill
    if (d <= 0.0) return 0.0;
    if (d < p.stop_ramp_s) g = std::min(g, 0.5 - 0.5 * std::cos(3.141592653589793 * d / p.stop_ramp_s));
  }
  return g;
}

}  // namespace

Trajectory::Trajectory(const RoutePath& path, const TrajectoryParams& params, std::uint64_t seed)
    : path_(path), params_(params) {
  SimRng rng(seed, Stream::kTrajectory);
  const double mid = 0.5 * (params.min_speed_mps + params.max_speed_mps);
  const double amp = 0.5 * (params.max_speed_mps - params.min_speed_mps);
  const double p1 = rng.uniform(40.0, 90.0), p2 = rng.uniform(9.0, 20.0);
  const double ph1 = rng.uniform(0.0, 6.283), ph2 = rng.uniform(0.0, 6.283);
  const auto n = static_cast<std::size_t>(std::ceil(params.duration_s / dt_s_)) + 2;
  s_m_.resize(n);
  v_mps_.resize(n);
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * dt_s_;
    // 0.75 + 0.25 of the half range keeps v strictly inside [min, max].
    double v = mid + amp * (0.75 * std::sin(6.283185307 * t / p1 + ph1) + 0.2 * std::sin(6.283185307 * t / p2 + ph2));
    if (params.stops > 0) v *= stop_envelope(params, t);
    v_mps_[i] = v;
    s_m_[i] = s;
    s += v * dt_s_;
  }
}

double Trajectory::s_at(double t_s) const {
  const double x = std::clamp(t_s / dt_s_, 0.0, static_cast<double>(s_m_.size() - 2));
  const auto i = static_cast<std::size_t>(x);
  const double f = x - static_cast<double>(i);
  return s_m_[i] + f * (s_m_[i + 1] - s_m_[i]);
}

BodyPose Trajectory::pose(double t_s) const {
  const double x = std::clamp(t_s / dt_s_, 0.0, static_cast<double>(s_m_.size() - 2));
  const auto i = static_cast<std::size_t>(x);
  const double f = x - static_cast<double>(i);
  BodyPose bp;
  bp.s_m = s_m_[i] + f * (s_m_[i + 1] - s_m_[i]);
  bp.speed_mps = v_mps_[i] + f * (v_mps_[i + 1] - v_mps_[i]);
  const std::size_t j = std::min(i + 1, v_mps_.size() - 1);
  const double accel = (v_mps_[j] - v_mps_[i]) / dt_s_;
  const PathPose pp = path_.at(bp.s_m, params_.lane_offset_m);
  const double lat_accel = bp.speed_mps * bp.speed_mps * pp.curvature_1pm;
  bp.yaw_rad = pp.yaw_rad;
  // Body squat/roll: ~0.5 deg per m/s^2 (typical passenger-car suspension).
  bp.pitch_rad = -0.5 * 3.141592653589793 / 180.0 * accel;
  bp.roll_rad = -0.5 * 3.141592653589793 / 180.0 * lat_accel;
  bp.pos_enu_m = Eigen::Vector3d(pp.pos_m.x(), pp.pos_m.y(), params_.body_height_m);
  bp.q_enu_body = Eigen::AngleAxisd(bp.yaw_rad, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(bp.pitch_rad, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(bp.roll_rad, Eigen::Vector3d::UnitX());
  return bp;
}

}  // namespace skyray::sim
