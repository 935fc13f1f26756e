#include "ports/sim/lidar_coverage.hpp"

#include <algorithm>
#include <cmath>
#include <Eigen/Geometry>

namespace skyray::sim {

bool point_observed_by_lidar(const Scene& scene, const VehicleRig& rig, const LidarModel& model, double t_s,
                             const Eigen::Vector3d& p, bool moving_blocker, const CoverageOptions& opt,
                             QueryScratch* scratch) {
  if (model.elevation_deg.empty() || !(opt.step_s > 0.0)) return false;
  const auto mm = std::minmax_element(model.elevation_deg.begin(), model.elevation_deg.end());
  const double el_lo = *mm.first * 3.141592653589793 / 180.0, el_hi = *mm.second * 3.141592653589793 / 180.0;
  const int n = moving_blocker ? 0 : static_cast<int>(std::floor(opt.window_s / opt.step_s + 1e-9));
  for (int k = 0; k <= n; ++k) {
    const double tk = t_s - k * opt.step_s;
    if (tk < 0.0) break;
    const BodyPose bp = scene.ego.pose(tk);
    const Eigen::Vector3d o = bp.pos_enu_m + bp.q_enu_body * rig.lidar_in_body_m;
    const Eigen::Vector3d d = p - o;
    const double r = d.norm();
    if (!(r >= model.min_range_m && r <= model.max_range_m)) continue;
    const Eigen::Vector3d u = d / r;
    const Eigen::Vector3d u_l = (bp.q_enu_body * rig.q_body_lidar).conjugate() * u;
    const double el = std::asin(std::clamp(u_l.z(), -1.0, 1.0));
    if (el < el_lo || el > el_hi) continue;
    RayHit hit;
    if (!scene.first_hit(o, u, r + opt.tolerance_m, scene.buses_at(tk), scratch, &hit)) continue;
    if (hit.t >= r - opt.tolerance_m) return true;
  }
  return false;
}

}  // namespace skyray::sim
