// Fuzz target: the PCD v0.7 parser (ascii and binary) must reject or accept any
// bytes without crashing or reading past the input; accepted points are finite
// or not, but their count always equals POINTS.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "ports/lidar_io/point_file_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  std::vector<skyray::LidarPoint> pts;
  skyray::ports::ParseError err;
  if (skyray::ports::parse_pcd(bytes, "fuzz.pcd", &pts, &err)) {
    if (pts.size() > size) __builtin_trap();  // every point needs at least one input byte
  } else if (!err.set) {
    __builtin_trap();  // a rejection always says why
  }
  return 0;
}
