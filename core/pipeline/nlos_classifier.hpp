// One satellite's LOS/NLOS verdict from the sliding-window map: paper Alg. 2
// (ray march) and, for a blocked ray, Alg. 3 (reflector search) with the delay
// of docs/algorithms.md section 3 (delta = |P| - P.u, or eq. 6 in paper mode).
#pragma once
#include <Eigen/Core>

#include "core/map/ray_marcher.hpp"
#include "core/map/reflector_search.hpp"
#include "core/pipeline/pipeline_params.hpp"
#include "core/pipeline/sat_class.hpp"

namespace skyray {

struct RayVerdict {
  Status status = Status::kOk;
  SatClass cls = SatClass::kLos;
  RayOutcome outcome = RayOutcome::kLos;
  bool has_delay = false;
  double delay_m = 0.0;        ///< estimated NLOS delay, when has_delay
  double block_distance_m = 0.0;
  bool extended_wall = false;  ///< the reflector lies on a wall extended into unobserved space (map (d))
  /// The reflection point minus the antenna, in ENU [m] (when has_delay): where
  /// the map says the signal bounced, for the report's top view.
  Eigen::Vector3d reflector_offset_enu_m = Eigen::Vector3d::Zero();
};

/// Full decision from the map (march, then reflector search when blocked).
RayVerdict classify_ray(const RayMarcher& marcher, const SlidingWindowMap& map, const Eigen::Vector3d& antenna_map_m,
                        const Eigen::Matrix3d& r_map_enu, double az_rad, double el_rad, const PipelineParams& params);

/// Blocked by decree (e.g. an oracle label): only the reflector search runs.
RayVerdict classify_blocked(const RayMarcher& marcher, const SlidingWindowMap& map,
                            const Eigen::Vector3d& antenna_map_m, const Eigen::Matrix3d& r_map_enu, double az_rad,
                            double el_rad, const PipelineParams& params);

}  // namespace skyray
