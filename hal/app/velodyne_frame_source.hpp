// Velodyne data packets -> whole revolutions as LiDAR frames on GPST, the
// frames the pipeline takes from lidar/frames.csv + PCD files. Allocation-free
// (the two revolution buffers are members: Capacity points each), usable on
// the ECU with its UDP receive path; the host feeds it from a pcap.
//
// Time base. A data packet carries only "microseconds since the top of the
// hour" (of the sensor's clock, UTC when it is PPS/NMEA-synchronised). The
// hour comes from a receive clock that is right to +-30 min (a capture's
// record stamps on the host, the ECU's GNSS-disciplined clock): the packet is
// placed in that clock's hour and moved by one hour if that puts it more than
// 30 min away (the rule of vdecoder's resolveHourAmbiguity). UTC -> GPST adds
// the leap seconds of core's table. Without a receive clock (0) a packet
// cannot be placed and is refused (kNotFound, counted in no_clock).
//
// Frames. A frame is one revolution cut where the azimuth wraps past
// cut_azimuth_rad (VelodyneRevolutionAssembler); its time is the time of its
// first firing, the dataset convention of frames.csv. Points stay in the
// sensor frame L as the decoder gives them (ros-velodyne axes: x forward at
// azimuth 0, y left, z up), which is the frame L of the PCD files.
#pragma once
#include <cstddef>
#include <cstdint>

#include "core/common/status.hpp"
#include "core/map/lidar_frame.hpp"
#include "core/time/gnss_time.hpp"
#include "hal/velodyne/data_packet_decoder.hpp"
#include "hal/velodyne/laser_calibration.hpp"
#include "hal/velodyne/revolution_assembler.hpp"

namespace skyray::hal {

/// GPST of a packet stamped `us_of_hour` (sensor clock, UTC) received at
/// `clock_unix_ns` (UTC, ns since 1970-01-01; must be > 0).
GnssTime velodyne_packet_gpst(std::uint32_t us_of_hour, std::int64_t clock_unix_ns);

struct VelodyneFrameSourceStats {
  std::uint32_t packets = 0;       ///< accepted data packets
  std::uint32_t bad_packets = 0;   ///< rejected by the decoder (size, block flag, return mode)
  std::uint32_t no_clock = 0;      ///< refused: no receive clock to place the hour
  std::uint32_t frames = 0;        ///< frames completed
  std::uint32_t truncated_points = 0;  ///< points beyond Capacity (over all frames)
};

template <std::size_t Capacity>
class VelodyneFrameSource {
 public:
  explicit VelodyneFrameSource(float cut_azimuth_rad = 0.0f) : assembler_(cut_azimuth_rad) {}
  VelodyneFrameSource(const VelodyneFrameSource&) = delete;
  VelodyneFrameSource& operator=(const VelodyneFrameSource&) = delete;

  Status init(VelodyneModel model, const LaserCalibration& calibration, const VelodyneDecoderConfig& config) {
    LaserTable table;
    const Status s = build_laser_table(model, calibration, table);
    if (s != Status::kOk) return s;
    return decoder_.init(table, config);
  }

  /// One UDP payload to port 2368. kOk (then *frame_ready says whether a frame
  /// completed: read it before the next call), the decoder's error for a bad
  /// packet, or kNotFound without a receive clock; bad packets are dropped.
  Status add_packet(const std::uint8_t* payload, std::size_t size, std::int64_t clock_unix_ns, bool* frame_ready) {
    *frame_ready = false;
    if (clock_unix_ns <= 0) {
      ++stats_.no_clock;
      return Status::kNotFound;
    }
    const Status s = decoder_.decode(payload, size, packet_);
    if (s != Status::kOk) {
      ++stats_.bad_packets;
      return s;
    }
    ++stats_.packets;
    const GnssTime t = velodyne_packet_gpst(packet_.timestamp_us_of_hour, clock_unix_ns);
    *frame_ready = assembler_.add(packet_, t.to_seconds());
    if (*frame_ready) count_frame();
    return Status::kOk;
  }

  /// End of the stream: close the frame being built. False if it was empty.
  bool flush() {
    const bool done = assembler_.flush();
    if (done) count_frame();
    return done;
  }

  double frame_time_gpst_s() const { return assembler_.frame_info().start_time_s; }
  std::size_t frame_size() const { return assembler_.frame_info().num_points; }
  const VelodynePoint* frame_points() const { return assembler_.frame(); }
  /// The completed frame's points as the map takes them (frame L). Returns the count copied.
  std::size_t copy_frame(LidarPoint* out, std::size_t capacity) const {
    const std::size_t n = frame_size() < capacity ? frame_size() : capacity;
    const VelodynePoint* p = assembler_.frame();
    for (std::size_t i = 0; i < n; ++i) out[i] = LidarPoint{p[i].x_m, p[i].y_m, p[i].z_m};
    return n;
  }
  const VelodyneFrameSourceStats& stats() const { return stats_; }

 private:
  void count_frame() {
    ++stats_.frames;
    stats_.truncated_points += assembler_.frame_info().truncated;
  }

  VelodyneDataDecoder decoder_;
  VelodyneDataPacket packet_;
  VelodyneRevolutionAssembler<Capacity> assembler_;
  VelodyneFrameSourceStats stats_;
};

}  // namespace skyray::hal
