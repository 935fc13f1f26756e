#include "ports/sim/city_builder.hpp"

#include <algorithm>
#include <cmath>

#include "ports/sim/ccd_intersect.hpp"
#include "ports/sim/sim_rng.hpp"

namespace skyray::sim {
namespace {

constexpr double kPi = 3.141592653589793;
constexpr double kLaneWidth_m = 3.3;    // Hong Kong TD design manual, urban trunk road lane
constexpr double kSidewalk_m = 3.0;
constexpr double kCornerRadius_m = 10.0;

// Street centre lines x = xs[i] and y = ys[j], each with its own width.
struct StreetGrid {
  std::vector<double> xs, ys, wx, wy;
};

std::vector<double> street_positions(SimRng& rng, const PresetParams& p, double extent_m, std::vector<double>* widths) {
  std::vector<double> pos;
  double x = -220.0;
  while (x < extent_m + 220.0) {
    pos.push_back(x);
    widths->push_back(rng.uniform(p.street_min_m, p.street_max_m));
    x += rng.uniform(p.block_min_m, p.block_max_m) + widths->back();
  }
  return pos;
}

int nearest_index(const std::vector<double>& v, double x) {
  int best = 0;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (std::fabs(v[i] - x) < std::fabs(v[static_cast<std::size_t>(best)] - x)) best = static_cast<int>(i);
  return best;
}

void add_prism(Scene* s, std::vector<Eigen::Vector2d> fp, double z0, double z1, ObjectKind kind, bool reflective) {
  ConvexPrism p;
  p.footprint = std::move(fp);
  p.z_bottom_m = z0;
  p.z_top_m = z1;
  p.kind = kind;
  p.reflective = reflective;
  p.id = static_cast<int>(s->statics.size());
  s->statics.push_back(std::move(p));
}

// Lot [x0,x1]x[y0,y1] -> a building footprint inside it: a box turned by a
// few degrees, or a box with chamfered corners (convex octagon).
std::vector<Eigen::Vector2d> building_footprint(SimRng& rng, double x0, double x1, double y0, double y1) {
  const Eigen::Vector2d c(0.5 * (x0 + x1), 0.5 * (y0 + y1));
  const double gap = rng.uniform(0.3, 1.5);
  double w = (x1 - x0) - 2 * gap, h = (y1 - y0) - 2 * gap;
  const double yaw = rng.uniform(-4.0, 4.0) * kPi / 180.0;
  // Shrink so the turned box still fits the lot.
  const double cs = std::cos(yaw), sn = std::fabs(std::sin(yaw));
  const double scale = std::min((x1 - x0 - 2 * gap) / (w * cs + h * sn), (y1 - y0 - 2 * gap) / (w * sn + h * cs));
  w *= scale;
  h *= scale;
  if (rng.bernoulli(0.3)) {
    const double ch = std::min(w, h) * rng.uniform(0.1, 0.25);
    const double hw = 0.5 * w, hh = 0.5 * h;
    std::vector<Eigen::Vector2d> local = {{-hw + ch, -hh}, {hw - ch, -hh}, {hw, -hh + ch}, {hw, hh - ch},
                                          {hw - ch, hh},   {-hw + ch, hh}, {-hw, hh - ch}, {-hw, -hh + ch}};
    for (Eigen::Vector2d& v : local) v = c + Eigen::Vector2d(cs * v.x() - std::sin(yaw) * v.y(), std::sin(yaw) * v.x() + cs * v.y());
    return local;
  }
  return box_footprint(c, w, h, yaw);
}

std::vector<Eigen::Vector2d> route_corners(RouteShape shape, const StreetGrid& g, double need_m, int* ix0, int* iy0) {
  const double x0 = g.xs[static_cast<std::size_t>(*ix0)], y0 = g.ys[static_cast<std::size_t>(*iy0)];
  switch (shape) {
    case RouteShape::kStraight:
      return {{x0, y0}, {x0 + need_m, y0}};
    case RouteShape::kLShape: {
      const int k = nearest_index(g.xs, x0 + 0.5 * need_m);
      const double xk = g.xs[static_cast<std::size_t>(k)];
      return {{x0, y0}, {xk, y0}, {xk, y0 + need_m - (xk - x0)}};
    }
    case RouteShape::kLoop: {
      const int kx = std::max(*ix0 + 1, nearest_index(g.xs, x0 + 260.0));
      const int ky = std::max(*iy0 + 1, nearest_index(g.ys, y0 + 200.0));
      const double xk = g.xs[static_cast<std::size_t>(kx)], yk = g.ys[static_cast<std::size_t>(ky)];
      return {{x0, y0}, {xk, y0}, {xk, yk}, {x0, yk}};
    }
  }
  return {};
}

// Distance from point to the polyline (open or closed).
double distance_to_route(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& c, bool closed) {
  double best = 1e18;
  const std::size_t n = c.size();
  for (std::size_t i = 0; i + 1 < n + (closed ? 1 : 0); ++i) {
    const Eigen::Vector2d a = c[i], b = c[(i + 1) % n];
    const Eigen::Vector2d ab = b - a;
    const double f = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a + f * ab - p).norm());
  }
  return best;
}

}  // namespace

bool preset_by_name(const std::string& name, PresetParams* out) {
  PresetParams p;
  p.name = name;
  if (name == "open") {
    p.buildings = false;
    p.trees = p.poles = p.gantry = false;
    p.buses_per_km = 0.0;
    p.route = RouteShape::kLShape;
  } else if (name == "medium") {
    p.height_min_m = 15.0;
    p.height_max_m = 60.0;
    p.street_min_m = 20.0;
    p.street_max_m = 30.0;
    p.buses_per_km = 6.0;
    p.follow_share = 0.15;
    p.route = RouteShape::kLShape;
  } else if (name == "deep") {
    p.height_min_m = 40.0;
    p.height_max_m = 150.0;
    p.street_min_m = 10.0;
    p.street_max_m = 15.0;
    p.block_min_m = 50.0;
    p.block_max_m = 90.0;
    p.lot_min_m = 12.0;
    p.lot_max_m = 28.0;
    p.buses_per_km = 10.0;
    p.follow_share = 0.45;
    p.route = RouteShape::kLoop;
  } else if (name == "bus") {
    // Only buses block: no buildings, trees, poles or gantries.
    p.buildings = false;
    p.trees = p.poles = p.gantry = false;
    p.street_min_m = 20.0;
    p.street_max_m = 24.0;
    p.buses_per_km = 25.0;
    p.follow_share = 0.6;
    p.route = RouteShape::kStraight;
  } else {
    return false;
  }
  *out = p;
  return true;
}

Scene build_city(const PresetParams& preset, std::uint64_t seed, double duration_s) {
  SimRng rng(seed, Stream::kScene);
  Scene scene;
  const double need_m = preset.max_speed_mps * duration_s + 60.0;
  StreetGrid g;
  const double extent = preset.route == RouteShape::kLoop ? 500.0 : need_m;
  g.xs = street_positions(rng, preset, extent, &g.wx);
  g.ys = street_positions(rng, preset, extent, &g.wy);
  int ix0 = nearest_index(g.xs, 0.0), iy0 = nearest_index(g.ys, 0.0);
  const std::vector<Eigen::Vector2d> corners = route_corners(preset.route, g, need_m, &ix0, &iy0);
  const bool closed = preset.route == RouteShape::kLoop;
  const RoutePath path(corners, closed, kCornerRadius_m);

  // Route streets: the ego drives in the lane next to the centre line on the
  // left (Hong Kong drives on the left). Narrow streets have one lane per way.
  const double route_w = std::min(g.wx[static_cast<std::size_t>(ix0)], g.wy[static_cast<std::size_t>(iy0)]);
  const int lanes = route_w >= 2 * (2 * kLaneWidth_m) ? 2 : 1;
  const double lane_w = std::min(kLaneWidth_m, 0.5 * route_w / lanes);
  TrajectoryParams tp;
  tp.duration_s = duration_s;
  tp.min_speed_mps = preset.min_speed_mps;
  tp.max_speed_mps = preset.max_speed_mps;
  tp.lane_offset_m = 0.5 * lane_w;
  tp.stops = preset.stops;
  scene.ego = Trajectory(path, tp, seed);

  const double keep_m = 180.0;  // build objects this close to the route only

  if (preset.buildings) {
    for (std::size_t i = 0; i + 1 < g.xs.size(); ++i) {
      for (std::size_t j = 0; j + 1 < g.ys.size(); ++j) {
        const double bx0 = g.xs[i] + 0.5 * g.wx[i] + kSidewalk_m, bx1 = g.xs[i + 1] - 0.5 * g.wx[i + 1] - kSidewalk_m;
        const double by0 = g.ys[j] + 0.5 * g.wy[j] + kSidewalk_m, by1 = g.ys[j + 1] - 0.5 * g.wy[j + 1] - kSidewalk_m;
        const Eigen::Vector2d centre(0.5 * (bx0 + bx1), 0.5 * (by0 + by1));
        const double half_diag = 0.5 * std::hypot(bx1 - bx0, by1 - by0);
        if (distance_to_route(centre, corners, closed) > keep_m + half_diag) continue;
        // Perimeter lots facing the streets: split each block into two rows
        // along y, each row into lots along x.
        const int rows = (by1 - by0) > 45.0 ? 2 : 1;
        for (int r = 0; r < rows; ++r) {
          const double ry0 = by0 + (by1 - by0) * r / rows, ry1 = by0 + (by1 - by0) * (r + 1) / rows;
          double x = bx0;
          while (x < bx1 - 4.0) {
            double x_end = std::min(bx1, x + rng.uniform(preset.lot_min_m, preset.lot_max_m));
            if (bx1 - x_end < preset.lot_min_m * 0.5) x_end = bx1;
            const double height = rng.uniform(preset.height_min_m, preset.height_max_m);
            add_prism(&scene, building_footprint(rng, x, x_end, ry0, ry1), 0.0, height, ObjectKind::kBuilding, true);
            x = x_end;
          }
        }
      }
    }
  }

  // Street furniture along the route's two curbs.
  const double len = path.length_m();
  const double curb = 0.5 * route_w;
  const std::size_t n_buildings = scene.statics.size();
  auto clear_of_buildings = [&](const ConvexPrism& p) {
    for (std::size_t k = 0; k < n_buildings; ++k)
      if (prisms_intersect(p, scene.statics[k])) return false;
    return true;
  };
  if (preset.poles) {
    for (double s = rng.uniform(5, 25); s < len; s += rng.uniform(25.0, 40.0)) {
      for (int side = -1; side <= 1; side += 2) {
        const PathPose pp = path.at(s, side * (curb + 0.6));
        add_prism(&scene, box_footprint(pp.pos_m, 0.25, 0.25, pp.yaw_rad), 0.0, rng.uniform(7.0, 10.0),
                  ObjectKind::kPole, false);
      }
    }
  }
  if (preset.trees) {
    for (double s = rng.uniform(3, 15); s < len; s += rng.uniform(12.0, 30.0)) {
      const int side = rng.bernoulli(0.5) ? 1 : -1;
      const PathPose pp = path.at(s, side * (curb + 1.5));
      ConvexPrism crown;
      crown.footprint = regular_footprint(pp.pos_m, rng.uniform(1.5, 2.8), 8);
      crown.z_bottom_m = rng.uniform(2.5, 3.5);
      crown.z_top_m = crown.z_bottom_m + rng.uniform(3.0, 5.0);
      if (!clear_of_buildings(crown)) continue;
      add_prism(&scene, box_footprint(pp.pos_m, 0.35, 0.35, 0.0), 0.0, crown.z_bottom_m, ObjectKind::kTreeTrunk, false);
      add_prism(&scene, crown.footprint, crown.z_bottom_m, crown.z_top_m, ObjectKind::kTreeCrown, false);
    }
  }
  if (preset.gantry) {
    for (double s = rng.uniform(60, 150); s < len; s += rng.uniform(350.0, 600.0)) {
      const PathPose pp = path.at(s);
      for (int side = -1; side <= 1; side += 2) {
        const PathPose post = path.at(s, side * (curb + 0.5));
        add_prism(&scene, box_footprint(post.pos_m, 0.5, 0.5, pp.yaw_rad), 0.0, 7.2, ObjectKind::kGantry, false);
      }
      // Beam across the street: 1 m along the road, spans curb to curb.
      add_prism(&scene, box_footprint(pp.pos_m, 1.0, 2 * curb + 1.5, pp.yaw_rad), 5.5, 7.2, ObjectKind::kGantry,
                false);
    }
  }

  // Buses: free-running ones in the curb lane and the opposite lanes, and
  // (follow_share) stretches with a bus just ahead in the ego lane.
  const int n_free = static_cast<int>(std::round(preset.buses_per_km * len / 1000.0));
  for (int k = 0; k < n_free; ++k) {
    BusTrack b;
    const int lane_choice = rng.uniform_int(0, lanes == 2 ? 2 : 0);
    if (lane_choice == 1) {
      b.direction = 1;
      b.lateral_m = 1.5 * lane_w;  // curb lane, same direction
    } else {
      b.direction = -1;
      b.lateral_m = -(lane_choice == 2 ? 1.5 : 0.5) * lane_w;
    }
    b.s0_m = rng.uniform(0.0, len);
    b.speed_mps = rng.uniform(3.0, 9.0);
    scene.buses.push_back(b);
  }
  if (preset.follow_share > 0.0) {
    // Windows of 20-60 s; their total is about follow_share of the drive.
    double t = rng.uniform(2.0, 15.0);
    BusTrack b;
    b.follows_ego = true;
    b.direction = 1;
    b.lateral_m = 0.5 * lane_w;
    b.gap_m = rng.uniform(11.0, 15.0);  // centre-to-centre: 6 m half bus + car nose + 3-7 m gap
    while (t < duration_s) {
      const double w = rng.uniform(20.0, 60.0);
      b.windows_s.emplace_back(t, t + w);
      t += w + w * (1.0 - preset.follow_share) / preset.follow_share * rng.uniform(0.6, 1.4);
    }
    scene.buses.push_back(b);
  }
  scene.build_index();
  return scene;
}

}  // namespace skyray::sim
