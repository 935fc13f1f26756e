// dataset.yaml of the dataset folder format v1 (../shared/docs/dataset-format.md):
// which files make up a recorded or simulated drive. Paths are resolved against
// the dataset folder; no file named here is opened by the loader itself.
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "ports/common/parse_error.hpp"

namespace skyray::ports {

struct Extrinsics {
  std::array<double, 4> lidar_to_body_quat_wxyz = {1, 0, 0, 0};
  std::array<double, 3> lidar_in_body_m = {0, 0, 0};
  std::array<double, 3> antenna_in_body_m = {0, 0, 0};
};

struct EnuOrigin {
  double lat_deg = 0.0, lon_deg = 0.0, height_m = 0.0;
};

struct DatasetConfig {
  std::string root;  ///< the dataset folder
  std::string name;
  std::optional<EnuOrigin> enu_origin;
  std::string gnss_obs;               ///< absolute paths below
  std::vector<std::string> gnss_nav;
  std::string gnss_ubx;
  std::string lidar_frames, lidar_pcap, lidar_model;
  std::string attitude, xsens, odometry;
  Extrinsics extrinsics;
  std::string truth, nlos_truth;
  std::vector<std::string> warnings;  ///< unknown keys (errors under strict)
};

/// Load <dir>/dataset.yaml. strict: unknown keys are errors, not warnings.
bool load_dataset_config(const std::string& dir, bool strict, DatasetConfig* cfg, ParseError* err);
/// Same from YAML text (name is used in messages; root resolves relative paths).
bool parse_dataset_config(const std::string& yaml_text, const std::string& name, const std::string& root, bool strict,
                          DatasetConfig* cfg, ParseError* err);

}  // namespace skyray::ports
