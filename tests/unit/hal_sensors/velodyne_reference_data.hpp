// Readers for the nebula VLP-16 reference (test side): the ROS-velodyne
// calibration YAML (minimal: the per-laser keys we use) and PCD v0.7 binary.
#pragma once
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "hal/velodyne/laser_calibration.hpp"

namespace skyray::test {

/// Value of `key: number` inside `text`, or NaN.
inline double yaml_number(const std::string& text, const std::string& key) {
  std::size_t p = 0;
  while ((p = text.find(key, p)) != std::string::npos) {
    const bool starts_word = p == 0 || text[p - 1] == ' ' || text[p - 1] == '{' || text[p - 1] == '\n' || text[p - 1] == ',';
    const std::size_t colon = p + key.size();
    if (starts_word && colon < text.size() && text[colon] == ':') return std::strtod(text.c_str() + colon + 1, nullptr);
    p = colon;
  }
  return std::nan("");
}

/// ROS velodyne calibration file -> fixed struct. Returns false if a laser is missing.
inline bool parse_velodyne_calibration_yaml(const std::string& text, hal::LaserCalibration& out) {
  out = hal::LaserCalibration{};
  const double num = yaml_number(text, "num_lasers");
  const double res = yaml_number(text, "distance_resolution");
  if (!(num >= 1 && num <= 32)) return false;
  out.num_lasers = static_cast<std::uint8_t>(num);
  out.distance_resolution_m = static_cast<float>(res);
  std::size_t seen = 0;
  std::size_t p = 0;
  while ((p = text.find("- {", p)) != std::string::npos) {
    const std::size_t end = text.find('}', p);
    if (end == std::string::npos) return false;
    const std::string block = text.substr(p, end - p);
    p = end;
    const double id = yaml_number(block, "laser_id");
    if (!(id >= 0 && id < num)) return false;
    hal::LaserCorrection& l = out.lasers[static_cast<std::size_t>(id)];
    l.vert_correction_rad = static_cast<float>(yaml_number(block, "vert_correction"));
    l.rot_correction_rad = static_cast<float>(yaml_number(block, "rot_correction"));
    l.dist_correction_m = static_cast<float>(yaml_number(block, "dist_correction"));
    l.vert_offset_m = static_cast<float>(yaml_number(block, "vert_offset_correction"));
    l.horiz_offset_m = static_cast<float>(yaml_number(block, "horiz_offset_correction"));
    ++seen;
  }
  return seen == out.num_lasers;
}

struct NebulaPoint {
  float x, y, z;
  std::uint8_t intensity, return_type;
  std::uint16_t channel;
  float azimuth, elevation, distance;
  std::uint32_t time_stamp;
};

/// PCD v0.7 binary with nebula's field layout; empty on a header mismatch.
inline std::vector<NebulaPoint> parse_nebula_pcd(const std::vector<std::uint8_t>& file) {
  const std::string marker = "DATA binary\n";
  const std::string head(file.begin(), file.begin() + static_cast<long>(std::min<std::size_t>(file.size(), 1024)));
  const std::size_t d = head.find(marker);
  if (d == std::string::npos) return {};
  if (head.find("FIELDS x y z intensity return_type channel azimuth elevation distance time_stamp") == std::string::npos ||
      head.find("SIZE 4 4 4 1 1 2 4 4 4 4") == std::string::npos) {
    return {};
  }
  const std::size_t p = head.find("POINTS ");
  const std::size_t n = std::strtoul(head.c_str() + p + 7, nullptr, 10);
  const std::size_t start = d + marker.size();
  constexpr std::size_t kRecord = 32;
  if (file.size() != start + n * kRecord) return {};
  std::vector<NebulaPoint> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* r = file.data() + start + i * kRecord;
    NebulaPoint& q = out[i];
    std::memcpy(&q.x, r + 0, 4);
    std::memcpy(&q.y, r + 4, 4);
    std::memcpy(&q.z, r + 8, 4);
    q.intensity = r[12];
    q.return_type = r[13];
    std::memcpy(&q.channel, r + 14, 2);
    std::memcpy(&q.azimuth, r + 16, 4);
    std::memcpy(&q.elevation, r + 20, 4);
    std::memcpy(&q.distance, r + 24, 4);
    std::memcpy(&q.time_stamp, r + 28, 4);
  }
  return out;
}

}  // namespace skyray::test
