#include "core/map/reflector_search.hpp"

#include <cmath>

#include "core/geo/wgs84.hpp"
#include "core/map/plane_fit.hpp"
#include "core/map/ray_frame.hpp"

namespace skyray {

double nlos_delay_m(const Eigen::Vector3d& p_rel, const Eigen::Vector3d& u_sat, double el_rad, DelayModel model) {
  const double r = p_rel.norm();
  if (model == DelayModel::kPaperEq6) {
    // eq. 6: |p| sec(e) + |p| sec(e) cos(2e) = 2 |p| cos(e)
    return r / std::cos(el_rad) * (1.0 + std::cos(2.0 * el_rad));
  }
  return r - p_rel.dot(u_sat);
}

namespace {

/// Specular check (c) against a fitted plane: mirror the incoming travel
/// direction -u about the plane at P and compare it with the direction from P
/// to the antenna.
void specular_check_plane(const LocalPlane& pl, const MapParams& prm, const Eigen::Vector3d& antenna,
                          const Eigen::Vector3d& u_sat, ReflectorCandidate* c) {
  if (!pl.valid) return;
  const Eigen::Vector3d& p = c->point_m;
  Eigen::Vector3d nrm = pl.normal;
  const Eigen::Vector3d to_ant = (antenna - p).normalized();
  if (nrm.dot(to_ant) < 0.0) nrm = -nrm;  // face toward the antenna
  const Eigen::Vector3d d_in = -u_sat;
  const Eigen::Vector3d d_out = d_in - 2.0 * d_in.dot(nrm) * nrm;
  const double cosang = d_out.dot(to_ant);
  c->mirror_error_deg = std::acos(std::fmax(-1.0, std::fmin(1.0, cosang))) * kRadToDeg;
  c->specular_ok = nrm.dot(u_sat) > 0.0 && cosang >= std::cos(prm.specular_tolerance_deg * kDegToRad);
}

/// Specular check (c) with the local plane of the map around P.
void specular_check(const SlidingWindowMap& map, const MapParams& prm, const Eigen::Vector3d& antenna,
                    const Eigen::Vector3d& u_sat, ReflectorCandidate* c) {
  const double v = prm.voxel_size_m;
  const double inv = 1.0 / v;
  const Eigen::Vector3d& p = c->point_m;
  const VoxelKey pk{voxel_index(p.x(), inv), voxel_index(p.y(), inv), voxel_index(p.z(), inv)};
  specular_check_plane(fit_local_plane(map.grid(), pk, v, prm.specular_min_points), prm, antenna, u_sat, c);
}

/// Beyond-paper (d): where a sweep ray entered never-observed space above an
/// occupied column (rule (b)), the wall under it is taken to continue upward.
/// Its plane is fitted at the column's top voxel (the one the march's verdict
/// rests on, at most the sweep's column depth below the step), must be within
/// extended_wall_max_tilt_deg of vertical, and is intersected with the
/// sweep ray; the intersection must lie within the march's resolution of the
/// step point that raised the verdict. Returns false when any of it fails.
bool extended_wall_hit(const SlidingWindowMap& map, const MapParams& prm, const Eigen::Vector3d& antenna,
                       const Eigen::Vector3d& dir, const Eigen::Vector3d& up, const MarchResult& hit,
                       Eigen::Vector3d* p_out, LocalPlane* plane) {
  const double v = prm.voxel_size_m;
  const LocalPlane pl = fit_local_plane(map.grid(), hit.column_top, v, prm.specular_min_points);
  if (!pl.valid || std::fabs(pl.normal.dot(up)) > std::sin(prm.extended_wall_max_tilt_deg * kDegToRad)) return false;
  const double den = pl.normal.dot(dir);
  if (std::fabs(den) < 1e-3) return false;  // the ray runs along the wall
  const double t = pl.normal.dot(pl.centroid_m - antenna) / den;
  if (!(t > 0.0) || std::fabs(t - hit.distance_m) > prm.step_m + 2.0 * v) return false;
  *p_out = antenna + t * dir;
  *plane = pl;
  return true;
}

}  // namespace

ReflectorResult search_reflector(const RayMarcher& marcher, const SlidingWindowMap& map,
                                 const Eigen::Vector3d& antenna, const Eigen::Matrix3d& r_map_enu,
                                 double sat_az_rad, double sat_el_rad, Span<ReflectorCandidate> out) {
  ReflectorResult res;
  const MapParams& prm = marcher.params();
  if (!antenna.allFinite() || !r_map_enu.allFinite() || !std::isfinite(sat_az_rad) || !std::isfinite(sat_el_rad) ||
      std::fabs(sat_el_rad) > 0.5 * kPi) {
    res.status = Status::kInvalidArgument;
    return res;
  }
  const Eigen::Vector3d u_sat = (r_map_enu * enu_direction(sat_az_rad, sat_el_rad)).normalized();
  const Eigen::Vector3d up_map = r_map_enu.col(2).normalized();  // ENU up in the map frame
  const auto n_az = static_cast<std::uint32_t>(std::ceil(360.0 / prm.azimuth_res_deg - 1e-9));
  // Without a candidate span only the winner matters, so work that cannot
  // change it is pruned: a sweep ray stops once its blocking point can no
  // longer be closer than the best so far, and (closest rule) the plane fit
  // is done once, for the winner. A blocking point lies within
  // 2 sqrt(3) voxels of its step point (3x3x3 block reach), hence the margin.
  const bool keep_all = !out.empty();
  const double reach_m = 2.0 * std::sqrt(3.0) * prm.voxel_size_m;
  const bool fit_each = keep_all || prm.reflector_rule == ReflectorRule::kSpecular;
  // One copy of the parameters; D_thres shortened per ray below. With (d) the
  // sweep looks deeper for the wall under unobserved space than detection does
  // (and above the window's top): it only proposes candidates, each of which
  // must still pass the clearance march and the specular check.
  MapParams sweep_prm = prm;
  if (prm.reflector_extends_walls) {
    sweep_prm.unobserved_column_depth = prm.extended_wall_depth_voxels;
    sweep_prm.unobserved_above_map_top = true;
  }
  RayMarcher sweep(map, sweep_prm);
  MapParams leg_prm = prm;
  if (prm.clearance_column_depth_voxels > 0) {
    leg_prm.unobserved_column_depth = prm.clearance_column_depth_voxels;
    leg_prm.unobserved_above_map_top = true;
  }
  const RayMarcher leg(map, leg_prm);
  double best_d = 1e300;
  std::uint32_t best_i = 0;
  // Ties go to the lower azimuth index, so the visiting order below cannot change the winner.
  const auto beats_best = [&](double d, std::uint32_t i) {
    return !res.found || d < best_d || (d == best_d && i < best_i);
  };
  const auto visit = [&](std::uint32_t i) {
    const double az_deg = i * prm.azimuth_res_deg;
    if (prm.require_facing && std::cos(az_deg * kDegToRad - sat_az_rad) > 0.0) return;
    const Eigen::Vector3d dir = (r_map_enu * enu_direction(az_deg * kDegToRad, sat_el_rad)).normalized();
    const bool prune = !keep_all && res.found && best_d + reach_m < prm.max_distance_m;
    sweep.set_max_distance_m(prune ? best_d + reach_m : prm.max_distance_m);
    const MarchResult hit = sweep.march_from(antenna, dir, prm.start_offset_m, prm.march_mode, {});
    Eigen::Vector3d p = hit.blocking_point_m;
    LocalPlane wall;
    bool extended = false;
    if (hit.outcome == RayOutcome::kLikelyBlocked && prm.reflector_extends_walls) {
      extended = extended_wall_hit(map, sweep_prm, antenna, dir, up_map, hit, &p, &wall);
      if (!extended) return;
    } else if (hit.outcome != RayOutcome::kNlos) {
      return;
    }
    ++res.blocked_rays;
    const double dist = (p - antenna).norm();
    if (!keep_all && !beats_best(dist, i)) return;  // cannot win
    ReflectorCandidate c;
    c.azimuth_deg = az_deg;
    c.point_m = p;
    c.distance_m = dist;
    c.delay_m = nlos_delay_m(p - antenna, u_sat, sat_el_rad, prm.delay_model);
    c.extended_wall = extended;
    const auto check_surface = [&] {
      if (extended) {
        specular_check_plane(wall, prm, antenna, u_sat, &c);
      } else if (fit_each) {
        specular_check(map, prm, antenna, u_sat, &c);
      }
    };
    // Pruned, under the specular rule, a contender must pass both the
    // clearance march and the specular check, and neither depends on the
    // other, so the cheaper goes first: in the pipeline's sweeps a plane fit
    // took 3.2 k cycles and a clearance march 15 k, and half the marches were
    // for candidates the fit then rejected (session 25, bench_pipeline_epoch).
    const bool surface_first = !keep_all && prm.reflector_rule == ReflectorRule::kSpecular;
    if (surface_first) {
      check_surface();
      if (!c.specular_ok) {
        ++res.specular_rejected;
        return;
      }
    }
    const MarchResult up = leg.march_from(p + prm.clearance_offset_m * u_sat, u_sat, 0.0, prm.march_mode, {});
    if (up.outcome == RayOutcome::kNlos) return;
    if (up.outcome == RayOutcome::kLikelyBlocked && !prm.clearance_accepts_unobserved) return;
    ++res.candidates;
    if (!surface_first) check_surface();
    if (res.candidates_written < out.size()) out[res.candidates_written++] = c;
    if (prm.reflector_rule == ReflectorRule::kSpecular && !c.specular_ok) {
      ++res.specular_rejected;
      return;
    }
    if (beats_best(c.distance_m, i)) {
      best_d = c.distance_m;
      best_i = i;
      res.best = c;
      res.found = true;
    }
  };
  if (keep_all) {
    for (std::uint32_t i = 0; i < n_az; ++i) visit(i);  // sweep order: the span lists candidates by azimuth
  } else {
    // A coarse pass (every 8th azimuth) first finds a good best early, so the
    // fine pass can cut most sweep rays short.
    constexpr std::uint32_t kCoarse = 8;
    for (std::uint32_t i = 0; i < n_az; i += kCoarse) visit(i);
    for (std::uint32_t i = 0; i < n_az; ++i) {
      if (i % kCoarse != 0) visit(i);
    }
  }
  if (res.found && !fit_each && !res.best.extended_wall) specular_check(map, prm, antenna, u_sat, &res.best);
  return res;
}

}  // namespace skyray
