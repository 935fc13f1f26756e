// ReflectorSearch: paper Alg. 3. Sweep the azimuth 0..360 deg in steps of
// alpha_res at the satellite's elevation (the "same elevation" assumption of
// the paper's [35]); the first blocking point P of each sweep ray is a
// candidate when its own path toward the satellite is clear (Alg. 2 from
// P + clearance_offset * u). Paper rule: the candidate closest to the antenna.
// Beyond-paper (c): keep only candidates whose local plane mirrors the
// satellite direction onto the ray to the antenna within tolerance, with the
// satellite in front of the face.
// Delay (docs/algorithms.md section 3): delta = |P| - P.u with P relative to
// the antenna; or the paper's eq. 6 literally (2 |P| cos e).
#pragma once
#include <Eigen/Core>
#include <cstdint>

#include "core/common/span.hpp"
#include "core/map/ray_marcher.hpp"

namespace skyray {

struct ReflectorCandidate {
  double azimuth_deg = 0.0;                        ///< sweep azimuth (ENU, clockwise from north)
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();  ///< P in the map frame
  double distance_m = 0.0;                         ///< |P - antenna|
  double delay_m = 0.0;
  bool specular_ok = false;
  double mirror_error_deg = 180.0;
  bool extended_wall = false;  ///< P lies on a wall extended upward into unobserved space (beyond-paper (d))
};

struct ReflectorResult {
  Status status = Status::kOk;
  bool found = false;
  ReflectorCandidate best;
  std::uint32_t blocked_rays = 0;      ///< sweep rays that hit something
  std::uint32_t candidates = 0;        ///< ... and whose path to the satellite is clear
  std::uint32_t specular_rejected = 0; ///< candidates dropped by the specular check
  std::uint32_t candidates_written = 0;
};

/// Delay of a reflection at p_rel (relative to the antenna) for satellite unit vector u.
double nlos_delay_m(const Eigen::Vector3d& p_rel, const Eigen::Vector3d& u_sat, double el_rad, DelayModel model);

/// sat_az/el in ENU [rad]; r_map_enu/antenna from make_ray_frame(). Candidates
/// (all of them, in sweep order) go to the optional span until it is full.
/// Without a span, sweep rays and candidates that can no longer beat the best
/// are pruned (same best, found and status): blocked_rays, candidates and
/// specular_rejected then count only the contenders, and under the specular
/// rule a contender is checked for its surface before its path to the
/// satellite (a rejected one is not marched: candidates counts those that
/// passed both).
ReflectorResult search_reflector(const RayMarcher& marcher, const SlidingWindowMap& map,
                                 const Eigen::Vector3d& antenna_map_m, const Eigen::Matrix3d& r_map_enu,
                                 double sat_az_rad, double sat_el_rad,
                                 Span<ReflectorCandidate> candidates = Span<ReflectorCandidate>());

}  // namespace skyray
