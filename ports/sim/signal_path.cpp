#include "ports/sim/signal_path.hpp"

#include <cmath>
#include <limits>

namespace skyray::sim {

const char* path_kind_name(PathKind k) {
  switch (k) {
    case PathKind::kLos: return "los";
    case PathKind::kReflected: return "reflected";
    case PathKind::kDiffracted: return "diffracted";
    case PathKind::kBlocked: return "blocked";
  }
  return "unknown";
}

namespace {

// End of a ray leaving the scene: where it climbs above every object, capped.
Eigen::Vector3d ray_exit(const Scene& scene, const Eigen::Vector3d& from, const Eigen::Vector3d& u) {
  double len = 5000.0;
  if (u.z() > 1e-6) len = std::min(len, (scene.max_height_m() + 1.0 - from.z()) / u.z());
  return from + std::max(len, 1.0) * u;
}

const ConvexPrism* object_by_id(const Scene& scene, const std::vector<ConvexPrism>& dynamic, int id) {
  if (id >= 0 && id < static_cast<int>(scene.statics.size())) return &scene.statics[static_cast<std::size_t>(id)];
  for (const ConvexPrism& d : dynamic)
    if (d.id == id) return &d;
  return nullptr;
}

void try_faces(const Scene& scene, const std::vector<ConvexPrism>& dynamic, const ConvexPrism& obj,
               const Eigen::Vector3d& a, const Eigen::Vector3d& s, QueryScratch* scratch, SignalPath* best) {
  const double direct = (s - a).norm();
  for (int f = 0; f < obj.vertex_count(); ++f) {
    const FacePlane fp = side_face_plane(obj, f);
    const double da = fp.normal.dot(a) - fp.offset_m;   // antenna in front of the face
    const double ds = fp.normal.dot(s) - fp.offset_m;   // satellite in front of the face
    if (da <= 1e-3 || ds <= 0.0) continue;
    const Eigen::Vector3d mirror = a - 2.0 * da * fp.normal;
    const double delay = (s - mirror).norm() - direct;
    if (best->kind == PathKind::kReflected && delay >= best->delay_m) continue;
    // Mirror->satellite line crosses the plane at parameter da / (da + ds).
    const Eigen::Vector3d r = mirror + (da / (da + ds)) * (s - mirror);
    if (!side_face_contains(obj, f, r, 0.0)) continue;
    if (scene.segment_blocked(a, r, dynamic, obj.id, scratch)) continue;
    const Eigen::Vector3d u_rs = (s - r).normalized();
    if (scene.segment_blocked(r, ray_exit(scene, r, u_rs), dynamic, obj.id, scratch)) continue;
    best->kind = PathKind::kReflected;
    best->delay_m = delay;
    best->reflector_id = obj.id;
    best->reflector_face = f;
    best->reflection_point = r;
  }
}

}  // namespace

SignalPath trace_signal(const Scene& scene, const std::vector<ConvexPrism>& dynamic, const Eigen::Vector3d& antenna_enu,
                        const Eigen::Vector3d& sat_enu, const SignalPathOptions& opt, QueryScratch* scratch) {
  SignalPath out;
  out.block_height_m = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector3d u = (sat_enu - antenna_enu).normalized();
  if (u.z() <= 0.0) return out;  // below the horizon: blocked by the Earth
  const Eigen::Vector3d far = ray_exit(scene, antenna_enu, u);
  if (!scene.segment_blocked(antenna_enu, far, dynamic, -1, scratch)) {
    out.kind = PathKind::kLos;
    return out;
  }
  // Where the direct ray is first blocked (exact clip, for block_height_m).
  RayHit hit;
  const bool hit_ok = scene.first_hit(antenna_enu, u, (far - antenna_enu).norm() + 1.0, dynamic, scratch, &hit);
  if (hit_ok) {
    out.block_height_m = hit.t * u.z();
    out.blocker_id = hit.object != nullptr ? hit.object->id : -1;
    out.blocker_moving = hit.kind == ObjectKind::kBus;
    out.blocker_kind = hit.kind;
    out.block_point_enu = antenna_enu + hit.t * u;
  } else {
    out.block_height_m = 0.0;  // GJK touched a face the exact clip grazes: treat as blocked at the antenna
    out.block_point_enu = antenna_enu;
  }

  std::vector<int> near;
  scene.objects_near(antenna_enu.head<2>(), opt.reflector_radius_m, &near);
  for (int k : near) {
    const ConvexPrism& obj = scene.statics[static_cast<std::size_t>(k)];
    if (obj.reflective) try_faces(scene, dynamic, obj, antenna_enu, sat_enu, scratch, &out);
  }
  for (const ConvexPrism& d : dynamic)
    if (d.reflective) try_faces(scene, dynamic, d, antenna_enu, sat_enu, scratch, &out);
  if (out.kind == PathKind::kReflected) return out;

  // Knife-edge diffraction over the near top edge of the first blocker, when
  // the direct ray enters it less than diffraction_edge_m below its roof.
  const ConvexPrism* blocker = hit_ok ? object_by_id(scene, dynamic, out.blocker_id) : nullptr;
  if (blocker != nullptr) {
    const Eigen::Vector3d entry = antenna_enu + hit.t * u;
    const double under = blocker->z_top_m - entry.z();
    if (under >= 0.0 && under < opt.diffraction_edge_m) {
      const Eigen::Vector3d edge(entry.x(), entry.y(), blocker->z_top_m + 0.05);
      if (!scene.segment_blocked(antenna_enu, edge, dynamic, blocker->id, scratch) &&
          !scene.segment_blocked(edge, ray_exit(scene, edge, (sat_enu - edge).normalized()), dynamic, blocker->id,
                                 scratch)) {
        out.kind = PathKind::kDiffracted;
        out.delay_m = (edge - antenna_enu).norm() + (sat_enu - edge).norm() - (sat_enu - antenna_enu).norm();
        out.reflection_point = edge;
      }
    }
  }
  return out;
}

}  // namespace skyray::sim
