// dataset_streams: the two inputs of the ECU's LiDAR-aided path that are not
// device streams, made from a dataset folder (docs/dataset-format.md), for the
// firmware (ports/baremetal, --pipeline) and its host replay (pipeline_replay):
//   <out>/odom.bin  odom/poses.tum as 'O' pose records (hal/app/pose_record.hpp)
//   <out>/rig.bin   dataset.yaml extrinsics as one 'R' and one 'A' record
// The device streams come from the simulator: `skyray sim --pcap --ubx --xsens`
// writes lidar/drive.pcap, gnss/raw.ubx and ahrs/mt.bin.
#include <cstdio>
#include <string>
#include <vector>

#include "hal/app/pose_record.hpp"
#include "ports/dataset/dataset_config.hpp"
#include "ports/lidar_io/sensor_track_readers.hpp"

namespace {

using namespace skyray;

bool write_records(const std::string& path, const std::vector<hal::PoseRecord>& recs) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return false;
  std::uint8_t b[hal::kPoseRecordBytes];
  for (const hal::PoseRecord& r : recs) {
    hal::encode_pose_record(r, b);
    std::fwrite(b, 1, sizeof b, f);
  }
  return std::fclose(f) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: dataset_streams <dataset-dir> <out-dir>\n");
    return 2;
  }
  const std::string out = argv[2];
  ports::ParseError pe;
  ports::DatasetConfig cfg;
  if (!ports::load_dataset_config(argv[1], false, &cfg, &pe)) {
    std::fprintf(stderr, "dataset_streams: %s\n", pe.to_string().c_str());
    return 2;
  }
  std::vector<TimedPose> odo;
  if (!ports::read_poses_tum(cfg.odometry, &odo, &pe)) {
    std::fprintf(stderr, "dataset_streams: %s\n", pe.to_string().c_str());
    return 2;
  }
  std::vector<hal::PoseRecord> recs;
  for (const TimedPose& p : odo) {
    hal::PoseRecord r;
    r.kind = 'O';
    const double v[8] = {p.t_s, p.q.w(), p.q.x(), p.q.y(), p.q.z(), p.t_m.x(), p.t_m.y(), p.t_m.z()};
    for (int i = 0; i < 8; ++i) r.v[i] = v[i];
    recs.push_back(r);
  }
  if (!write_records(out + "/odom.bin", recs)) {
    std::fprintf(stderr, "dataset_streams: %s/odom.bin: cannot write\n", out.c_str());
    return 2;
  }
  const auto& ex = cfg.extrinsics;
  hal::PoseRecord rig, arm;
  rig.kind = 'R';
  for (int i = 0; i < 4; ++i) rig.v[i] = ex.lidar_to_body_quat_wxyz[static_cast<std::size_t>(i)];
  for (int i = 0; i < 3; ++i) rig.v[4 + i] = ex.lidar_in_body_m[static_cast<std::size_t>(i)];
  arm.kind = 'A';
  for (int i = 0; i < 3; ++i) arm.v[i] = ex.antenna_in_body_m[static_cast<std::size_t>(i)];
  if (!write_records(out + "/rig.bin", {rig, arm})) {
    std::fprintf(stderr, "dataset_streams: %s/rig.bin: cannot write\n", out.c_str());
    return 2;
  }
  std::printf("dataset_streams: %zu odometry records, rig -> %s\n", odo.size(), out.c_str());
  return 0;
}
