// Ego-vehicle trajectory: a lane of a RoutePath driven with a smooth speed
// profile inside [min, max] speed. Body frame B: x forward, y left, z up
// (dataset-format.md); its origin rides body_height_m above the road.
// Pitch and roll follow the longitudinal and lateral acceleration the way a
// sprung car body does (small, a few tenths of a degree).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "ports/sim/route_path.hpp"

namespace skyray::sim {

struct BodyPose {
  Eigen::Vector3d pos_enu_m = Eigen::Vector3d::Zero();  ///< origin of B in ENU
  Eigen::Quaterniond q_enu_body = Eigen::Quaterniond::Identity();  ///< rotates B -> ENU
  double yaw_rad = 0.0, pitch_rad = 0.0, roll_rad = 0.0;
  double speed_mps = 0.0;
  double s_m = 0.0;  ///< arc length driven along the path
};

struct TrajectoryParams {
  double min_speed_mps = 3.0;
  double max_speed_mps = 10.0;
  double lane_offset_m = 1.75;  ///< lateral offset from the centreline (+ left)
  double body_height_m = 0.5;
  double duration_s = 60.0;
  /// Stops (a red light, a queue): `stops` standstills of stop_duration_s, their
  /// centres evenly spread over the drive ((k + 0.5) duration / stops), entered and
  /// left along stop_ramp_s with a cosine ramp of the speed. 0 stops: the speed
  /// profile is exactly the stop-free one.
  int stops = 0;
  double stop_duration_s = 20.0;
  double stop_ramp_s = 6.0;
};

class Trajectory {
 public:
  Trajectory() = default;
  /// Speed profile: sum of two slow sinusoids with seeded phases and periods,
  /// times the stops' envelope (TrajectoryParams::stops).
  Trajectory(const RoutePath& path, const TrajectoryParams& params, std::uint64_t seed);

  /// Pose at time t_s since the start (0..duration), linear in the 100 Hz table.
  BodyPose pose(double t_s) const;
  double s_at(double t_s) const;
  double lane_offset_m() const { return params_.lane_offset_m; }
  const RoutePath& path() const { return path_; }
  double duration_s() const { return params_.duration_s; }

 private:
  RoutePath path_;
  TrajectoryParams params_;
  double dt_s_ = 0.01;
  std::vector<double> s_m_;
  std::vector<double> v_mps_;
};

}  // namespace skyray::sim
