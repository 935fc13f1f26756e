// Rotating-LiDAR simulation: every firing is cast from the sensor pose at its
// own firing time (the vehicle moves during a sweep, so a frame is "rolling
// shutter" exactly like a real Velodyne frame), and the return is written in
// the sensor frame L of that instant, as the sensor itself reports it.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "ports/sim/lidar_model.hpp"
#include "ports/sim/scene.hpp"
#include "ports/sim/vehicle_rig.hpp"

namespace skyray::sim {

struct LidarPoint {
  float x_m, y_m, z_m;
  float intensity;
  std::uint16_t ring;   ///< 0 = lowest beam
  float time_s;         ///< firing time since the frame start
};

struct LidarFrameSpec {
  double t_start_s = 0.0;  ///< frame start, seconds since the drive start
  std::uint64_t seed = 0;
  std::uint64_t index = 0;
  bool noise = true;
};

/// Raw firings of a sweep in sensor order, for the Velodyne pcap writer:
/// column c, laser id i at [c * n_laser + i]; distance 0 = no return.
struct LidarRawSweep {
  int n_laser = 0;
  std::vector<double> column_t_s;          ///< drive time of each firing sequence
  std::vector<double> column_azimuth_deg;  ///< Velodyne azimuth (clockwise from the sensor's forward axis)
  std::vector<std::uint16_t> distance_2mm; ///< Velodyne units (2 mm, protocols.md 2.1)
  std::vector<std::uint8_t> intensity;
};

/// One 360-degree sweep starting at spec.t_start_s; raw (optional) receives
/// the same returns as firings.
std::vector<LidarPoint> simulate_lidar_frame(const Scene& scene, const VehicleRig& rig, const LidarModel& model,
                                             const LidarFrameSpec& spec, QueryScratch* scratch,
                                             LidarRawSweep* raw = nullptr);

/// PCD v0.7, DATA binary, fields x y z intensity (F4) ring (U2) time (F4).
bool write_pcd_binary(const std::string& path, const std::vector<LidarPoint>& pts);

}  // namespace skyray::sim
