#include "ports/sim/scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ports/sim/ccd_intersect.hpp"

namespace skyray::sim {

void Scene::build_index(double cell_m) {
  cell_m_ = cell_m;
  Eigen::Vector2d lo(0, 0), hi(1, 1);
  bool first = true;
  max_height_m_ = kBusHeight_m;
  for (ConvexPrism& p : statics) p.cache_planes();
  for (const ConvexPrism& p : statics) {
    Eigen::Vector2d a, b;
    footprint_bounds(p, &a, &b);
    lo = first ? a : lo.cwiseMin(a);
    hi = first ? b : hi.cwiseMax(b);
    first = false;
    max_height_m_ = std::max(max_height_m_, p.z_top_m);
  }
  grid_lo_ = lo - Eigen::Vector2d(1, 1);
  nx_ = static_cast<int>(std::ceil((hi.x() - grid_lo_.x() + 1) / cell_m)) + 1;
  ny_ = static_cast<int>(std::ceil((hi.y() - grid_lo_.y() + 1) / cell_m)) + 1;
  const auto ncell = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  std::vector<std::vector<int>> cells(ncell);
  cell_max_h_.assign(ncell, -1.0);
  for (std::size_t k = 0; k < statics.size(); ++k) {
    Eigen::Vector2d a, b;
    footprint_bounds(statics[k], &a, &b);
    const int x0 = static_cast<int>((a.x() - grid_lo_.x()) / cell_m), x1 = static_cast<int>((b.x() - grid_lo_.x()) / cell_m);
    const int y0 = static_cast<int>((a.y() - grid_lo_.y()) / cell_m), y1 = static_cast<int>((b.y() - grid_lo_.y()) / cell_m);
    for (int ix = x0; ix <= x1; ++ix)
      for (int iy = y0; iy <= y1; ++iy) {
        const auto c = static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(ix);
        cells[c].push_back(static_cast<int>(k));
        cell_max_h_[c] = std::max(cell_max_h_[c], statics[k].z_top_m);
      }
  }
  cell_start_.assign(ncell + 1, 0);
  cell_items_.clear();
  for (std::size_t c = 0; c < ncell; ++c) {
    cell_start_[c] = static_cast<int>(cell_items_.size());
    cell_items_.insert(cell_items_.end(), cells[c].begin(), cells[c].end());
  }
  cell_start_[ncell] = static_cast<int>(cell_items_.size());
}

void Scene::make_scratch(QueryScratch* s) const {
  s->stamp.assign(statics.size(), 0u);
  s->counter = 0;
}

std::vector<ConvexPrism> Scene::buses_at(double t_s) const {
  std::vector<ConvexPrism> out;
  const double len = ego.path().length_m();
  for (std::size_t k = 0; k < buses.size(); ++k) {
    const BusTrack& b = buses[k];
    double s = 0.0;
    if (b.follows_ego) {
      bool active = false;
      for (const Eigen::Vector2d& w : b.windows_s) active = active || (t_s >= w.x() && t_s <= w.y());
      if (!active) continue;
      s = ego.s_at(t_s) + b.gap_m;
    } else {
      s = std::fmod(b.s0_m + b.direction * b.speed_mps * t_s, len);
      if (s < 0) s += len;
    }
    if (!ego.path().closed() && (s < 0.0 || s > len)) continue;
    const PathPose pp = ego.path().at(s, b.lateral_m);
    const double yaw = b.direction > 0 ? pp.yaw_rad : pp.yaw_rad + 3.141592653589793;
    ConvexPrism p;
    p.footprint = box_footprint(pp.pos_m, kBusLength_m, kBusWidth_m, yaw);
    p.z_bottom_m = 0.0;
    p.z_top_m = kBusHeight_m;
    p.kind = ObjectKind::kBus;
    p.reflective = true;
    p.id = bus_id_base() + static_cast<int>(k);
    p.cache_planes();
    out.push_back(std::move(p));
  }
  return out;
}

// 2-D DDA over the grid cells crossed by the ray's ground projection
// (Amanatides & Woo 1987). visit(object_index, t_cell_exit) returns the
// current best t; traversal stops once the best hit lies before the cell exit.
template <typename Visit>
void Scene::traverse(const Eigen::Vector3d& o, const Eigen::Vector3d& u, double t_max, QueryScratch* scratch,
                     Visit&& visit) const {
  if (nx_ == 0 || statics.empty()) return;
  ++scratch->counter;
  if (scratch->counter == 0) {
    std::fill(scratch->stamp.begin(), scratch->stamp.end(), 0u);
    scratch->counter = 1;
  }
  const double inf = std::numeric_limits<double>::infinity();
  const Eigen::Vector2d hi = grid_lo_ + cell_m_ * Eigen::Vector2d(nx_, ny_);
  double t0 = 0.0, t1 = t_max;
  for (int a = 0; a < 2; ++a) {
    if (std::fabs(u[a]) < 1e-15) {
      if (o[a] < grid_lo_[a] || o[a] >= hi[a]) return;
      continue;
    }
    double ta = (grid_lo_[a] - o[a]) / u[a], tb = (hi[a] - o[a]) / u[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t0 > t1) return;
  const Eigen::Vector2d p0 = o.head<2>() + t0 * u.head<2>();
  int ix = std::clamp(static_cast<int>((p0.x() - grid_lo_.x()) / cell_m_), 0, nx_ - 1);
  int iy = std::clamp(static_cast<int>((p0.y() - grid_lo_.y()) / cell_m_), 0, ny_ - 1);
  const int sx = u.x() > 0 ? 1 : -1, sy = u.y() > 0 ? 1 : -1;
  auto next_boundary = [&](int a, int i, int step) {
    if (std::fabs(u[a]) < 1e-15) return inf;
    const double edge = grid_lo_[a] + cell_m_ * (step > 0 ? i + 1 : i);
    return (edge - o[a]) / u[a];
  };
  double tmx = next_boundary(0, ix, sx), tmy = next_boundary(1, iy, sy);
  const double dtx = std::fabs(u.x()) < 1e-15 ? inf : cell_m_ / std::fabs(u.x());
  const double dty = std::fabs(u.y()) < 1e-15 ? inf : cell_m_ / std::fabs(u.y());
  double t_in = t0;
  double best = t1;
  while (true) {
    const double t_out = std::min(std::min(tmx, tmy), t1);
    const auto c = static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(ix);
    // Skip cells whose tallest object lies below the ray there.
    const double z_low = std::min(o.z() + u.z() * t_in, o.z() + u.z() * t_out);
    if (z_low <= cell_max_h_[c]) {
      for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
        const auto obj = static_cast<std::size_t>(cell_items_[static_cast<std::size_t>(k)]);
        if (scratch->stamp[obj] == scratch->counter) continue;
        scratch->stamp[obj] = scratch->counter;
        best = visit(cell_items_[static_cast<std::size_t>(k)]);
      }
    }
    if (best <= t_out || t_out >= t1) return;
    if (u.z() > 0 && o.z() + u.z() * t_out > max_height_m_) return;
    if (tmx < tmy) {
      ix += sx;
      t_in = tmx;
      tmx += dtx;
    } else {
      iy += sy;
      t_in = tmy;
      tmy += dty;
    }
    if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return;
  }
}

bool Scene::first_hit(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_max,
                      const std::vector<ConvexPrism>& dynamic, QueryScratch* scratch, RayHit* hit) const {
  double best = t_max;
  bool found = false;
  RayHit h;
  if (dir.z() < 0.0) {
    const double tg = -origin.z() / dir.z();
    if (tg > 0.0 && tg <= best) {
      best = tg;
      found = true;
      h = RayHit{tg, nullptr, -1, ObjectKind::kGround};
    }
  }
  for (const ConvexPrism& d : dynamic) {
    double t = 0.0;
    int f = -1;
    if (clip_ray(d, origin, dir, 0.0, best, &t, &f) && t > 0.0) {
      best = t;
      found = true;
      h = RayHit{t, &d, f, d.kind};
    }
  }
  traverse(origin, dir, best, scratch, [&](int k) {
    const ConvexPrism& p = statics[static_cast<std::size_t>(k)];
    double t = 0.0;
    int f = -1;
    if (clip_ray(p, origin, dir, 0.0, best, &t, &f) && t > 0.0) {
      best = t;
      found = true;
      h = RayHit{t, &p, f, p.kind};
    }
    return best;
  });
  if (found) *hit = h;
  return found;
}

namespace {
// libccd works best on short, well-scaled segments: trim a-b to the
// prism's height slab first (exact), then let GJK decide.
bool trimmed_gjk(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const ConvexPrism& p) {
  const Eigen::Vector3d d = b - a;
  double t0 = 0.0, t1 = 1.0;
  const double lo = p.z_bottom_m - 1e-6, hi = p.z_top_m + 1e-6;
  if (std::fabs(d.z()) < 1e-12) {
    if (a.z() < lo || a.z() > hi) return false;
  } else {
    double ta = (lo - a.z()) / d.z(), tb = (hi - a.z()) / d.z();
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return segment_intersects_prism(a + t0 * d, a + t1 * d, p);
}
}  // namespace

bool Scene::segment_blocked(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            const std::vector<ConvexPrism>& dynamic, int exclude_id, QueryScratch* scratch) const {
  for (const ConvexPrism& d : dynamic)
    if (d.id != exclude_id && trimmed_gjk(a, b, d)) return true;
  const Eigen::Vector3d ab = b - a;
  const double len = ab.norm();
  if (len <= 0.0) return false;
  const Eigen::Vector3d u = ab / len;
  bool blocked = false;
  traverse(a, u, len, scratch, [&](int k) {
    if (!blocked && k != exclude_id && trimmed_gjk(a, b, statics[static_cast<std::size_t>(k)])) blocked = true;
    return blocked ? -1.0 : len;
  });
  return blocked;
}

void Scene::objects_near(const Eigen::Vector2d& p, double radius_m, std::vector<int>* out) const {
  out->clear();
  for (std::size_t k = 0; k < statics.size(); ++k) {
    Eigen::Vector2d a, b;
    footprint_bounds(statics[k], &a, &b);
    const Eigen::Vector2d q = p.cwiseMax(a).cwiseMin(b);
    if ((q - p).norm() <= radius_m) out->push_back(static_cast<int>(k));
  }
}

}  // namespace skyray::sim
