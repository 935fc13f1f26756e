// Binary pose records: how the ECU receives LiDAR odometry (pose of L in the
// odometry/map frame) from the module that computes it, and its rig
// calibration. Odometry is not a device protocol: on the car it comes from
// the scan-to-map registration (issue 8) over an internal link; until then
// the firmware and the host replay read the dataset's odom/poses.tum
// converted to these records (ports/tools/dataset_streams).
//
// Record (little-endian, 72 bytes): magic 'S','K','P', kind, 4 bytes zero,
// then 8 float64:
//   'O' odometry: t_gpst_s, qw, qx, qy, qz, x_m, y_m, z_m (pose of L in the odometry frame)
//   'R' LiDAR extrinsics: qw, qx, qy, qz (rotation L -> B), x_m, y_m, z_m (L origin in B), 0
//   'A' antenna lever arm: x_m, y_m, z_m (antenna in B), 0 ...
// A rig file is one 'R' and one 'A' record. Doubles travel as their bits, so
// the firmware and the host see identical values (no text parsing on the ECU).
#pragma once
#include <cstddef>
#include <cstdint>

#include "core/common/status.hpp"

namespace skyray::hal {

inline constexpr std::size_t kPoseRecordBytes = 72;

struct PoseRecord {
  char kind = 0;          ///< 'O' odometry pose, 'R' LiDAR extrinsics, 'A' antenna lever arm
  double v[8] = {0, 0, 0, 0, 0, 0, 0, 0};
};

/// Writes one record into out[0..72).
void encode_pose_record(const PoseRecord& rec, std::uint8_t* out);

struct PoseRecordStats {
  std::uint32_t records = 0;
  std::uint32_t bad_magic = 0;  ///< 72-byte blocks without the magic (dropped; no resync: a trusted link)
};

/// Incremental decoder: consume() stops right after a complete record.
class PoseRecordDecoder {
 public:
  /// Returns the bytes used; *ready says whether *rec was filled.
  std::size_t consume(const std::uint8_t* data, std::size_t n, PoseRecord* rec, bool* ready);
  const PoseRecordStats& stats() const { return stats_; }

 private:
  std::uint8_t buf_[kPoseRecordBytes] = {};
  std::size_t have_ = 0;
  PoseRecordStats stats_;
};

}  // namespace skyray::hal
