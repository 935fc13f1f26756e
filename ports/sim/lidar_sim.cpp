#include "ports/sim/lidar_sim.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numeric>

#include "ports/sim/sim_rng.hpp"

namespace skyray::sim {
namespace {

float base_intensity(ObjectKind k) {
  switch (k) {
    case ObjectKind::kBuilding: return 45.0f;
    case ObjectKind::kBus: return 90.0f;
    case ObjectKind::kPole: return 120.0f;
    case ObjectKind::kTreeTrunk: return 25.0f;
    case ObjectKind::kTreeCrown: return 15.0f;
    case ObjectKind::kGantry: return 160.0f;
    case ObjectKind::kGround: return 8.0f;
  }
  return 0.0f;
}

}  // namespace

std::vector<LidarPoint> simulate_lidar_frame(const Scene& scene, const VehicleRig& rig, const LidarModel& model,
                                             const LidarFrameSpec& spec, QueryScratch* scratch,
                                             LidarRawSweep* raw) {
  SimRng rng(spec.seed, Stream::kLidar, spec.index);
  const double seq_s = model.sequence_us * 1e-6;
  // The sensor fires on one continuous grid of sequences (global index g at
  // g * seq_s); this sweep holds the sequences inside [t_start, t_start + 1/rate).
  const auto g_begin = static_cast<long long>(std::ceil(spec.t_start_s / seq_s - 1e-9));
  const auto g_end = static_cast<long long>(std::ceil((spec.t_start_s + 1.0 / model.rate_hz) / seq_s - 1e-9));
  const int n_col = static_cast<int>(g_end - g_begin);
  const int n_laser = static_cast<int>(model.elevation_deg.size());
  const double two_pi = 6.283185307179586;
  // Ring = rank of the elevation.
  std::vector<int> order(static_cast<std::size_t>(n_laser));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return model.elevation_deg[static_cast<std::size_t>(a)] < model.elevation_deg[static_cast<std::size_t>(b)];
  });
  std::vector<std::uint16_t> ring(static_cast<std::size_t>(n_laser));
  for (int r = 0; r < n_laser; ++r) ring[static_cast<std::size_t>(order[static_cast<std::size_t>(r)])] = static_cast<std::uint16_t>(r);
  std::vector<double> cos_el(static_cast<std::size_t>(n_laser)), sin_el(static_cast<std::size_t>(n_laser));
  for (int i = 0; i < n_laser; ++i) {
    const double e = model.elevation_deg[static_cast<std::size_t>(i)] * 3.141592653589793 / 180.0;
    cos_el[static_cast<std::size_t>(i)] = std::cos(e);
    sin_el[static_cast<std::size_t>(i)] = std::sin(e);
  }

  // The head keeps turning between the lasers of one sequence (HDL-32E: 31 x
  // 1.152 us = 0.13 deg): per-laser azimuth offsets, applied as rotations.
  std::vector<double> cos_d(static_cast<std::size_t>(n_laser)), sin_d(static_cast<std::size_t>(n_laser));
  for (int i = 0; i < n_laser; ++i) {
    const double d = -two_pi * model.rate_hz * i * model.firing_us * 1e-6;
    cos_d[static_cast<std::size_t>(i)] = std::cos(d);
    sin_d[static_cast<std::size_t>(i)] = std::sin(d);
  }
  std::vector<LidarPoint> pts;
  pts.reserve(static_cast<std::size_t>(n_col * n_laser));
  std::vector<ConvexPrism> buses;
  const Eigen::Matrix3d r_bl = rig.q_body_lidar.toRotationMatrix();
  if (raw != nullptr) {
    *raw = LidarRawSweep{};
    raw->n_laser = n_laser;
    raw->distance_2mm.assign(static_cast<std::size_t>(n_col * n_laser), 0);
    raw->intensity.assign(static_cast<std::size_t>(n_col * n_laser), 0);
  }
  for (int c = 0; c < n_col; ++c) {
    const double t_abs = static_cast<double>(g_begin + c) * seq_s;
    const double t_col = t_abs - spec.t_start_s;
    // Buses move < 1 cm in 16 sequences (0.74 ms): refresh them that often.
    const BodyPose bp = scene.ego.pose(t_abs);
    if (c % 16 == 0) {
      // Only buses that can be within range (bus half-diagonal < 6.3 m).
      buses = scene.buses_at(t_abs);
      const Eigen::Vector2d here = bp.pos_enu_m.head<2>();
      buses.erase(std::remove_if(buses.begin(), buses.end(),
                                 [&](const ConvexPrism& b) {
                                   const Eigen::Vector2d centre = 0.25 * (b.footprint[0] + b.footprint[1] + b.footprint[2] + b.footprint[3]);
                                   return (centre - here).norm() > model.max_range_m + 8.0;
                                 }),
                  buses.end());
    }
    const Eigen::Matrix3d r_el = bp.q_enu_body.toRotationMatrix() * r_bl;
    const Eigen::Vector3d origin = bp.pos_enu_m + bp.q_enu_body * rig.lidar_in_body_m;
    // The head spins clockwise seen from above at rate_hz.
    const double az = -two_pi * model.rate_hz * t_abs;
    const double ca = std::cos(az), sa = std::sin(az);
    if (raw != nullptr) {
      // Velodyne azimuth grows clockwise from the forward axis: -az.
      double az_vel_deg = std::fmod(-az * 180.0 / 3.141592653589793, 360.0);
      if (az_vel_deg < 0) az_vel_deg += 360.0;
      raw->column_t_s.push_back(t_abs);
      raw->column_azimuth_deg.push_back(az_vel_deg);
    }
    for (int i = 0; i < n_laser; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      if (spec.noise && rng.bernoulli(model.dropout)) continue;
      const double cai = ca * cos_d[ui] - sa * sin_d[ui], sai = sa * cos_d[ui] + ca * sin_d[ui];
      const Eigen::Vector3d dir_l(cos_el[ui] * cai, cos_el[ui] * sai, sin_el[ui]);
      const Eigen::Vector3d dir_e = r_el * dir_l;
      RayHit hit;
      if (!scene.first_hit(origin, dir_e, model.max_range_m, buses, scratch, &hit)) continue;
      double r = hit.t;
      if (spec.noise) r += rng.normal(0.0, model.range_sigma_m);
      if (r < model.min_range_m || r > model.max_range_m) continue;
      const Eigen::Vector3d p = r * dir_l;
      LidarPoint lp;
      lp.x_m = static_cast<float>(p.x());
      lp.y_m = static_cast<float>(p.y());
      lp.z_m = static_cast<float>(p.z());
      lp.intensity = base_intensity(hit.kind) + (spec.noise ? static_cast<float>(rng.uniform(-5.0, 5.0)) : 0.0f);
      lp.ring = ring[ui];
      lp.time_s = static_cast<float>(t_col + i * model.firing_us * 1e-6);
      pts.push_back(lp);
      if (raw != nullptr && r < 131.0) {
        const auto k = static_cast<std::size_t>(c * n_laser + i);
        raw->distance_2mm[k] = static_cast<std::uint16_t>(std::lround(r / 0.002));
        raw->intensity[k] = static_cast<std::uint8_t>(std::clamp(lp.intensity, 0.0f, 255.0f));
      }
    }
  }
  return pts;
}

bool write_pcd_binary(const std::string& path, const std::vector<LidarPoint>& pts) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return false;
  std::fprintf(f,
               "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z intensity ring time\n"
               "SIZE 4 4 4 4 2 4\nTYPE F F F F U F\nCOUNT 1 1 1 1 1 1\nWIDTH %zu\nHEIGHT 1\n"
               "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS %zu\nDATA binary\n",
               pts.size(), pts.size());
  // Packed little-endian records of 22 bytes (x86/ARM hosts are little-endian).
  std::vector<unsigned char> buf(pts.size() * 22);
  for (std::size_t k = 0; k < pts.size(); ++k) {
    unsigned char* b = buf.data() + 22 * k;
    std::memcpy(b, &pts[k].x_m, 4);
    std::memcpy(b + 4, &pts[k].y_m, 4);
    std::memcpy(b + 8, &pts[k].z_m, 4);
    std::memcpy(b + 12, &pts[k].intensity, 4);
    std::memcpy(b + 16, &pts[k].ring, 2);
    std::memcpy(b + 18, &pts[k].time_s, 4);
  }
  const bool ok = std::fwrite(buf.data(), 1, buf.size(), f) == buf.size();
  return std::fclose(f) == 0 && ok;
}

}  // namespace skyray::sim
