// A Velodyne capture (dataset keys lidar.pcap + lidar.model) as the run
// driver's LiDAR input: one revolution at a time, on GPST, through
// hal::VelodyneFrameSource (see there for the time base and frame rules).
// The packets' hour comes from the capture's record stamps (UTC).
//
// Damage: data packets the decoder rejects are dropped and counted; a broken
// capture structure (truncated or corrupted record) ends the stream there
// and is reported in warnings() - the frames before it are kept. Fatal:
// the file cannot be opened, is not a pcap/pcapng, yields no frame, or its
// packet timing (hal::VelodyneModelDetector) says the other sensor model than
// lidar.model.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/map/lidar_frame.hpp"
#include "hal/velodyne/velodyne_types.hpp"
#include "ports/common/parse_error.hpp"

namespace skyray::ports {

class PcapReplayPort;

/// Points per revolution kept: an HDL-32E at 5 Hz (the slowest rate) fires
/// 32 x 4340 = 139 k times; more is counted as truncated.
inline constexpr std::size_t kCaptureFramePoints = 140000;

class VelodyneCaptureFrameReader {
 public:
  VelodyneCaptureFrameReader();
  ~VelodyneCaptureFrameReader();
  /// model: "HDL-32E" or "VLP-16" (dataset.yaml lidar.model).
  bool open(const std::string& path, const std::string& model, ParseError* err);
  /// The next frame: its GPST time, points (frame L) and, when times is not
  /// null, each point's firing time after *t_s. False at the end.
  bool next(double* t_s, std::vector<LidarPoint>* points, std::vector<float>* times = nullptr);
  /// Time of the frame next() would return, without consuming it.
  bool peek(double* t_s);
  const std::vector<std::string>& warnings() const { return warnings_; }
  std::uint32_t frames() const;
  std::uint32_t bad_packets() const;

 private:
  bool fill();  // decode until one frame is pending or the stream ended
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<std::string> warnings_;
};

}  // namespace skyray::ports
