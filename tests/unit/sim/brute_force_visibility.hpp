// An independent, deliberately naive visibility oracle for the tests: no
// grid, no libccd, no mirror image. Every object is clipped exactly against
// the full segment, and reflections are found from the law of reflection for
// a plane wave (reflected direction w = u - 2 (u.n) n), and the delay is the
// path length through that point. It shares only ConvexPrism's data and clip with the
// code under test.
#pragma once
#include <cmath>
#include <limits>
#include <vector>

#include "ports/sim/convex_prism.hpp"

namespace skyray::sim::test {

struct BruteForceResult {
  int kind = 3;  // 0 los, 1 reflected, 2 diffracted, 3 blocked (PathKind order)
  double delay_m = 0.0;
  double block_height_m = std::numeric_limits<double>::quiet_NaN();
};

inline bool bf_blocked(const std::vector<const ConvexPrism*>& objs, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                       int exclude_id) {
  const Eigen::Vector3d d = b - a;
  const double len = d.norm();
  const Eigen::Vector3d u = d / len;
  for (const ConvexPrism* o : objs) {
    if (o->id == exclude_id) continue;
    if (clip_ray(*o, a, u, 0.0, len, nullptr, nullptr)) return true;
  }
  return false;
}

// Bounding-box distance rule for reflector candidates (the simulator's
// documented 300 m radius), re-implemented.
inline bool within_radius(const ConvexPrism& o, const Eigen::Vector3d& a, double r) {
  double lox = 1e300, loy = 1e300, hix = -1e300, hiy = -1e300;
  for (const Eigen::Vector2d& v : o.footprint) {
    lox = std::min(lox, v.x());
    loy = std::min(loy, v.y());
    hix = std::max(hix, v.x());
    hiy = std::max(hiy, v.y());
  }
  const double dx = std::max({lox - a.x(), 0.0, a.x() - hix});
  const double dy = std::max({loy - a.y(), 0.0, a.y() - hiy});
  return std::hypot(dx, dy) <= r;
}

/// statics: every static object; buses: bus bodies at the epoch.
inline BruteForceResult brute_force_trace(const std::vector<ConvexPrism>& statics, const std::vector<ConvexPrism>& buses,
                                          const Eigen::Vector3d& a, const Eigen::Vector3d& s, double radius_m,
                                          double edge_m) {
  std::vector<const ConvexPrism*> objs;
  for (const ConvexPrism& o : statics) objs.push_back(&o);
  for (const ConvexPrism& o : buses) objs.push_back(&o);
  BruteForceResult r;
  const Eigen::Vector3d u = (s - a).normalized();
  if (u.z() <= 0.0) return r;
  if (!bf_blocked(objs, a, s, -1)) {
    r.kind = 0;
    return r;
  }
  double t_first = 1e300;
  const ConvexPrism* first = nullptr;
  for (const ConvexPrism* o : objs) {
    double t = 0;
    if (clip_ray(*o, a, u, 0.0, (s - a).norm(), &t, nullptr) && t < t_first) {
      t_first = t;
      first = o;
    }
  }
  r.block_height_m = t_first * u.z();
  double best = 1e300;
  for (const ConvexPrism* o : objs) {
    if (!o->reflective) continue;
    if (o->kind != ObjectKind::kBus && !within_radius(*o, a, radius_m)) continue;
    const int n = o->vertex_count();
    for (int f = 0; f < n; ++f) {
      const Eigen::Vector2d p0 = o->footprint[static_cast<std::size_t>(f)];
      const Eigen::Vector2d p1 = o->footprint[static_cast<std::size_t>((f + 1) % n)];
      const Eigen::Vector2d e = p1 - p0;
      const Eigen::Vector3d nrm = Eigen::Vector3d(e.y(), -e.x(), 0.0).normalized();
      const double dist = nrm.dot(a - Eigen::Vector3d(p0.x(), p0.y(), 0.0));
      const double cosi = nrm.dot(u);
      if (dist <= 1e-3 || cosi <= 0.0) continue;
      const Eigen::Vector3d w = u - 2.0 * cosi * nrm;  // direction from antenna to the wall
      const Eigen::Vector3d rp = a + (dist / cosi) * w;
      const double along = (rp.head<2>() - p0).dot(e) / e.squaredNorm();
      if (along < 0.0 || along > 1.0 || rp.z() < o->z_bottom_m || rp.z() > o->z_top_m) continue;
      if (bf_blocked(objs, a, rp, o->id)) continue;
      if (bf_blocked(objs, rp, s, o->id)) continue;
      // Path length through the plane-wave reflection point: by Fermat's
      // principle it is stationary there, so the small shift of the point
      // for a satellite at finite range changes the length only to 2nd order.
      best = std::min(best, (s - rp).norm() + (rp - a).norm() - (s - a).norm());
    }
  }
  if (best < 1e299) {
    r.kind = 1;
    r.delay_m = best;
    return r;
  }
  if (first != nullptr) {
    const Eigen::Vector3d entry = a + t_first * u;
    const double under = first->z_top_m - entry.z();
    if (under >= 0.0 && under < edge_m) {
      const Eigen::Vector3d edge(entry.x(), entry.y(), first->z_top_m + 0.05);
      if (!bf_blocked(objs, a, edge, first->id) && !bf_blocked(objs, edge, s, first->id)) {
        r.kind = 2;
        r.delay_m = (edge - a).norm() + (s - edge).norm() - (s - a).norm();
      }
    }
  }
  return r;
}

}  // namespace skyray::sim::test
