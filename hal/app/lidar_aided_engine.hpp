// The ECU's LiDAR-aided positioning path (paper sections III-V on the car):
// it listens to UbxDecoder (ephemerides and Klobuchar into a fixed table, the
// RAWX epoch held until the sensors have caught up), keeps bounded histories
// of the streamed attitude (B -> ENU) and odometry (L -> map) samples, inserts
// LiDAR frames into the sliding-window map and runs NlosPipeline (all four
// methods) on the held epoch when told to. Which item comes when is the
// runner's job (lidar_aided_runner.hpp); this class only does what it is fed.
// No heap; the map lives in caller storage (a MapStorageView).
#pragma once
#include <cstdint>

#include "core/map/sliding_window_map.hpp"
#include "core/pipeline/nlos_pipeline.hpp"
#include "hal/app/pose_history.hpp"
#include "hal/app/pose_record.hpp"
#include "hal/app/ubx_position_engine.hpp"
#include "hal/ubx/ubx_decoder.hpp"
#include "skyray/config.hpp"

namespace skyray::hal {

struct LidarAidedConfig {
  PipelineParams params = PipelineParams::skyray_mode();  ///< params.spp.systems selects the constellations
  Eigen::Quaterniond q_body_lidar = Eigen::Quaterniond::Identity();  ///< rotation L -> B
  Eigen::Vector3d lidar_in_body_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d antenna_in_body_m = Eigen::Vector3d::Zero();
};

/// Applies one rig record (pose_record.hpp: 'R' LiDAR extrinsics, 'A' antenna
/// lever arm). kInvalidArgument for another kind or a quaternion far from unit.
Status apply_rig_record(const PoseRecord& rec, LidarAidedConfig* config);

struct LidarAidedStats {
  std::uint32_t epochs = 0;           ///< epochs processed
  std::uint32_t epoch_overruns = 0;   ///< an epoch arrived while one was held (dropped; the runner prevents it)
  std::uint32_t frames = 0;           ///< frames inserted (kOk or truncated)
  std::uint32_t frames_rejected = 0;  ///< refused by the map (no pose, bad pose)
  std::uint32_t ephemerides = 0;
};

class LidarAidedEngine {
 public:
  LidarAidedEngine();
  LidarAidedEngine(const LidarAidedEngine&) = delete;
  LidarAidedEngine& operator=(const LidarAidedEngine&) = delete;

  Status init(const LidarAidedConfig& config, const MapStorageView& map);
  /// Give this to UbxDecoder.
  UbxMessageSink* gnss_sink() { return &adapter_; }

  void add_attitude(const TimedPose& q_enu_body);
  void add_odometry(const TimedPose& pose_map_lidar);
  /// One LiDAR sweep whose first firing is at t_s (GPST), points in L, and
  /// (empty, or one per point) their firing times after t_s for motion compensation.
  InsertReport add_frame(double t_s, Span<const LidarPoint> points, Span<const float> point_time_s = Span<const float>());

  bool has_epoch() const { return held_; }
  double held_epoch_time_s() const { return epoch_.time.to_seconds(); }
  /// Runs the pipeline on the held epoch and releases it. Valid until the next call.
  const EpochOutput& process_held_epoch();

  const ObsEpoch& last_epoch() const { return epoch_; }
  const LidarAidedStats& stats() const { return stats_; }
  const NlosPipeline& pipeline() const { return pipeline_; }
  std::uint32_t history_out_of_order() const { return attitude_.out_of_order() + odometry_.out_of_order(); }

 private:
  struct SinkAdapter final : UbxMessageSink {
    explicit SinkAdapter(LidarAidedEngine* e) : self(e) {}
    void on_obs_epoch(const ObsEpoch& epoch) override { self->hold_epoch(epoch); }
    void on_ephemeris(const KeplerEphemeris& eph) override;
    void on_klobuchar(const KlobucharParams& ion) override { self->ion_gps_ = ion; }
    void on_klobuchar_bds(const KlobucharParams& ion) override { self->ion_bds_ = ion; }
    LidarAidedEngine* self;
  };
  void hold_epoch(const ObsEpoch& epoch);
  void update_tracks();

  LidarAidedConfig config_;
  SinkAdapter adapter_;
  EngineEphemerisTable table_;
  KlobucharParams ion_gps_, ion_bds_;
  PoseHistory<config::kAttitudeSamples> attitude_;
  PoseHistory<config::kOdometrySamples> odometry_;
  NlosPipeline pipeline_;
  ObsEpoch epoch_;  // the held epoch, restricted to the configured systems
  bool held_ = false;
  EpochOutput out_;
  LidarAidedStats stats_;
};

}  // namespace skyray::hal
