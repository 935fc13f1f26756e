#include "ports/sim/pose_sensors.hpp"

#include <cmath>
#include <cstdio>

#include "ports/sim/sim_rng.hpp"

namespace skyray::sim {
namespace {

constexpr double kDeg = 3.141592653589793 / 180.0;

int steps(double duration_s, double rate_hz) { return static_cast<int>(std::floor(duration_s * rate_hz + 1e-9)); }

}  // namespace

Eigen::Vector3d antenna_enu(const Trajectory& traj, const VehicleRig& rig, double t_s) {
  const BodyPose bp = traj.pose(t_s);
  return bp.pos_enu_m + bp.q_enu_body * rig.antenna_in_body_m;
}

std::vector<AttitudeSample> simulate_attitude(const Trajectory& traj, const PoseOutputSpec& spec) {
  SimRng rng(spec.seed, Stream::kAhrs);
  const double rate = 100.0, dt = 1.0 / rate, tau = 300.0, sigma_bias = 1.0 * kDeg;
  const double phi = std::exp(-dt / tau);
  double bias = spec.noise ? rng.normal(0.0, sigma_bias) : 0.0;
  const int n = steps(spec.duration_s, rate);
  std::vector<AttitudeSample> out;
  out.reserve(static_cast<std::size_t>(n) + 1);
  for (int k = 0; k <= n; ++k) {
    const double t = k * dt;
    const BodyPose bp = traj.pose(t);
    double roll = bp.roll_rad, pitch = bp.pitch_rad, yaw = bp.yaw_rad;
    if (spec.noise) {
      bias = phi * bias + std::sqrt(1.0 - phi * phi) * sigma_bias * rng.normal();
      roll += rng.normal(0.0, 0.05 * kDeg);
      pitch += rng.normal(0.0, 0.05 * kDeg);
      yaw += bias + rng.normal(0.0, 0.15 * kDeg);
    }
    const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
    out.push_back(AttitudeSample{t, q});
  }
  return out;
}

bool write_attitude_csv(const std::string& path, const Trajectory& traj, const PoseOutputSpec& spec) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return false;
  std::fprintf(f, "t,qw,qx,qy,qz\n");
  for (const AttitudeSample& a : simulate_attitude(traj, spec))
    std::fprintf(f, "%.3f,%.9f,%.9f,%.9f,%.9f\n", spec.t0_gpst_s + a.t_s, a.q.w(), a.q.x(), a.q.y(), a.q.z());
  return std::fclose(f) == 0;
}

bool write_odometry_tum(const std::string& path, const Trajectory& traj, const VehicleRig& rig,
                        const PoseOutputSpec& spec) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return false;
  SimRng rng(spec.seed, Stream::kOdometry);
  const double scale_err = spec.noise ? rng.normal(0.0, 0.005) : 0.0;
  const double yaw_drift_per_m = spec.noise ? rng.normal(0.0, 0.05 * kDeg / 100.0) : 0.0;
  auto lidar_pose = [&](double t, Eigen::Quaterniond* q, Eigen::Vector3d* p) {
    const BodyPose bp = traj.pose(t);
    *q = bp.q_enu_body * rig.q_body_lidar;
    *p = bp.pos_enu_m + bp.q_enu_body * rig.lidar_in_body_m;
  };
  const double rate = 10.0, dt = 1.0 / rate;
  Eigen::Quaterniond q_prev;
  Eigen::Vector3d p_prev;
  lidar_pose(0.0, &q_prev, &p_prev);
  Eigen::Quaterniond q_odom = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p_odom = Eigen::Vector3d::Zero();
  const int n = steps(spec.duration_s, rate);
  for (int k = 0; k <= n; ++k) {
    const double t = k * dt;
    if (k > 0) {
      Eigen::Quaterniond q;
      Eigen::Vector3d p;
      lidar_pose(t, &q, &p);
      // True increment in the previous L frame, then the odometry's errors.
      Eigen::Vector3d dp = q_prev.conjugate() * (p - p_prev);
      Eigen::Quaterniond dq = q_prev.conjugate() * q;
      if (spec.noise) {
        const double step = dp.norm();
        dp *= 1.0 + scale_err;
        dp += rng.normal(0.0, 0.003 * step + 1e-4) * Eigen::Vector3d(rng.normal(), rng.normal(), 0.2 * rng.normal()).normalized();
        const double dyaw = yaw_drift_per_m * step + rng.normal(0.0, 0.1 * kDeg * std::sqrt(step / 100.0));
        dq = dq * Eigen::Quaterniond(Eigen::AngleAxisd(dyaw, Eigen::Vector3d::UnitZ()));
      }
      p_odom += q_odom * dp;
      q_odom = (q_odom * dq).normalized();
      q_prev = q;
      p_prev = p;
    }
    std::fprintf(f, "%.3f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", spec.t0_gpst_s + t, p_odom.x(), p_odom.y(),
                 p_odom.z(), q_odom.x(), q_odom.y(), q_odom.z(), q_odom.w());
  }
  return std::fclose(f) == 0;
}

bool write_lidar_truth_tum(const std::string& path, const Trajectory& traj, const VehicleRig& rig,
                           const PoseOutputSpec& spec) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return false;
  const double rate = 10.0;
  const int n = steps(spec.duration_s, rate);
  for (int k = 0; k <= n; ++k) {
    const double t = k / rate;
    const BodyPose bp = traj.pose(t);
    const Eigen::Quaterniond q = (bp.q_enu_body * rig.q_body_lidar).normalized();
    const Eigen::Vector3d p = bp.pos_enu_m + bp.q_enu_body * rig.lidar_in_body_m;
    std::fprintf(f, "%.3f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", spec.t0_gpst_s + t, p.x(), p.y(), p.z(), q.x(), q.y(),
                 q.z(), q.w());
  }
  return std::fclose(f) == 0;
}

bool write_truth_csv(const std::string& path, const Trajectory& traj, const VehicleRig& rig, const PoseOutputSpec& spec) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return false;
  std::fprintf(f, "t,lat_deg,lon_deg,height_m\n");
  const double rate = 10.0;
  const int n = steps(spec.duration_s, rate);
  for (int k = 0; k <= n; ++k) {
    const double t = k / rate;
    const Geodetic g = ecef_to_geodetic(enu_to_ecef(antenna_enu(traj, rig, t), spec.enu_origin));
    std::fprintf(f, "%.3f,%.10f,%.10f,%.4f\n", spec.t0_gpst_s + t, g.lat_rad * kRadToDeg, g.lon_rad * kRadToDeg,
                 g.height_m);
  }
  return std::fclose(f) == 0;
}

}  // namespace skyray::sim
