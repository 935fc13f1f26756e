// Pose-type outputs of a drive: AHRS attitude (attitude.csv), LiDAR odometry
// (poses.tum) and the antenna ground truth (truth.csv), all as
// dataset-format.md defines them. Error models:
//  - AHRS: white noise (roll/pitch 0.05 deg, yaw 0.15 deg, 1 sigma) plus a
//    heading bias that is a first-order Gauss-Markov process (tau 300 s,
//    sigma 1.0 deg), the dominant error of a magnetometer-aided MEMS AHRS in
//    a city (steel structures); Xsens MTi-10 class.
//  - Odometry: per-drive scale error (sigma 0.5 %), per-step translation
//    noise (0.3 % of the step) and a yaw random walk of 0.1 deg/sqrt(100 m)
//    plus a constant yaw drift (sigma 0.05 deg / 100 m): about 1 % of distance
//    after a few hundred metres, as LOAM-type LiDAR odometry drifts.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/geo/wgs84.hpp"
#include "ports/sim/trajectory.hpp"
#include "ports/sim/vehicle_rig.hpp"

namespace skyray::sim {

struct PoseOutputSpec {
  double t0_gpst_s = 0.0;  ///< GPST seconds of drive time 0
  double duration_s = 0.0;
  std::uint64_t seed = 0;
  bool noise = true;
  Geodetic enu_origin;
};

/// One AHRS output: drive time and rotation B -> ENU (with the noise above).
struct AttitudeSample {
  double t_s = 0.0;  ///< drive time (GPST = t0_gpst_s + t_s)
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
};
/// The 100 Hz AHRS samples that attitude.csv and the Xsens stream both hold.
std::vector<AttitudeSample> simulate_attitude(const Trajectory& traj, const PoseOutputSpec& spec);

/// attitude.csv at 100 Hz: `t,qw,qx,qy,qz` (B -> ENU).
bool write_attitude_csv(const std::string& path, const Trajectory& traj, const PoseOutputSpec& spec);
/// poses.tum at 10 Hz: `t tx ty tz qx qy qz qw`, pose of L in the odometry
/// frame (= L at time 0, so the first pose is the identity).
bool write_odometry_tum(const std::string& path, const Trajectory& traj, const VehicleRig& rig,
                        const PoseOutputSpec& spec);
/// truth.csv at 10 Hz: `t,lat_deg,lon_deg,height_m` of the antenna.
bool write_truth_csv(const std::string& path, const Trajectory& traj, const VehicleRig& rig, const PoseOutputSpec& spec);

/// truth/lidar_poses.tum at 10 Hz: the exact pose of L in ENU (about the
/// dataset's enu_origin), TUM `t tx ty tz qx qy qz qw`. An evaluation aid for
/// built-in registration (docs/registration.md), not named in dataset.yaml.
bool write_lidar_truth_tum(const std::string& path, const Trajectory& traj, const VehicleRig& rig,
                           const PoseOutputSpec& spec);

/// Antenna position in ENU at drive time t_s.
Eigen::Vector3d antenna_enu(const Trajectory& traj, const VehicleRig& rig, double t_s);

}  // namespace skyray::sim
