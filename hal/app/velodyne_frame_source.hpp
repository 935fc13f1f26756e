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
// A sensor without PPS/NMEA synchronisation counts from its power-up instead
// (the TIER IV VLP-16 capture: 140 s into "its" hour, 1671 s into the UTC
// hour), which the hour rule would place up to 30 min off. So the first
// packet decides: if its placed time is within max_clock_offset_s (1 s) of the
// receive clock, the sensor is on UTC and every packet is placed as above;
// otherwise every packet is put at the first packet's receive time + the
// sensor's own elapsed microseconds (stats().receive_clock), which keeps the
// sensor's exact spacing but adds the receive path's latency (ms).
//
// Frames. A frame is one revolution cut where the azimuth wraps past
// cut_azimuth_rad (VelodyneRevolutionAssembler); its time is the time of its
// first firing, the dataset convention of frames.csv.
//
// Gaps. Packets lost on the wire or in the capture would otherwise let one
// "revolution" hold points from before and after the gap, all placed with one
// pose. So when a packet's time is more than max_gap_s after (or before) the
// previous packet's, the revolution in progress is dropped (counted in gaps)
// and the packet starts a new one; revolutions completed before stay. Points stay in the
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
  std::uint32_t gaps = 0;          ///< time gaps that dropped the revolution in progress
  bool receive_clock = false;      ///< the sensor clock is not UTC: packets placed on the receive clock
  double sensor_clock_offset_s = 0.0;  ///< first packet: sensor time (hour-placed) - receive time
};

/// GPST of a receive clock in UTC ns since 1970-01-01.
GnssTime unix_utc_ns_to_gpst(std::int64_t unix_ns);

/// Largest sensor-vs-receive clock difference taken as "the sensor is on UTC".
inline constexpr double kVelodyneMaxClockOffset_s = 1.0;

/// Default gap limit: 20 ms, 1/5 of a turn at 10 Hz, far above the packet
/// spacing (HDL-32E 0.55 ms, VLP-16 1.33 ms; 2x in dual-return mode).
inline constexpr double kVelodyneDefaultMaxGap_s = 0.02;

template <std::size_t Capacity>
class VelodyneFrameSource {
 public:
  explicit VelodyneFrameSource(float cut_azimuth_rad = 0.0f, double max_gap_s = kVelodyneDefaultMaxGap_s)
      : assembler_(cut_azimuth_rad), max_gap_s_(max_gap_s) {}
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
    const double t_s = packet_time_s(packet_.timestamp_us_of_hour, clock_unix_ns);
    if (have_last_ && (t_s - last_t_s_ > max_gap_s_ || last_t_s_ - t_s > max_gap_s_)) {
      // The caller has read the last completed frame already, so a reset
      // only forgets the revolution in progress.
      assembler_.reset();
      ++stats_.gaps;
    }
    have_last_ = true;
    last_t_s_ = t_s;
    *frame_ready = assembler_.add(packet_, t_s);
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
  /// Their firing times after frame_time_gpst_s() (seconds, same order), for motion compensation.
  std::size_t copy_frame_times(float* out, std::size_t capacity) const {
    const std::size_t n = frame_size() < capacity ? frame_size() : capacity;
    const VelodynePoint* p = assembler_.frame();
    for (std::size_t i = 0; i < n; ++i) out[i] = p[i].time_s;
    return n;
  }
  const VelodyneFrameSourceStats& stats() const { return stats_; }

 private:
  double packet_time_s(std::uint32_t us_of_hour, std::int64_t clock_unix_ns) {
    const GnssTime placed = velodyne_packet_gpst(us_of_hour, clock_unix_ns);
    if (!clock_decided_) {
      clock_decided_ = true;
      const GnssTime received = unix_utc_ns_to_gpst(clock_unix_ns);
      stats_.sensor_clock_offset_s = diff_s(placed, received);
      stats_.receive_clock = !(stats_.sensor_clock_offset_s <= kVelodyneMaxClockOffset_s &&
                               stats_.sensor_clock_offset_s >= -kVelodyneMaxClockOffset_s);
      anchor_gpst_ = received;
      anchor_us_ = us_of_hour;
    }
    if (!stats_.receive_clock) return placed.to_seconds();
    // Sensor microseconds since the anchor packet, across the top of its hour.
    constexpr std::uint64_t kUsPerHour = 3600000000ull;
    const std::uint64_t elapsed_us = (static_cast<std::uint64_t>(us_of_hour) + kUsPerHour - anchor_us_ % kUsPerHour) % kUsPerHour;
    return add_s(anchor_gpst_, static_cast<double>(elapsed_us) * 1e-6).to_seconds();
  }

  void count_frame() {
    ++stats_.frames;
    stats_.truncated_points += assembler_.frame_info().truncated;
  }

  VelodyneDataDecoder decoder_;
  VelodyneDataPacket packet_;
  VelodyneRevolutionAssembler<Capacity> assembler_;
  double max_gap_s_;
  bool clock_decided_ = false;
  GnssTime anchor_gpst_;
  std::uint32_t anchor_us_ = 0;
  bool have_last_ = false;
  double last_t_s_ = 0.0;
  VelodyneFrameSourceStats stats_;
};

}  // namespace skyray::hal
