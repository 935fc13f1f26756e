// Host driver of the built-in registration (core/registration): every sweep of
// a dataset's lidar/frames.csv, in order, through ScanToMapRegistration, with
// the AHRS attitude interpolated at each sweep's start and end. The result is
// an odometry track (pose of L in the registration's map frame per sweep) in
// the form of odom/poses.tum, which `skyray run --odometry builtin` hands to
// the pipeline. Each pose depends only on earlier sweeps, so running it ahead
// of the epoch loop gives the same poses an online run would.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/pipeline/pose_interpolation.hpp"
#include "core/registration/registration_params.hpp"
#include "core/registration/scan_to_map_registration.hpp"
#include "ports/common/parse_error.hpp"
#include "ports/lidar_io/sensor_track_readers.hpp"

namespace skyray::ports {

struct BuiltinOdometryStats {
  int frames = 0;
  int first_frame = 0, too_few_points = 0, degenerate = 0, no_ground = 0, map_truncated = 0;
  int without_point_times = 0;   ///< sweeps whose file had no per-point time (not compensated)
  double registration_cpu_s = 0.0;  ///< thread CPU time inside register_frame
};

/// One record per sweep (for evaluation tools).
struct BuiltinOdometryFrame {
  TimedPose pose;
  RegistrationResult result;
};

/// Hands out the next sweep: false at the end (err unset) or on bad input (err set).
/// times may come back empty (no per-point time: that sweep is not compensated).
using SweepSource = std::function<bool(double* t_s, std::vector<LidarPoint>* points, std::vector<float>* times,
                                       ParseError* err)>;

/// Every sweep of `next` in order; q_body_lidar from the dataset extrinsics.
/// False with *err set on bad input.
bool compute_builtin_odometry(const SweepSource& next, const std::vector<TimedPose>& attitude,
                              const Eigen::Quaterniond& q_body_lidar, const RegistrationParams& params,
                              std::vector<BuiltinOdometryFrame>* out, BuiltinOdometryStats* stats, ParseError* err);

/// Same over frames.csv rows (PCD/KITTI files).
bool compute_builtin_odometry(const std::vector<FrameEntry>& frames, const std::vector<TimedPose>& attitude,
                              const Eigen::Quaterniond& q_body_lidar, const RegistrationParams& params,
                              std::vector<BuiltinOdometryFrame>* out, BuiltinOdometryStats* stats, ParseError* err);

/// Body angular rate at t_s from an attitude track (B -> ENU): slope of the
/// rotation over +-half_window_s (a stand-in for the gyro a real AHRS has).
Eigen::Vector3d body_rate_from_attitude(const std::vector<TimedPose>& attitude, double t_s, double half_window_s);

/// Just the poses.
std::vector<TimedPose> poses_of(const std::vector<BuiltinOdometryFrame>& frames);

}  // namespace skyray::ports
