// Velodyne beam patterns and firing timing (docs: protocols.md section 2.2/2.3,
// from ros-drivers/velodyne 32db.yaml / VLP16db.yaml and valgur/velodyne_decoder
// buildTimings citing the HDL-32E app note 63-9277 and VLP-16 manual 63-9243).
#pragma once
#include <string>
#include <vector>

namespace skyray::sim {

struct LidarModel {
  std::string name;                    ///< "HDL-32E" or "VLP-16"
  std::vector<double> elevation_deg;   ///< per laser id, in firing order
  double firing_us = 0.0;              ///< between two lasers of one sequence
  double sequence_us = 0.0;            ///< one full firing sequence (all lasers + recharge)
  double max_range_m = 100.0;
  double min_range_m = 1.0;
  double range_sigma_m = 0.02;         ///< HDL-32E datasheet: +-2 cm accuracy
  double dropout = 0.01;               ///< share of firings with no return
  double rate_hz = 10.0;
};

/// HDL-32E: even ids -30.67 deg up in 1.333 deg steps, odd ids -9.33 to +10.67;
/// 1.152 us per laser, 46.080 us per sequence (vdecoder timing, one laser per
/// slot: we follow the app note, not ros-velodyne's paired-laser rule).
LidarModel hdl32e_model();
/// VLP-16: -15, +1, -13, +3, ... +15 deg; 2.304 us per firing, 55.296 us per sequence.
LidarModel vlp16_model();
/// "HDL-32E"/"hdl32" or "VLP-16"/"vlp16".
bool lidar_model_by_name(const std::string& name, LidarModel* out);

}  // namespace skyray::sim
