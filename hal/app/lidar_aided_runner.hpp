// The ECU main loop's data logic for the LiDAR-aided path: four byte streams
// (u-blox UBX, Velodyne packets in a pcap capture, Xsens Xbus/MTData2, binary
// odometry records) are decoded one item at a time and the items are handed
// to LidarAidedEngine in time order. The firmware (ports/baremetal) and the
// host replay (ports/tools/pipeline_replay) run this same class, so for the
// same bytes they make the same calls in the same order, whatever the read
// sizes of their sources.
//
// Order. Each stream holds at most one decoded item; an item is dispatched
// only when every stream that has not ended holds one, and the smallest key
// goes first (ties: odometry, attitude, frame, epoch). Keys: a sample's time;
// a frame's first-firing time + kSensorWaitS; an epoch's time + kSensorWaitS.
// So a frame with t_f <= t enters the map before epoch t (skyray run's rule)
// and every attitude/odometry sample up to t + kSensorWaitS is in before the
// pose of an epoch or frame at t is interpolated: on the car this is the
// latency an epoch waits for the sensors that bracket it.
//
// Why "at most one item per stream" holds: the pcap, Xbus and pose decoders
// stop right after an item; UBX bytes are fed kUbxFeedBytes at a time, fewer
// than the smallest RXM-RAWX frame (24 bytes), so one feed ends at most one epoch.
#pragma once
#include <cstddef>
#include <cstdint>

#include "hal/app/lidar_aided_engine.hpp"
#include "hal/app/pose_record.hpp"
#include "hal/app/velodyne_frame_source.hpp"
#include "hal/app/xsens_attitude_source.hpp"
#include "hal/pcap/capture_reader.hpp"
#include "hal/pcap/udp_extractor.hpp"
#include "hal/velodyne/velodyne_types.hpp"
#include "hal/ubx/ubx_decoder.hpp"

namespace skyray::hal {

/// Where a stream's bytes come from (firmware: a semihosting file behind an
/// ISR-fed ring; host: a file). read() returns 0 only at the end of the stream.
class ByteSource {
 public:
  virtual std::size_t read(std::uint8_t* out, std::size_t max) = 0;

 protected:
  ~ByteSource() = default;
};

/// Receives each processed epoch (firmware: semihosting lines; host: stdout).
class EpochOutputSink {
 public:
  virtual void on_epoch(const ObsEpoch& epoch, const EpochOutput& out) = 0;

 protected:
  ~EpochOutputSink() = default;
};

struct LidarAidedSources {
  ByteSource* gnss = nullptr;      ///< UBX (RXM-RAWX, RXM-SFRBX)
  ByteSource* lidar = nullptr;     ///< pcap/pcapng of Velodyne data packets (UDP port 2368)
  ByteSource* xsens = nullptr;     ///< Xbus frames with MTData2 (UtcTime, SampleTimeFine, Quaternion)
  ByteSource* odometry = nullptr;  ///< 'O' pose records (pose_record.hpp)
};

struct LidarAidedRunnerStats {
  std::uint32_t attitude_samples = 0, odometry_samples = 0, frames = 0, epochs = 0;
  std::uint32_t frames_truncated = 0;  ///< frames cut to the frame point limit
  std::uint32_t non_velodyne = 0;      ///< captured frames that were not a 1206-byte datagram to port 2368
};

inline constexpr double kSensorWaitS = 0.2;      ///< > the slowest pose stream's period (10 Hz odometry)
inline constexpr std::size_t kUbxFeedBytes = 16;  ///< < the smallest RXM-RAWX frame

template <std::size_t RevolutionCapacity>
class LidarAidedRunner {
 public:
  LidarAidedRunner() : ubx_(engine_.gnss_sink()) {}
  LidarAidedRunner(const LidarAidedRunner&) = delete;
  LidarAidedRunner& operator=(const LidarAidedRunner&) = delete;

  /// frame_point_limit (<= RevolutionCapacity): points of a frame handed to the
  /// map, so a host build with bigger buffers can reproduce a smaller target.
  Status init(const LidarAidedConfig& config, const MapStorageView& map, VelodyneModel model,
              std::size_t frame_point_limit, const LidarAidedSources& sources) {
    if (frame_point_limit == 0 || frame_point_limit > RevolutionCapacity) return Status::kInvalidArgument;
    if (!sources.gnss || !sources.lidar || !sources.xsens || !sources.odometry) return Status::kInvalidArgument;
    limit_ = frame_point_limit;
    src_ = sources;
    const LaserCalibration cal =
        model == VelodyneModel::kVlp16 ? default_vlp16_calibration() : default_hdl32e_calibration();
    Status s = lidar_.init(model, cal, VelodyneDecoderConfig());
    if (s != Status::kOk) return s;
    return engine_.init(config, map);
  }

  /// One dispatch (the firmware's main-loop step). False once every stream has ended.
  bool step(EpochOutputSink* sink) {
    fill_gnss();
    fill_lidar();
    fill_xsens();
    fill_odometry();
    // Stream order = tie order: odometry, attitude, frame, epoch.
    int best = -1;
    double best_key = 0.0;
    const bool have[4] = {odo_.held, att_.held, frame_held_, engine_.has_epoch()};
    const double keys[4] = {odo_pose_.t_s, att_sample_.t_gpst_s, frame_t_ + kSensorWaitS,
                            engine_.has_epoch() ? engine_.held_epoch_time_s() + kSensorWaitS : 0.0};
    for (int i = 0; i < 4; ++i)
      if (have[i] && (best < 0 || keys[i] < best_key)) best = i, best_key = keys[i];
    if (best < 0) return false;  // every stream ended
    switch (best) {
      case 0:
        engine_.add_odometry(odo_pose_);
        odo_.held = false;
        ++stats_.odometry_samples;
        break;
      case 1: {
        TimedPose p;
        p.t_s = att_sample_.t_gpst_s;
        p.q = Eigen::Quaterniond(att_sample_.q_wxyz[0], att_sample_.q_wxyz[1], att_sample_.q_wxyz[2],
                                 att_sample_.q_wxyz[3]);
        engine_.add_attitude(p);
        att_.held = false;
        ++stats_.attitude_samples;
        break;
      }
      case 2: {
        if (lidar_.frame_size() > limit_) ++stats_.frames_truncated;
        const std::size_t n = lidar_.copy_frame(points_, limit_);
        lidar_.copy_frame_times(times_, limit_);
        engine_.add_frame(frame_t_, Span<const LidarPoint>(points_, n), Span<const float>(times_, n));
        frame_held_ = false;
        ++stats_.frames;
        break;
      }
      default: {
        const EpochOutput& out = engine_.process_held_epoch();
        ++stats_.epochs;
        if (sink != nullptr) sink->on_epoch(engine_.last_epoch(), out);
        break;
      }
    }
    return true;
  }

  const LidarAidedEngine& engine() const { return engine_; }
  const LidarAidedRunnerStats& stats() const { return stats_; }
  const VelodyneFrameSourceStats& lidar_stats() const { return lidar_.stats(); }
  const XsensAttitudeStats& xsens_stats() const { return xsens_.stats(); }
  const UbxDecoder& ubx() const { return ubx_; }

 private:
  /// A stream's read-ahead: bytes read from the source but not yet consumed.
  struct Pending {
    std::uint8_t buf[256];
    std::size_t head = 0, end = 0;
    bool eof = false;   ///< the source returned 0
    bool held = false;  ///< a decoded item waits for dispatch
    bool refill(ByteSource* s) {
      if (head < end) return true;
      if (eof) return false;
      head = 0;
      end = s->read(buf, sizeof buf);
      if (end == 0) eof = true;
      return end > 0;
    }
  };

  void fill_gnss() {
    while (!engine_.has_epoch() && !gnss_eof_) {
      std::uint8_t b[kUbxFeedBytes];
      const std::size_t n = src_.gnss->read(b, sizeof b);
      if (n == 0) {
        gnss_eof_ = true;
        ubx_.flush();
      } else {
        ubx_.feed(b, n);
      }
    }
  }

  void fill_lidar() {
    while (!frame_held_ && !lidar_eof_) {
      if (!lid_.refill(src_.lidar)) {
        lidar_eof_ = true;
        if (lidar_.flush()) hold_frame();
        return;
      }
      CapturedFrame cf;
      bool ready = false;
      const std::size_t used = capture_.consume(lid_.buf + lid_.head, lid_.end - lid_.head, cf, ready);
      if (used == 0 && !ready) {  // a broken capture: nothing more will come out of it
        lid_.head = lid_.end;
        lid_.eof = true;
        continue;
      }
      lid_.head += used;
      if (!ready) continue;
      UdpDatagram d;
      if (extract_udp_ipv4(cf.link_type, cf.data, cf.captured_length, d) != UdpExtractResult::kOk ||
          d.dst_port != kVelodyneDataPort || d.payload_size != kVelodyneDataPacketBytes) {
        ++stats_.non_velodyne;
        continue;
      }
      bool frame_ready = false;
      lidar_.add_packet(d.payload, d.payload_size, static_cast<std::int64_t>(cf.timestamp_ns), &frame_ready);
      if (frame_ready) hold_frame();
    }
  }
  void hold_frame() {
    frame_t_ = lidar_.frame_time_gpst_s();
    frame_held_ = true;
  }

  void fill_xsens() {
    while (!att_.held && att_.refill(src_.xsens)) {
      bool ready = false;
      att_.head += xsens_.consume(att_.buf + att_.head, att_.end - att_.head, &att_sample_, &ready);
      att_.held = ready;
    }
  }

  void fill_odometry() {
    while (!odo_.held && odo_.refill(src_.odometry)) {
      bool ready = false;
      PoseRecord rec;
      odo_.head += poses_.consume(odo_.buf + odo_.head, odo_.end - odo_.head, &rec, &ready);
      if (!ready || rec.kind != 'O') continue;
      odo_pose_.t_s = rec.v[0];
      odo_pose_.q = Eigen::Quaterniond(rec.v[1], rec.v[2], rec.v[3], rec.v[4]);
      odo_pose_.t_m = Eigen::Vector3d(rec.v[5], rec.v[6], rec.v[7]);
      odo_.held = true;
    }
  }

  LidarAidedEngine engine_;
  UbxDecoder ubx_;
  CaptureReaderWithBuffer<2048> capture_;
  VelodyneFrameSource<RevolutionCapacity> lidar_;
  XsensAttitudeSource xsens_;
  PoseRecordDecoder poses_;
  LidarAidedSources src_;
  std::size_t limit_ = RevolutionCapacity;
  Pending lid_, att_, odo_;
  bool gnss_eof_ = false, lidar_eof_ = false, frame_held_ = false;
  double frame_t_ = 0.0;
  XsensAttitudeSample att_sample_;
  TimedPose odo_pose_;
  LidarPoint points_[RevolutionCapacity];
  float times_[RevolutionCapacity];  // their firing times (motion compensation)
  LidarAidedRunnerStats stats_;
};

}  // namespace skyray::hal
