// Built-in LiDAR odometry (issue 8): each sweep is registered against a local
// map of the previous sweeps, replacing the paper's ground-constrained LOAM
// variant (Wen & Hsu, Alg. 1 step 2-1) so that the sliding-window map can be
// anchored with only LiDAR + AHRS + GNSS.
//
// Per sweep:
//  1. prediction: rotation = last estimate x the AHRS rotation since the last
//     sweep, translation = constant velocity;
//  2. motion compensation of every kept point with its own firing time
//     (AHRS/gyro turn rate; translation inside the optimisation), voxel downsampling;
//  3. point-to-plane Gauss-Newton on a fixed 6x6 system (Geman-McClure
//     kernel, adaptive correspondence threshold), with the AHRS's absolute
//     roll/pitch and relative yaw as priors and the road points tied to
//     road voxels (the ground constraint, see docs/registration.md);
//  4. degeneracy: eigenvalues of the (scaled) 6x6 Hessian; directions without
//     information keep the prediction (AHRS + constant velocity) and are
//     flagged; too few correspondences keep the whole prediction;
//  5. the compensated sweep enters the local map at the estimated pose.
// Map frame: ENU axes as the AHRS gives them at the first sweep, origin at the
// first sweep's LiDAR position (so z is up, which the ground constraint uses).
// No heap: all memory is the caller's (RegistrationStorageView).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

#include "core/common/span.hpp"
#include "core/common/status.hpp"
#include "core/map/lidar_frame.hpp"
#include "core/registration/plane_voxel_map.hpp"
#include "core/registration/registration_params.hpp"
#include "core/registration/scan_preprocess.hpp"

namespace skyray {

struct RegistrationStorageView {
  PlaneMapStorageView map;
  Span<DownsampleEntry> downsample_table;  ///< power of two >= 2 x points of a sweep
  Span<std::uint32_t> map_idx;             ///< points kept for the map (per sweep)
  Span<std::uint32_t> source_idx;          ///< points registered (per sweep)
  Span<Eigen::Vector3d> map_points;        ///< like map_idx
  Span<Eigen::Vector3d> source_points;     ///< like source_idx
  Span<std::uint8_t> source_is_ground;     ///< like source_idx
  Span<float> map_frac;                    ///< like map_idx: firing time / frame interval
  Span<float> source_frac;                 ///< like source_idx
};

struct RegistrationInput {
  double t_s = 0.0;                    ///< time of the sweep's first firing [s]
  Span<const LidarPoint> points;       ///< LiDAR frame, as fired
  Span<const float> point_time_s;      ///< per point, seconds after t_s; empty = no compensation
  bool have_attitude = false;
  Eigen::Quaterniond q_enu_body = Eigen::Quaterniond::Identity();  ///< AHRS at t_s (B -> ENU)
  /// Body angular rate during the sweep (a gyro, or the attitude track
  /// differentiated over a few tenths of a second); without it the turn rate of
  /// the last two registered poses is used.
  bool have_rate = false;
  Eigen::Vector3d omega_body_rad_s = Eigen::Vector3d::Zero();
};

/// Health of one registration (PX4-ECL style flags anyone can read).
struct RegistrationHealth {
  bool first_frame = false;     ///< map was empty (or restarted): pose = prediction, sweep starts the map
  bool too_few_points = false;  ///< too few points/matches: pose = prediction (AHRS + constant velocity), not mapped
  bool degenerate = false;      ///< >= 1 direction without information: kept at the prediction
  bool no_ground = false;       ///< no road plane found in the sweep (no ground constraint)
  bool no_attitude = false;     ///< prediction without AHRS (constant angular rate)
  bool map_truncated = false;   ///< local map refused points (capacity)
  bool any_fallback() const { return too_few_points || degenerate; }
};

struct RegistrationResult {
  Status status = Status::kOk;  ///< kOk, or kInvalidArgument (nothing changed)
  Eigen::Quaterniond q_map_lidar = Eigen::Quaterniond::Identity();
  Eigen::Vector3d t_map_lidar_m = Eigen::Vector3d::Zero();
  RegistrationHealth health;
  std::uint32_t input_points = 0, source_points = 0, map_points = 0, ground_points = 0;
  std::uint32_t correspondences = 0, ground_correspondences = 0, iterations = 0;
  std::uint32_t degenerate_directions = 0;  ///< eigenvalues below the threshold (0..6)
  /// Eigenvector of the weakest direction: (rotation [rad] x length, translation [m]), unit.
  Eigen::Matrix<double, 6, 1> weakest_direction = Eigen::Matrix<double, 6, 1>::Zero();
  double min_eigen_per_point = 0.0;
  double threshold_m = 0.0;      ///< correspondence threshold used
  double rms_residual_m = 0.0;   ///< point-to-plane, inliers
  double sensor_height_m = 0.0;  ///< LiDAR above the road found in the sweep (0 = none)
};

class ScanToMapRegistration {
 public:
  Status init(const RegistrationParams& params, const RegistrationStorageView& storage,
              const Eigen::Quaterniond& q_body_lidar);
  void reset();

  RegistrationResult register_frame(const RegistrationInput& in);

  const PlaneVoxelMap& local_map() const { return map_; }
  std::uint32_t frames() const { return frames_; }

 private:
  struct Pose {
    Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
  };
  std::uint32_t prepare_points(const RegistrationInput& in, const Pose& pred, RegistrationResult* out);
  void mark_ground(std::uint32_t n_map, std::uint32_t n_src, const Pose& pred, RegistrationResult* out);
  void optimise(const Pose& pred, const Eigen::Matrix3d& r_abs, std::uint32_t n_src, Pose* pose,
                RegistrationResult* out);
  void update_threshold(const Pose& pred, const Pose& est);

  RegistrationParams params_;
  RegistrationStorageView st_;
  PlaneVoxelMap map_;
  FrameDownsampler downsampler_;
  Eigen::Matrix3d r_body_lidar_ = Eigen::Matrix3d::Identity();
  std::uint32_t frames_ = 0;
  Pose last_;
  double last_t_s_ = 0.0;
  Eigen::Vector3d velocity_m_s_ = Eigen::Vector3d::Zero();   ///< map frame
  Eigen::Vector3d omega_rad_s_ = Eigen::Vector3d::Zero();    ///< map frame, for runs without AHRS
  Eigen::Matrix3d last_r_ahrs_ = Eigen::Matrix3d::Identity();
  bool last_had_attitude_ = false;
  double dev_sum_sq_ = 0.0;
  std::uint32_t dev_n_ = 0;
  std::uint32_t fallbacks_in_row_ = 0;
  bool deskew_translation_ = false;  ///< after the warm-up: translation de-skew inside the optimisation
};

}  // namespace skyray
