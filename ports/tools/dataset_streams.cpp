// dataset_streams: the non-GNSS byte streams of the ECU's LiDAR-aided path,
// made from a dataset folder (docs/dataset-format.md), for the firmware
// (ports/baremetal, --pipeline) and its host replay (pipeline_replay):
//   <out>/odom.bin  odom/poses.tum as 'O' pose records (hal/app/pose_record.hpp)
//   <out>/rig.bin   dataset.yaml extrinsics as one 'R' and one 'A' record
//   <out>/mt.bin    ahrs/attitude.csv as Xbus MTData2 (UtcTime + SampleTimeFine +
//                   float64 Quaternion, ENU), unless the dataset already has an
//                   Xsens stream (dataset.yaml `xsens:`), which is then copied.
// The UBX stream comes from rinex_to_ubx, the Velodyne capture from `skyray sim --pcap`.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "core/time/gnss_time.hpp"
#include "hal/app/pose_record.hpp"
#include "hal/xsens/mtdata2_writer.hpp"
#include "hal/xsens/xbus_framer.hpp"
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

/// One MTData2 frame per attitude sample: the calendar UTC of its GPST time
/// (valid flag set) and SampleTimeFine counting 100 us from the first sample.
bool write_xsens(const std::string& path, const std::vector<TimedPose>& att) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return false;
  const double t0 = att.empty() ? 0.0 : att[0].t_s;
  std::uint16_t counter = 0;
  for (const TimedPose& p : att) {
    std::uint8_t data[128], frame[160];
    hal::MtData2Writer w(data, sizeof data);
    w.packet_counter(counter++);
    w.sample_time_fine(static_cast<std::uint32_t>(std::llround((p.t_s - t0) * 1e4)));
    const GnssTime utc = gpst_to_utc(GnssTime::from_seconds(p.t_s));
    int y = 0, mo = 0, d = 0, h = 0, mi = 0;
    double s = 0.0;
    to_calendar(utc, &y, &mo, &d, &h, &mi, &s);
    hal::XsensUtcTime u;
    const double whole = std::floor(s);
    u.year = static_cast<std::uint16_t>(y);
    u.month = static_cast<std::uint8_t>(mo);
    u.day = static_cast<std::uint8_t>(d);
    u.hour = static_cast<std::uint8_t>(h);
    u.minute = static_cast<std::uint8_t>(mi);
    u.second = static_cast<std::uint8_t>(whole);
    u.nanosecond = static_cast<std::uint32_t>(std::llround((s - whole) * 1e9));
    u.flags = hal::kXsensUtcValid;
    w.utc_time(u);
    const double q[4] = {p.q.w(), p.q.x(), p.q.y(), p.q.z()};
    w.quaternion(q, hal::XsensPrecision::kFloat64, hal::XsensCoordinates::kEnu);
    const auto n = hal::write_xbus_frame(hal::kXbusBusIdMaster, hal::kXbusMidMtData2, data, w.size(), frame, sizeof frame);
    if (!w.ok() || !n.ok()) return false;
    std::fwrite(frame, 1, n.value(), f);
  }
  return std::fclose(f) == 0;
}

bool copy_file(const std::string& from, const std::string& to) {
  std::ifstream in(from, std::ios::binary);
  std::ofstream out(to, std::ios::binary);
  out << in.rdbuf();
  return in.good() || in.eof() ? static_cast<bool>(out) : false;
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
  std::vector<TimedPose> odo, att;
  if (!ports::read_poses_tum(cfg.odometry, &odo, &pe) || !ports::read_attitude_csv(cfg.attitude, &att, &pe)) {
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
  const bool ok = cfg.xsens.empty() ? write_xsens(out + "/mt.bin", att) : copy_file(cfg.xsens, out + "/mt.bin");
  if (!ok) {
    std::fprintf(stderr, "dataset_streams: %s/mt.bin: cannot write\n", out.c_str());
    return 2;
  }
  std::printf("dataset_streams: %zu odometry records, %zu attitude samples (%s) -> %s\n", odo.size(), att.size(),
              cfg.xsens.empty() ? "encoded from ahrs/attitude.csv" : "copied from the dataset's Xsens stream",
              out.c_str());
  return 0;
}
