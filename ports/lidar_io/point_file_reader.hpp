// LiDAR point files of the dataset format (dataset-format.md "Point files"):
// PCD v0.7 (DATA ascii or binary; binary_compressed refused with a message)
// and KITTI .bin (little-endian float32 x y z intensity). Only x y z are kept.
#pragma once
#include <string>
#include <vector>

#include "core/map/lidar_frame.hpp"
#include "ports/common/parse_error.hpp"

namespace skyray::ports {

/// PCD file -> points (appended to *out after clearing it).
bool read_pcd(const std::string& path, std::vector<LidarPoint>* out, ParseError* err);
/// Same from bytes already in memory (name used in messages).
bool parse_pcd(const std::string& bytes, const std::string& name, std::vector<LidarPoint>* out, ParseError* err);
/// KITTI .bin -> points.
bool read_kitti_bin(const std::string& path, std::vector<LidarPoint>* out, ParseError* err);
/// By extension: .pcd or .bin.
bool read_point_file(const std::string& path, std::vector<LidarPoint>* out, ParseError* err);

}  // namespace skyray::ports
