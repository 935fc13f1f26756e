#include "ports/sim/lidar_model.hpp"

namespace skyray::sim {

LidarModel hdl32e_model() {
  LidarModel m;
  m.name = "HDL-32E";
  for (int id = 0; id < 32; ++id) {
    const int k = id / 2;
    m.elevation_deg.push_back(id % 2 == 0 ? -30.67 + 1.333 * k : -9.33 + 1.333 * k);
  }
  m.firing_us = 1.152;
  m.sequence_us = 46.080;
  m.max_range_m = 100.0;
  return m;
}

LidarModel vlp16_model() {
  LidarModel m;
  m.name = "VLP-16";
  m.elevation_deg = {-15, 1, -13, 3, -11, 5, -9, 7, -7, 9, -5, 11, -3, 13, -1, 15};
  m.firing_us = 2.304;
  m.sequence_us = 55.296;
  m.max_range_m = 100.0;
  m.range_sigma_m = 0.03;  // VLP-16 datasheet: +-3 cm
  return m;
}

bool lidar_model_by_name(const std::string& name, LidarModel* out) {
  if (name == "HDL-32E" || name == "hdl32" || name == "hdl32e") {
    *out = hdl32e_model();
    return true;
  }
  if (name == "VLP-16" || name == "vlp16") {
    *out = vlp16_model();
    return true;
  }
  return false;
}

}  // namespace skyray::sim
