// Test-only LiDAR simulator for the registration tests: a 32-beam spinning
// sensor (HDL-32E elevations, -30.67..+10.67 deg) cast against a road plane
// and axis-aligned boxes, with exact ranges, optional per-point firing times
// and sensor motion during the sweep.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "core/map/lidar_frame.hpp"

namespace skyray::test {

struct Box {
  Eigen::Vector3d lo, hi;
};

struct Scene {
  double road_z_m = 0.0;
  bool has_road = true;
  std::vector<Box> boxes;
};

struct Sweep {
  std::vector<LidarPoint> points;
  std::vector<float> time_s;
};

inline bool ray_box(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Box& b, double* t_hit) {
  double t0 = 0.0, t1 = 1e9;
  for (int a = 0; a < 3; ++a) {
    if (std::fabs(d(a)) < 1e-12) {
      if (o(a) < b.lo(a) || o(a) > b.hi(a)) return false;
      continue;
    }
    double ta = (b.lo(a) - o(a)) / d(a), tb = (b.hi(a) - o(a)) / d(a);
    if (ta > tb) std::swap(ta, tb);
    t0 = std::fmax(t0, ta);
    t1 = std::fmin(t1, tb);
    if (t0 > t1) return false;
  }
  *t_hit = t0;
  return t0 > 1e-6;
}

/// One sweep from a sensor whose pose (L -> world) at firing time tau is
/// (rot(tau), pos(tau)): rot = rot0 * Rz(yaw_rate tau), pos = pos0 + vel tau.
/// azimuth_step_deg sets the density (0.4 deg -> 28 800 rays).
inline Sweep cast_sweep(const Scene& s, const Eigen::Matrix3d& rot0, const Eigen::Vector3d& pos0,
                        const Eigen::Vector3d& vel_world, double yaw_rate_rad_s, double azimuth_step_deg = 0.4,
                        double max_range_m = 100.0, double sweep_s = 0.1) {
  Sweep out;
  const double kPi = 3.14159265358979323846;
  const int n_az = static_cast<int>(std::lround(360.0 / azimuth_step_deg));
  for (int a = 0; a < n_az; ++a) {
    const double tau = sweep_s * a / n_az;
    const double az = -2.0 * kPi * a / n_az;  // clockwise, like a Velodyne
    const Eigen::Matrix3d rot = rot0 * Eigen::AngleAxisd(yaw_rate_rad_s * tau, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d pos = pos0 + vel_world * tau;
    for (int b = 0; b < 32; ++b) {
      const double el = (-30.67 + b * (41.34 / 31.0)) * kPi / 180.0;
      const Eigen::Vector3d dl(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      const Eigen::Vector3d dw = rot * dl;
      double best = max_range_m;
      if (s.has_road && dw.z() < -1e-9) {
        const double t = (s.road_z_m - pos.z()) / dw.z();
        if (t > 0 && t < best) best = t;
      }
      for (const Box& bx : s.boxes) {
        double t = 0;
        if (ray_box(pos, dw, bx, &t) && t < best) best = t;
      }
      if (best >= max_range_m) continue;
      const Eigen::Vector3d p = best * dl;
      out.points.push_back(LidarPoint{static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
      out.time_s.push_back(static_cast<float>(tau));
    }
  }
  return out;
}

/// A street along x: road, facades at y = +-half_width with recesses every
/// 6-11 m (x structure), poles and a cross wall far ahead.
inline Scene structured_street(double half_width_m = 9.0) {
  Scene s;
  for (int k = -20; k < 60; ++k) {
    const double x0 = k * 8.5, len = 5.0 + (k % 3);
    s.boxes.push_back(Box{{x0, half_width_m, -3}, {x0 + len, half_width_m + 6, 18 + (k % 4) * 4.0}});
    s.boxes.push_back(Box{{x0 + 2.0, -half_width_m - 6, -3}, {x0 + 2.0 + len, -half_width_m, 14 + (k % 5) * 3.0}});
    if (k % 2 == 0) s.boxes.push_back(Box{{x0 + 4.0, half_width_m - 1.5, -3}, {x0 + 4.25, half_width_m - 1.25, 7}});
  }
  return s;
}

/// A featureless corridor: road and two continuous walls along x.
inline Scene corridor(double half_width_m = 5.0) {
  Scene s;
  s.boxes.push_back(Box{{-1000, half_width_m, -3}, {1000, half_width_m + 1, 30}});
  s.boxes.push_back(Box{{-1000, -half_width_m - 1, -3}, {1000, -half_width_m, 30}});
  return s;
}

/// An open field: the road plane only.
inline Scene open_field() { return Scene{}; }

}  // namespace skyray::test
