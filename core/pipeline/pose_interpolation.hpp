// Interpolation of timed poses (odometry: rotation + translation) and attitudes
// (rotation only): linear in translation, slerp in rotation
// (dataset-format.md "Rules"). Outside the sample span the nearest sample is
// held and the distance in time is reported, so the caller can say when it
// extrapolates more than 0.1 s.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/common/span.hpp"
#include "core/common/status.hpp"

namespace skyray {

struct TimedPose {
  double t_s = 0.0;  ///< GPST seconds
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  ///< source -> target
  Eigen::Vector3d t_m = Eigen::Vector3d::Zero();          ///< source origin in target [m]
};

struct InterpolatedPose {
  Status status = Status::kNotFound;  ///< kOk, or kNotFound for an empty track
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d t_m = Eigen::Vector3d::Zero();
  double extrapolated_s = 0.0;  ///< 0 inside the track, else the distance to its nearest end [s]
  /// Distance from the query to the nearest sample, inside or outside the span [s].
  /// Unlike extrapolated_s it also sees a gap *inside* the track (dropped AHRS
  /// rows): slerp across a 3 s hole is as much a guess as holding the last sample.
  double nearest_sample_s = 0.0;
};

/// Track sorted by time. `hint` (in/out, may be null) speeds up monotone queries.
InterpolatedPose interpolate_pose(Span<const TimedPose> track, double t_s, std::size_t* hint = nullptr);

}  // namespace skyray
