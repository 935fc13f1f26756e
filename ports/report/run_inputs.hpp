// The dataset's time-tagged inputs of `skyray run`, from whichever form
// dataset.yaml names: GNSS from RINEX obs + nav or a u-blox log (gnss.ubx),
// LiDAR frames from frames.csv + PCD/KITTI or a Velodyne capture
// (lidar.pcap + lidar.model), attitude from attitude.csv or an Xsens stream
// (xsens). Both forms give the run driver the same in-memory values:
// ObsEpoch + NavData, (GPST time, points in frame L), TimedPose B -> ENU.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "core/gnss/observation.hpp"
#include "core/map/lidar_frame.hpp"
#include "core/pipeline/pose_interpolation.hpp"
#include "ports/common/parse_error.hpp"
#include "ports/dataset/dataset_config.hpp"
#include "ports/rinex/rinex_nav_reader.hpp"

namespace skyray::ports {

class RinexObsReader;
class UbxLogReader;
class VelodyneCaptureFrameReader;
struct FrameEntry;

class GnssInput {
 public:
  GnssInput();
  ~GnssInput();
  /// Fills and finalizes *nav. Damage that is not fatal goes to *warnings.
  bool open(const DatasetConfig& cfg, NavData* nav, std::vector<std::string>* warnings, ParseError* err);
  /// False at the end (err unset) or on a malformed file (err set).
  bool next(ObsEpoch* epoch, ParseError* err);
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::unique_ptr<RinexObsReader> rinex_;
  std::unique_ptr<UbxLogReader> ubx_;
};

class LidarInput {
 public:
  LidarInput();
  ~LidarInput();
  bool open(const DatasetConfig& cfg, std::vector<std::string>* warnings, ParseError* err);
  /// GPST time of the next frame; false when there is none.
  bool peek(double* t_s);
  /// The next frame's points (frame L). False with err set on a bad point file.
  /// times (may be null): per-point firing time after t_s where the input has
  /// it (PCD `time` field); cleared otherwise (e.g. pcap: not plumbed yet).
  bool next(double* t_s, std::vector<LidarPoint>* points, ParseError* err, std::vector<float>* times = nullptr);
  /// Passes over the next frame without reading its point file (a capture
  /// still decodes it). False when there is none.
  bool skip();
  /// Warnings found while reading (a capture reports damage as it goes).
  void collect_warnings(std::vector<std::string>* warnings);

 private:
  std::vector<FrameEntry> frames_;
  std::size_t next_ = 0;
  std::unique_ptr<VelodyneCaptureFrameReader> capture_;
  std::size_t warnings_taken_ = 0;
};

/// attitude.csv or the xsens stream, whichever dataset.yaml names.
bool load_attitude(const DatasetConfig& cfg, std::vector<TimedPose>* out, std::vector<std::string>* warnings,
                   ParseError* err);

}  // namespace skyray::ports
