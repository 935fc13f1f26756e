// The benchmark street from the scenario simulator (ports/sim): the `medium`
// (or any preset's) city driven by its own ego trajectory, scanned by the
// simulated HDL-32E (2170 firing sequences x 32 lasers per 10 Hz sweep, 100 m
// range, noise and dropouts), as Done-when 3 of issue 3 asks. Each point is
// de-skewed with the exact pose at its firing time and expressed in a level,
// yaw-only frame at the sweep's middle, so the map's level-mount ground band
// applies (the sim's LiDAR is pitched 1.5 deg on the rack). No-return beams
// are not produced by the simulator, so carving here uses returns only.
// keep_raw also keeps each sweep as the sensor reports it (level frame at each
// firing, firing times), for the motion-compensated pipeline benchmark.
// Bench code: allocates, uses threads.
#pragma once
#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "ports/sim/city_builder.hpp"
#include "ports/sim/lidar_model.hpp"
#include "ports/sim/lidar_sim.hpp"
#include "ports/sim/vehicle_rig.hpp"
#include "tests/unit/map/analytic_scene.hpp"

namespace skyray::test {

/// A sweep as the sensor reports it (keep_raw): each point in the level frame
/// at its own firing time, with that time after the sweep start, and the level
/// frame's pose at the start. What a motion-compensating insert is fed.
struct RawSweep {
  std::vector<LidarPoint> points;
  std::vector<float> times_s;
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  ///< level frame -> ENU at the sweep start
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
};

struct SimStreet {
  std::vector<ScanFrame> frames;          ///< map frame = the simulator's ENU frame
  std::vector<Eigen::Vector3d> antennas;  ///< GNSS antenna (ENU) at each frame's reference time
  std::vector<RawSweep> raw;              ///< the same sweeps not de-skewed (keep_raw only)
  double lidar_height_m = 2.05;           ///< LiDAR origin above the road (for MapParams)
};

/// azimuth_density: firing sequences per sweep relative to a real HDL-32E
/// (2 = 4340 per sweep, 0.083 deg: a real HDL-32E leaves ~23 k points per
/// frame after ground removal on `medium`, 4.7 M in 200 frames; twice the
/// density gives the paper's ~10 M point window).
inline SimStreet simulate_street(const std::string& preset, std::uint64_t seed, int n_frames, int threads,
                                 double azimuth_density, bool keep_follower = false, bool keep_raw = false) {
  sim::PresetParams pp;
  if (!sim::preset_by_name(preset, &pp)) {
    std::fprintf(stderr, "bench_map: unknown sim preset %s\n", preset.c_str());
    std::abort();
  }
  // No bus following in the ego lane for the timing street: its stale trail
  // runs through the antenna and the kd-tree peers (no carving) would then
  // find every ray blocked at the first step, timing nothing. The moving-bus
  // case is measured for accuracy in tests/unit/map/test_map_accuracy.
  if (!keep_follower) pp.follow_share = 0.0;
  sim::LidarModel model = sim::hdl32e_model();
  model.sequence_us /= azimuth_density;
  model.firing_us /= azimuth_density;
  const double duration_s = n_frames / model.rate_hz + 1.0;
  const sim::Scene scene = sim::build_city(pp, seed, duration_s);
  const sim::VehicleRig rig = sim::VehicleRig::standard();
  SimStreet out;
  out.frames.resize(static_cast<std::size_t>(n_frames));
  out.antennas.resize(static_cast<std::size_t>(n_frames));
  if (keep_raw) out.raw.resize(static_cast<std::size_t>(n_frames));
  // The level (yaw-only) frame of the LiDAR at time t.
  const auto level_yaw = [](const Eigen::Matrix3d& r) {
    return Eigen::AngleAxisd(std::atan2(r(1, 0), r(0, 0)), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  };
  std::atomic<int> next{0};
  auto lidar_pose = [&](double t, Eigen::Matrix3d* r, Eigen::Vector3d* o) {
    const sim::BodyPose bp = scene.ego.pose(t);
    *r = bp.q_enu_body.toRotationMatrix() * rig.q_body_lidar.toRotationMatrix();
    *o = bp.pos_enu_m + bp.q_enu_body * rig.lidar_in_body_m;
  };
  auto worker = [&]() {
    sim::QueryScratch scratch;
    scene.make_scratch(&scratch);
    for (int k = next++; k < n_frames; k = next++) {
      sim::LidarFrameSpec spec;
      spec.t_start_s = k / model.rate_hz;
      spec.seed = seed;
      spec.index = static_cast<std::uint64_t>(k);
      const std::vector<sim::LidarPoint> pts = sim::simulate_lidar_frame(scene, rig, model, spec, &scratch);
      const double t_ref = spec.t_start_s + 0.5 / model.rate_hz;
      Eigen::Matrix3d r_ref;
      Eigen::Vector3d o_ref;
      lidar_pose(t_ref, &r_ref, &o_ref);
      const Eigen::Matrix3d r_yaw = level_yaw(r_ref);  // heading of the LiDAR x axis
      ScanFrame& f = out.frames[static_cast<std::size_t>(k)];
      f.q = Eigen::Quaterniond(r_yaw);
      f.t = o_ref;
      f.points.reserve(pts.size());
      // Set by the first point (last_t starts out of range); initialised anyway
      // because GCC -O3 cannot see that and -Werror=maybe-uninitialized stops the Release build.
      Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
      Eigen::Vector3d o = Eigen::Vector3d::Zero();
      float last_t = -1.0f;
      RawSweep* raw = keep_raw ? &out.raw[static_cast<std::size_t>(k)] : nullptr;
      Eigen::Matrix3d r_fire_yaw = Eigen::Matrix3d::Identity();
      if (raw != nullptr) {
        Eigen::Matrix3d r0;
        lidar_pose(spec.t_start_s, &r0, &raw->t);
        raw->q = Eigen::Quaterniond(level_yaw(r0));
        raw->points.reserve(pts.size());
        raw->times_s.reserve(pts.size());
      }
      for (const sim::LidarPoint& p : pts) {
        if (std::fabs(p.time_s - last_t) > 4e-5f) {  // one pose per firing sequence (46 us, < 0.5 mm of motion)
          lidar_pose(spec.t_start_s + p.time_s, &r, &o);
          if (raw != nullptr) r_fire_yaw = level_yaw(r);
          last_t = p.time_s;
        }
        const Eigen::Vector3d enu = o + r * Eigen::Vector3d(p.x_m, p.y_m, p.z_m);
        const Eigen::Vector3d lvl = r_yaw.transpose() * (enu - o_ref);
        f.points.push_back({static_cast<float>(lvl.x()), static_cast<float>(lvl.y()), static_cast<float>(lvl.z())});
        if (raw != nullptr) {
          const Eigen::Vector3d fired = r_fire_yaw.transpose() * (enu - o);
          raw->points.push_back({static_cast<float>(fired.x()), static_cast<float>(fired.y()), static_cast<float>(fired.z())});
          raw->times_s.push_back(p.time_s);
        }
      }
      const sim::BodyPose bp = scene.ego.pose(t_ref);
      out.antennas[static_cast<std::size_t>(k)] = bp.pos_enu_m + bp.q_enu_body * rig.antenna_in_body_m;
    }
  };
  std::vector<std::thread> pool;
  for (int i = 0; i < std::max(1, threads); ++i) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  double h = 0.0;
  for (const ScanFrame& f : out.frames) h += f.t.z();
  out.lidar_height_m = h / n_frames;  // the road is the ENU plane z = 0
  return out;
}

}  // namespace skyray::test
