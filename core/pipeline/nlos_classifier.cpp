#include "core/pipeline/nlos_classifier.hpp"

#include <cmath>

#include "core/map/ray_frame.hpp"

namespace skyray {

RayVerdict classify_blocked(const RayMarcher& marcher, const SlidingWindowMap& map,
                            const Eigen::Vector3d& antenna_map_m, const Eigen::Matrix3d& r_map_enu, double az_rad,
                            double el_rad, const PipelineParams& params) {
  RayVerdict v;
  v.outcome = RayOutcome::kNlos;
  v.cls = SatClass::kNlosDeweighted;
  const ReflectorResult r = search_reflector(marcher, map, antenna_map_m, r_map_enu, az_rad, el_rad);
  if (r.status != Status::kOk) {
    v.status = r.status;
    return v;
  }
  // A reflector correction is only trusted inside a plausible delay range;
  // otherwise the measurement is merely de-weighted (algorithms.md section 2, K_w).
  if (r.found && std::isfinite(r.best.delay_m) && r.best.delay_m > 0.0 && r.best.delay_m <= params.max_delay_m) {
    v.cls = SatClass::kNlosCorrected;
    v.has_delay = true;
    v.delay_m = r.best.delay_m;
    v.extended_wall = r.best.extended_wall;
    // r_map_enu turns ENU vectors into the map frame and is a rotation: its transpose goes back.
    v.reflector_offset_enu_m = r_map_enu.transpose() * (r.best.point_m - antenna_map_m);
  }
  return v;
}

RayVerdict classify_ray(const RayMarcher& marcher, const SlidingWindowMap& map, const Eigen::Vector3d& antenna_map_m,
                        const Eigen::Matrix3d& r_map_enu, double az_rad, double el_rad, const PipelineParams& params) {
  const Eigen::Vector3d dir = r_map_enu * enu_direction(az_rad, el_rad);
  const MarchResult m = marcher.march(antenna_map_m, dir);
  RayVerdict v;
  if (m.status != Status::kOk) {
    v.status = m.status;
    return v;
  }
  v.outcome = m.outcome;
  v.block_distance_m = m.distance_m;
  if (m.outcome == RayOutcome::kLos) {
    v.cls = (m.left_top && m.steps <= params.los_default_max_steps) ? SatClass::kLosDefault : SatClass::kLos;
    return v;
  }
  RayVerdict b = classify_blocked(marcher, map, antenna_map_m, r_map_enu, az_rad, el_rad, params);
  b.outcome = m.outcome;
  b.block_distance_m = m.distance_m;
  return b;
}

}  // namespace skyray
