#include "ports/report/run_inputs.hpp"

#include "ports/lidar_io/point_file_reader.hpp"
#include "ports/lidar_io/sensor_track_readers.hpp"
#include "ports/rinex/rinex_obs_reader.hpp"
#include "ports/streams/ubx_log_reader.hpp"
#include "ports/streams/velodyne_capture_frames.hpp"
#include "ports/streams/xsens_attitude_reader.hpp"

namespace skyray::ports {

GnssInput::GnssInput() = default;
GnssInput::~GnssInput() = default;

bool GnssInput::open(const DatasetConfig& cfg, NavData* nav, std::vector<std::string>* warnings, ParseError* err) {
  if (!cfg.gnss_ubx.empty()) {
    file_ = cfg.gnss_ubx;
    ubx_ = std::make_unique<UbxLogReader>();
    if (!ubx_->open(cfg.gnss_ubx, nav, err)) return false;
    warnings->insert(warnings->end(), ubx_->warnings().begin(), ubx_->warnings().end());
  } else {
    file_ = cfg.gnss_obs;
    for (const std::string& f : cfg.gnss_nav)
      if (!read_rinex_nav(f, nav, err)) return false;
    rinex_ = std::make_unique<RinexObsReader>();
    if (!rinex_->open(cfg.gnss_obs, err)) return false;
  }
  nav->finalize();
  return true;
}

bool GnssInput::next(ObsEpoch* epoch, ParseError* err) {
  if (ubx_) return ubx_->next(epoch);
  return rinex_ && rinex_->next(epoch, err);
}

LidarInput::LidarInput() = default;
LidarInput::~LidarInput() = default;

bool LidarInput::open(const DatasetConfig& cfg, std::vector<std::string>* warnings, ParseError* err) {
  if (!cfg.lidar_pcap.empty()) {
    capture_ = std::make_unique<VelodyneCaptureFrameReader>();
    if (!capture_->open(cfg.lidar_pcap, cfg.lidar_model, err)) return false;
    collect_warnings(warnings);
    return true;
  }
  return read_frames_csv(cfg.lidar_frames, &frames_, err);
}

bool LidarInput::peek(double* t_s) {
  if (capture_) return capture_->peek(t_s);
  if (next_ >= frames_.size()) return false;
  *t_s = frames_[next_].t_s;
  return true;
}

bool LidarInput::next(double* t_s, std::vector<LidarPoint>* points, ParseError* err, std::vector<float>* times) {
  if (times != nullptr) times->clear();
  if (capture_) return capture_->next(t_s, points, times);
  if (next_ >= frames_.size()) return false;
  *t_s = frames_[next_].t_s;
  return read_point_file(frames_[next_++].path, points, err, times);
}

bool LidarInput::skip() {
  if (capture_) {
    double t_s = 0.0;
    std::vector<LidarPoint> scratch;
    return capture_->next(&t_s, &scratch);
  }
  if (next_ >= frames_.size()) return false;
  ++next_;
  return true;
}

void LidarInput::collect_warnings(std::vector<std::string>* warnings) {
  if (!capture_) return;
  const auto& w = capture_->warnings();
  for (; warnings_taken_ < w.size(); ++warnings_taken_) warnings->push_back(w[warnings_taken_]);
}

bool load_attitude(const DatasetConfig& cfg, std::vector<TimedPose>* out, std::vector<std::string>* warnings,
                   ParseError* err) {
  if (!cfg.xsens.empty()) return read_xsens_attitude(cfg.xsens, out, warnings, err);
  return read_attitude_csv(cfg.attitude, out, err);
}

}  // namespace skyray::ports
