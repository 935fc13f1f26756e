#include "ports/sim/convex_prism.hpp"

#include <cmath>
#include <limits>

namespace skyray::sim {

const char* object_kind_name(ObjectKind k) {
  switch (k) {
    case ObjectKind::kBuilding: return "building";
    case ObjectKind::kBus: return "bus";
    case ObjectKind::kPole: return "pole";
    case ObjectKind::kTreeTrunk: return "tree_trunk";
    case ObjectKind::kTreeCrown: return "tree_crown";
    case ObjectKind::kGantry: return "gantry";
    case ObjectKind::kGround: return "ground";
  }
  return "unknown";
}

FacePlane side_face_plane(const ConvexPrism& p, int face) {
  const int n = p.vertex_count();
  const Eigen::Vector2d& a = p.footprint[static_cast<std::size_t>(face)];
  const Eigen::Vector2d& b = p.footprint[static_cast<std::size_t>((face + 1) % n)];
  const Eigen::Vector2d e = b - a;
  // For a CCW polygon the outward normal of edge a->b is the edge turned clockwise.
  Eigen::Vector2d n2(e.y(), -e.x());
  n2.normalize();
  FacePlane fp;
  fp.normal = Eigen::Vector3d(n2.x(), n2.y(), 0.0);
  fp.offset_m = n2.dot(a);
  return fp;
}

void ConvexPrism::cache_planes() {
  plane_cache.clear();
  for (int i = 0; i < vertex_count(); ++i) {
    const FacePlane fp = side_face_plane(*this, i);
    plane_cache.emplace_back(fp.normal.x(), fp.normal.y(), fp.offset_m);
  }
}

bool clip_ray(const ConvexPrism& p, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_min,
              double t_max, double* t_enter_out, int* face_out) {
  double t0 = t_min;
  double t1 = t_max;
  int face = -1;
  const int n = p.vertex_count();
  // Each half-space n.x <= d restricts t by n.(o + t u) <= d.
  auto clip = [&](const Eigen::Vector3d& nrm, double d, int idx) -> bool {
    const double denom = nrm.dot(dir);
    const double num = d - nrm.dot(origin);
    if (denom == 0.0) return num >= 0.0;
    const double t = num / denom;
    if (denom < 0.0) {
      if (t > t0) {
        t0 = t;
        face = idx;
      }
    } else if (t < t1) {
      t1 = t;
    }
    return t0 <= t1;
  };
  if (static_cast<int>(p.plane_cache.size()) == n) {
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d& c = p.plane_cache[static_cast<std::size_t>(i)];
      if (!clip(Eigen::Vector3d(c.x(), c.y(), 0.0), c.z(), i)) return false;
    }
  } else {
    for (int i = 0; i < n; ++i) {
      const FacePlane fp = side_face_plane(p, i);
      if (!clip(fp.normal, fp.offset_m, i)) return false;
    }
  }
  if (!clip(Eigen::Vector3d(0, 0, 1), p.z_top_m, n)) return false;
  if (!clip(Eigen::Vector3d(0, 0, -1), -p.z_bottom_m, n + 1)) return false;
  if (t_enter_out != nullptr) *t_enter_out = t0;
  if (face_out != nullptr) *face_out = face;
  return true;
}

bool side_face_contains(const ConvexPrism& p, int face, const Eigen::Vector3d& point, double tol_m) {
  const int n = p.vertex_count();
  const Eigen::Vector2d& a = p.footprint[static_cast<std::size_t>(face)];
  const Eigen::Vector2d& b = p.footprint[static_cast<std::size_t>((face + 1) % n)];
  const Eigen::Vector2d e = b - a;
  const double len = e.norm();
  const double along = (point.head<2>() - a).dot(e) / len;
  if (along < -tol_m || along > len + tol_m) return false;
  return point.z() >= p.z_bottom_m - tol_m && point.z() <= p.z_top_m + tol_m;
}

Eigen::Vector3d prism_support(const ConvexPrism& p, const Eigen::Vector3d& d) {
  double best = -std::numeric_limits<double>::infinity();
  Eigen::Vector2d v = p.footprint.front();
  for (const Eigen::Vector2d& q : p.footprint) {
    const double s = q.x() * d.x() + q.y() * d.y();
    if (s > best) {
      best = s;
      v = q;
    }
  }
  return Eigen::Vector3d(v.x(), v.y(), d.z() > 0.0 ? p.z_top_m : p.z_bottom_m);
}

std::vector<Eigen::Vector2d> box_footprint(const Eigen::Vector2d& centre, double length_m, double width_m,
                                           double yaw_rad) {
  const Eigen::Vector2d ax(std::cos(yaw_rad), std::sin(yaw_rad));
  const Eigen::Vector2d ay(-ax.y(), ax.x());
  const double hl = 0.5 * length_m;
  const double hw = 0.5 * width_m;
  return {centre - hl * ax - hw * ay, centre + hl * ax - hw * ay, centre + hl * ax + hw * ay,
          centre - hl * ax + hw * ay};
}

std::vector<Eigen::Vector2d> regular_footprint(const Eigen::Vector2d& centre, double radius_m, int n) {
  std::vector<Eigen::Vector2d> v;
  v.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * 3.141592653589793 * i / n;
    v.emplace_back(centre + radius_m * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  return v;
}

void footprint_bounds(const ConvexPrism& p, Eigen::Vector2d* lo, Eigen::Vector2d* hi) {
  *lo = p.footprint.front();
  *hi = p.footprint.front();
  for (const Eigen::Vector2d& q : p.footprint) {
    *lo = lo->cwiseMin(q);
    *hi = hi->cwiseMax(q);
  }
}

}  // namespace skyray::sim
