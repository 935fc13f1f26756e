// LiDAR point files of the dataset format (dataset-format.md "Point files"):
// PCD v0.7 (DATA ascii or binary; binary_compressed refused with a message)
// and KITTI .bin (little-endian float32 x y z intensity). x y z are kept, and
// on request a PCD's per-point `time` field (F4, seconds after the sweep start;
// the simulator and Velodyne exports write it), for motion compensation:
// *times is cleared and stays empty when the file has no such field.
#pragma once
#include <string>
#include <vector>

#include "core/map/lidar_frame.hpp"
#include "ports/common/parse_error.hpp"

namespace skyray::ports {

/// PCD file -> points (appended to *out after clearing it).
bool read_pcd(const std::string& path, std::vector<LidarPoint>* out, ParseError* err,
              std::vector<float>* times = nullptr);
/// Same from bytes already in memory (name used in messages).
bool parse_pcd(const std::string& bytes, const std::string& name, std::vector<LidarPoint>* out, ParseError* err,
               std::vector<float>* times = nullptr);
/// KITTI .bin -> points.
bool read_kitti_bin(const std::string& path, std::vector<LidarPoint>* out, ParseError* err);
/// By extension: .pcd or .bin.
bool read_point_file(const std::string& path, std::vector<LidarPoint>* out, ParseError* err,
                     std::vector<float>* times = nullptr);

}  // namespace skyray::ports
