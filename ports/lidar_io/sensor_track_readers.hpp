// Time-tagged sensor files of the dataset format (dataset-format.md):
// lidar/frames.csv `t,file`, ahrs/attitude.csv `t,qw,qx,qy,qz` (B -> ENU),
// odom/poses.tum `t tx ty tz qx qy qz qw` (pose of L in the odometry frame),
// truth/nlos.csv `t,sat,los,delay_m[,kind,block_height_m]`.
// Every reader checks that times increase and names file, line and field on error.
#pragma once
#include <string>
#include <vector>

#include "core/gnss/sat_id.hpp"
#include "core/pipeline/pose_interpolation.hpp"
#include "ports/common/parse_error.hpp"

namespace skyray::ports {

struct FrameEntry {
  double t_s = 0.0;
  std::string path;  ///< resolved against the folder of frames.csv
};

struct NlosTruthRow {
  double t_s = 0.0;
  SatId sat;
  int los = -1;          ///< 1 clear, 0 blocked, -1 unknown
  bool has_delay = false;
  double delay_m = 0.0;
  std::string kind;      ///< los | reflected | diffracted | "" when absent
};

bool read_frames_csv(const std::string& path, std::vector<FrameEntry>* out, ParseError* err);
bool read_attitude_csv(const std::string& path, std::vector<TimedPose>* out, ParseError* err);
bool read_poses_tum(const std::string& path, std::vector<TimedPose>* out, ParseError* err);
/// Rows sorted by (t, sat) on return.
bool read_nlos_csv(const std::string& path, std::vector<NlosTruthRow>* out, ParseError* err);

}  // namespace skyray::ports
