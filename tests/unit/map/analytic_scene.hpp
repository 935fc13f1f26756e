// Test-only analytic urban scenes: axis-aligned boxes (buildings, buses,
// poles, gantries) over a flat road z = 0, an HDL-32E-like beam pattern and
// exact ray-box intersection (slab method). Gives LiDAR frames to feed the map
// and the exact LOS/NLOS and single-reflection truth to judge it against.
// Test code: allocates freely.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <algorithm>
#include <optional>
#include <random>
#include <utility>
#include <vector>

#include "core/map/lidar_frame.hpp"

namespace skyray::test {

constexpr double kPiD = 3.14159265358979323846;
inline double deg(double d) { return d * kPiD / 180.0; }

struct Box {
  Eigen::Vector3d lo, hi;
};

inline Eigen::Vector3d enu_dir(double az_rad, double el_rad) {
  return {std::cos(el_rad) * std::sin(az_rad), std::cos(el_rad) * std::cos(az_rad), std::sin(el_rad)};
}

/// Entry distance of the ray o + t d (t > t_min) into box b, or nullopt.
inline std::optional<double> ray_box(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Box& b,
                                     double t_min = 0.0) {
  double t0 = t_min, t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::fabs(d[a]) < 1e-15) {
      if (o[a] < b.lo[a] || o[a] > b.hi[a]) return std::nullopt;
      continue;
    }
    double ta = (b.lo[a] - o[a]) / d[a], tb = (b.hi[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::nullopt;
  }
  return t0;
}

struct Scene {
  std::vector<Box> boxes;
  bool ground = true;  ///< road plane z = 0

  /// First hit distance (boxes and ground), or nullopt within max_m.
  std::optional<double> cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double max_m,
                             bool with_ground = true) const {
    double best = max_m;
    bool hit = false;
    for (const Box& b : boxes) {
      const auto t = ray_box(o, d, b, 1e-9);
      if (t && *t < best) { best = *t; hit = true; }
    }
    if (with_ground && ground && d.z() < 0.0) {
      const double t = -o.z() / d.z();
      if (t > 0.0 && t < best) { best = t; hit = true; }
    }
    return hit ? std::optional<double>(best) : std::nullopt;
  }
  /// The boxes within radius_m (horizontal) of c: speeds up scanning a long street.
  Scene near(const Eigen::Vector3d& c, double radius_m) const {
    Scene out;
    out.ground = ground;
    for (const Box& b : boxes) {
      const double dx = std::max({b.lo.x() - c.x(), 0.0, c.x() - b.hi.x()});
      const double dy = std::max({b.lo.y() - c.y(), 0.0, c.y() - b.hi.y()});
      if (dx * dx + dy * dy <= radius_m * radius_m) out.boxes.push_back(b);
    }
    return out;
  }
  /// Exact visibility of a satellite in direction u from antenna o (within d_max).
  bool blocked(const Eigen::Vector3d& o, const Eigen::Vector3d& u, double d_max = 250.0) const {
    return cast(o, u, d_max, false).has_value();
  }

  /// Single specular reflection off a vertical box face: the one with the
  /// smallest path delay among faces whose mirror geometry is valid and whose
  /// two legs are clear. Returns the delay [m] (plane wave: 2 d_perp (n.u)).
  std::optional<double> reflection_delay(const Eigen::Vector3d& o, const Eigen::Vector3d& u,
                                         Eigen::Vector3d* point = nullptr) const {
    std::optional<double> best;
    for (const Box& b : boxes) {
      for (int axis = 0; axis < 2; ++axis) {
        for (int side = 0; side < 2; ++side) {
          const double plane = side == 0 ? b.lo[axis] : b.hi[axis];
          Eigen::Vector3d n = Eigen::Vector3d::Zero();
          n[axis] = side == 0 ? -1.0 : 1.0;  // outward normal
          const double d_perp = (o[axis] - plane) * n[axis];
          if (d_perp <= 0.0) continue;      // antenna behind the face
          if (n.dot(u) <= 0.0) continue;    // satellite behind the face
          // Reflected ray arriving at o comes from the mirror direction of u.
          Eigen::Vector3d r = u - 2.0 * u.dot(n) * n;  // direction from o toward P
          if (r.dot(-n) <= 0.0) continue;
          const double t = d_perp / r.dot(-n);
          const Eigen::Vector3d p = o + t * r;
          bool on_face = true;
          for (int a = 0; a < 3; ++a) {
            if (a == axis) continue;
            if (p[a] < b.lo[a] - 1e-9 || p[a] > b.hi[a] + 1e-9) on_face = false;
          }
          if (!on_face || t > 250.0) continue;
          // Leg antenna -> P clear (stop just before P), leg P -> satellite clear.
          const auto h1 = cast(o, r, t - 1e-6, false);
          if (h1) continue;
          const auto h2 = cast(p + 1e-6 * n, u, 250.0, false);
          if (h2) continue;
          const double delay = 2.0 * d_perp * n.dot(u);
          if (!best || delay < *best) {
            best = delay;
            if (point) *point = p;
          }
        }
      }
    }
    return best;
  }

  /// Points sampled on every box face facing the sensor (spacing_m), in
  /// world coordinates; a cheap dense "already accumulated" map.
  std::vector<Eigen::Vector3d> sample_faces(const Eigen::Vector3d& sensor, double spacing_m) const {
    std::vector<Eigen::Vector3d> out;
    for (const Box& b : boxes) {
      for (int axis = 0; axis < 3; ++axis) {
        for (int side = 0; side < 2; ++side) {
          const double plane = side == 0 ? b.lo[axis] : b.hi[axis];
          const double sgn = side == 0 ? -1.0 : 1.0;
          if ((sensor[axis] - plane) * sgn <= 0.0) continue;  // back face
          const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
          for (double s1 = b.lo[a1]; s1 <= b.hi[a1] + 1e-9; s1 += spacing_m) {
            for (double s2 = b.lo[a2]; s2 <= b.hi[a2] + 1e-9; s2 += spacing_m) {
              Eigen::Vector3d p;
              p[axis] = plane;
              p[a1] = s1;
              p[a2] = s2;
              out.push_back(p);
            }
          }
        }
      }
    }
    return out;
  }
};

/// HDL-32E-like pattern: 32 lasers, -30.67..+10.67 deg, azimuth step az_step_deg.
struct BeamPattern {
  int lasers = 32;
  double el_min_deg = -30.67, el_max_deg = 10.67;
  double az_step_deg = 0.2;
  double max_range_m = 100.0;
};

struct ScanFrame {
  std::vector<LidarPoint> points;          ///< LiDAR frame
  std::vector<LidarPoint> no_returns;      ///< unit directions, LiDAR frame
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  LidarFrameInput input() const {
    LidarFrameInput in;
    in.points = Span<const LidarPoint>(points.data(), points.size());
    in.no_return_dirs = Span<const LidarPoint>(no_returns.data(), no_returns.size());
    in.q_map_lidar = q;
    in.t_map_lidar_m = t;
    return in;
  }
};

/// Scans the scene from sensor position t with heading yaw (LiDAR x forward).
inline ScanFrame scan(const Scene& scene, const Eigen::Vector3d& t, double yaw_rad, const BeamPattern& bp,
                      double az_offset_deg = 0.0) {
  ScanFrame f;
  f.t = t;
  f.q = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
  const Eigen::Matrix3d r = f.q.toRotationMatrix();
  const int n_az = static_cast<int>(std::lround(360.0 / bp.az_step_deg));
  f.points.reserve(static_cast<std::size_t>(n_az * bp.lasers));
  for (int ia = 0; ia < n_az; ++ia) {
    const double az = deg(ia * bp.az_step_deg + az_offset_deg);
    for (int l = 0; l < bp.lasers; ++l) {
      const double el = deg(bp.el_min_deg + (bp.el_max_deg - bp.el_min_deg) * l / (bp.lasers - 1));
      const Eigen::Vector3d dl(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      const Eigen::Vector3d dw = r * dl;
      const auto hit = scene.cast(t, dw, bp.max_range_m);
      if (hit) {
        const Eigen::Vector3d pl = *hit * dl;
        f.points.push_back({static_cast<float>(pl.x()), static_cast<float>(pl.y()), static_cast<float>(pl.z())});
      } else {
        f.no_returns.push_back({static_cast<float>(dl.x()), static_cast<float>(dl.y()), static_cast<float>(dl.z())});
      }
    }
  }
  return f;
}

/// A frame holding world points (converted to the LiDAR frame at pose t, identity rotation).
/// A frame of the given LiDAR-frame points, sensor at t, no rotation.
inline ScanFrame frame_at(const Eigen::Vector3d& t, std::vector<LidarPoint> pts) {
  ScanFrame f;
  f.t = t;
  f.points = std::move(pts);
  return f;
}

inline ScanFrame frame_from_world(const std::vector<Eigen::Vector3d>& world, const Eigen::Vector3d& t) {
  ScanFrame f;
  f.t = t;
  for (const auto& p : world) {
    const Eigen::Vector3d l = p - t;
    f.points.push_back({static_cast<float>(l.x()), static_cast<float>(l.y()), static_cast<float>(l.z())});
  }
  return f;
}

/// A street canyon: two rows of buildings of random heights either side of a road.
inline Scene street_canyon(std::uint32_t seed, double half_width_m, double length_m, double h_min_m,
                           double h_max_m) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> hgt(h_min_m, h_max_m), len(15.0, 40.0), gap(0.0, 6.0),
      setback(0.0, 2.0);
  Scene s;
  for (int side = -1; side <= 1; side += 2) {
    double y = -length_m / 2;
    while (y < length_m / 2) {
      const double l = len(rng);
      const double x_face = side * (half_width_m + setback(rng));
      Box b;
      b.lo = Eigen::Vector3d(side < 0 ? x_face - 20.0 : x_face, y, 0.0);
      b.hi = Eigen::Vector3d(side < 0 ? x_face : x_face + 20.0, y + l, hgt(rng));
      s.boxes.push_back(b);
      y += l + gap(rng);
    }
  }
  return s;
}

}  // namespace skyray::test

namespace skyray::test {

/// The benchmark/accuracy street: a canyon of buildings (10-60 m) either side
/// of a 20 m road, parked cars, lamp poles every 30 m, one sign gantry.
inline Scene benchmark_street(std::uint32_t seed, double length_m) {
  Scene s = street_canyon(seed, 10.0, length_m, 10.0, 60.0);
  std::mt19937 rng(seed + 1);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (double y = -length_m / 2; y < length_m / 2; y += 30.0) {
    s.boxes.push_back({{8.6, y, 0.0}, {8.9, y + 0.3, 8.0}});     // lamp pole, east kerb
    s.boxes.push_back({{-8.9, y + 15, 0.0}, {-8.6, y + 15.3, 8.0}});
    if (u01(rng) < 0.6) s.boxes.push_back({{6.0, y + 5, 0.0}, {7.8, y + 9.5, 1.5}});  // parked car
    if (u01(rng) < 0.6) s.boxes.push_back({{-7.8, y + 20, 0.0}, {-6.0, y + 24.5, 1.5}});
  }
  s.boxes.push_back({{-10.0, 40.0, 5.5}, {10.0, 41.0, 7.0}});  // sign gantry
  return s;
}

}  // namespace skyray::test
