#include "hal/app/lidar_aided_engine.hpp"

namespace skyray::hal {

Status apply_rig_record(const PoseRecord& rec, LidarAidedConfig* config) {
  if (rec.kind == 'A') {
    config->antenna_in_body_m = Eigen::Vector3d(rec.v[0], rec.v[1], rec.v[2]);
    return Status::kOk;
  }
  if (rec.kind != 'R') return Status::kInvalidArgument;
  const Eigen::Quaterniond q(rec.v[0], rec.v[1], rec.v[2], rec.v[3]);
  if (!(q.norm() > 0.99 && q.norm() < 1.01)) return Status::kInvalidArgument;
  config->q_body_lidar = q;
  config->lidar_in_body_m = Eigen::Vector3d(rec.v[4], rec.v[5], rec.v[6]);
  return Status::kOk;
}

LidarAidedEngine::LidarAidedEngine() : adapter_(this) {}

void LidarAidedEngine::SinkAdapter::on_ephemeris(const KeplerEphemeris& eph) {
  ++self->stats_.ephemerides;
  self->table_.insert(eph);
}

Status LidarAidedEngine::init(const LidarAidedConfig& config, const MapStorageView& map) {
  config_ = config;
  PipelineSensors sensors;
  sensors.q_body_lidar = config.q_body_lidar;
  sensors.lidar_in_body_m = config.lidar_in_body_m;
  sensors.antenna_in_body_m = config.antenna_in_body_m;
  sensors.odometry = odometry_.span();
  sensors.attitude = attitude_.span();
  held_ = false;
  stats_ = LidarAidedStats();
  return pipeline_.init(config.params, map, sensors);
}

void LidarAidedEngine::update_tracks() { pipeline_.set_tracks(odometry_.span(), attitude_.span()); }

void LidarAidedEngine::add_attitude(const TimedPose& q_enu_body) {
  if (attitude_.push(q_enu_body)) update_tracks();
}

void LidarAidedEngine::add_odometry(const TimedPose& pose_map_lidar) {
  if (odometry_.push(pose_map_lidar)) update_tracks();
}

InsertReport LidarAidedEngine::add_frame(double t_s, Span<const LidarPoint> points, Span<const float> point_time_s) {
  const InsertReport r = pipeline_.insert_frame(t_s, points, nullptr, point_time_s);
  if (r.status == Status::kOk || r.status == Status::kCapacityExceeded) ++stats_.frames;
  else ++stats_.frames_rejected;
  return r;
}

void LidarAidedEngine::hold_epoch(const ObsEpoch& epoch) {
  if (held_) {
    ++stats_.epoch_overruns;
    return;
  }
  // Systems outside the configuration are dropped first (as UbxPositionEngine does).
  epoch_.time = epoch.time;
  epoch_.flag = epoch.flag;
  int m = 0;
  for (int i = 0; i < epoch.n && i < kMaxObsPerEpoch; ++i)
    if (system_bit(epoch.sats[i].sat.sys) & config_.params.spp.systems) epoch_.sats[m++] = epoch.sats[i];
  epoch_.n = m;
  held_ = true;
}

const EpochOutput& LidarAidedEngine::process_held_epoch() {
  NavView nav;
  nav.eph = table_.view();
  nav.ion_gps = ion_gps_;
  nav.ion_bds = ion_bds_;
  pipeline_.process_epoch(epoch_, nav, Span<const OracleLabel>(), &out_);
  held_ = false;
  ++stats_.epochs;
  return out_;
}

}  // namespace skyray::hal
