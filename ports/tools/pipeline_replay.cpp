// pipeline_replay: the host twin of the LiDAR-aided ECU firmware
// (ports/baremetal, skyray_fw --pipeline). Reads the same five files (UBX,
// Velodyne pcap, Xsens MTData2, odometry records, rig records) through the
// same hal/app LidarAidedRunner and prints the same lines per epoch
// (hal/app/pipeline_line.hpp: four methods + the classification counts).
// --capacity and --frame-points set the map and frame sizes at run time, so
// this host build (whatever its SKYRAY_CONFIG) reproduces the firmware's
// configuration; `skyray_fw --config` prints the values to pass.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "hal/app/lidar_aided_runner.hpp"
#include "hal/app/pipeline_line.hpp"
#include "core/map/map_storage.hpp"
#include "ports/lidar_io/map_arena.hpp"
#include "skyray/config.hpp"

namespace {

using namespace skyray;

/// A file as a byte source; at most `chunk` bytes per read (shows the output does not depend on it).
class FileSource final : public hal::ByteSource {
 public:
  FileSource(std::FILE* f, std::size_t chunk) : f_(f), chunk_(chunk) {}
  std::size_t read(std::uint8_t* out, std::size_t max) override {
    return std::fread(out, 1, max < chunk_ ? max : chunk_, f_);
  }

 private:
  std::FILE* f_;
  std::size_t chunk_;
};

class StdoutLines final : public hal::EpochOutputSink {
 public:
  void on_epoch(const ObsEpoch& epoch, const EpochOutput& out) override {
    char line[hal::kPipelineLineMax];
    for (int m = 0; m < kNumMethods; ++m)
      if (hal::format_method_line(epoch, out, static_cast<Method>(m), line, sizeof line) > 0) std::fputs(line, stdout);
    if (hal::format_classes_line(epoch, out, line, sizeof line) > 0) std::fputs(line, stdout);
  }
};

int usage() {
  std::fprintf(stderr,
               "usage: pipeline_replay <gnss.ubx> <lidar.pcap> <mt.bin> <odom.bin> <rig.bin> [--systems GCE]\n"
               "         [--model VLP-16|HDL-32E] [--capacity frames:points:slots:bricks[:voxels]] [--frame-points N] [--chunk N]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 6) return usage();
  using Runner = hal::LidarAidedRunner<config::kRevolutionPoints>;
  hal::LidarAidedConfig cfg;
  cfg.params.spp.systems = system_bit(GnssSystem::kGps) | system_bit(GnssSystem::kGalileo) |
                           system_bit(GnssSystem::kBeidou);
  hal::VelodyneModel model = config::kLidarLasers == 16 ? hal::VelodyneModel::kVlp16 : hal::VelodyneModel::kHdl32e;
  ports::MapCapacity cap;
  std::size_t frame_points = config::kRevolutionPoints, chunk = 4096;
  for (int i = 6; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (std::strcmp(argv[i], "--systems") == 0 && has_value) {
      if (hal::parse_system_letters(argv[++i], &cfg.params.spp.systems) != Status::kOk) return usage();
    } else if (std::strcmp(argv[i], "--model") == 0 && has_value) {
      const std::string m = argv[++i];
      if (m == "VLP-16") model = hal::VelodyneModel::kVlp16;
      else if (m == "HDL-32E") model = hal::VelodyneModel::kHdl32e;
      else return usage();
    } else if (std::strcmp(argv[i], "--capacity") == 0 && has_value) {
      // frames:points:slots:bricks[:voxels]; without voxels, the storage's default for that frame size.
      unsigned f = 0, p = 0, s = 0, b = 0, v = 0;
      const int n = std::sscanf(argv[++i], "%u:%u:%u:%u:%u", &f, &p, &s, &b, &v);
      if ((n != 4 && n != 5) || f == 0 || p == 0 || (n == 5 && v == 0)) return usage();
      cap.frames = f, cap.points_per_frame = p, cap.grid_slots = s, cap.brick_slots = b;
      cap.voxels_per_frame = n == 5 ? v : default_voxels_per_frame(p);
    } else if (std::strcmp(argv[i], "--frame-points") == 0 && has_value) {
      frame_points = std::strtoul(argv[++i], nullptr, 10);
    } else if (std::strcmp(argv[i], "--chunk") == 0 && has_value) {
      chunk = std::strtoul(argv[++i], nullptr, 10);
      if (chunk == 0) chunk = 1;
    } else {
      return usage();
    }
  }
  std::FILE* files[5];
  for (int k = 0; k < 5; ++k) {
    files[k] = std::fopen(argv[1 + k], "rb");
    if (files[k] == nullptr) {
      std::fprintf(stderr, "pipeline_replay: %s: cannot open\n", argv[1 + k]);
      return 2;
    }
  }
  // The rig file: one 'R' and one 'A' record.
  hal::PoseRecordDecoder rig_dec;
  std::uint8_t rb[hal::kPoseRecordBytes];
  int rig_records = 0;
  while (std::fread(rb, 1, sizeof rb, files[4]) == sizeof rb) {
    hal::PoseRecord rec;
    bool ready = false;
    rig_dec.consume(rb, sizeof rb, &rec, &ready);
    if (ready && hal::apply_rig_record(rec, &cfg) == Status::kOk) ++rig_records;
  }
  if (rig_records != 2) {
    std::fprintf(stderr, "pipeline_replay: %s: want one 'R' and one 'A' record\n", argv[5]);
    return 2;
  }
  FileSource gnss(files[0], chunk), lidar(files[1], chunk), xsens(files[2], chunk), odo(files[3], chunk);
  hal::LidarAidedSources src;
  src.gnss = &gnss, src.lidar = &lidar, src.xsens = &xsens, src.odometry = &odo;
  ports::MapArena arena(cap);
  auto runner = std::make_unique<Runner>();
  const Status st = runner->init(cfg, arena.view(), model, frame_points, src);
  if (st != Status::kOk) {
    std::fprintf(stderr, "pipeline_replay: init: %s\n", to_string(st));
    return 2;
  }
  StdoutLines lines;
  while (runner->step(&lines)) {
  }
  const auto& rs = runner->stats();
  const auto& es = runner->engine().stats();
  std::fprintf(stderr,
               "pipeline_replay (%s build): %u epochs, %u frames (%u truncated, %u rejected), %u attitude, %u odometry, "
               "%u ephemerides, epoch overruns %u, out-of-order samples %u; map %u frames x %u points / %u voxels, "
               "%u slots, %u bricks (%.1f MB)\n",
               config::kName, rs.epochs, rs.frames, rs.frames_truncated, es.frames_rejected, rs.attitude_samples,
               rs.odometry_samples, es.ephemerides, es.epoch_overruns, runner->engine().history_out_of_order(),
               cap.frames, cap.points_per_frame, cap.voxels_per_frame, cap.grid_slots, cap.brick_slots,
               static_cast<double>(arena.bytes()) / 1e6);
  for (std::FILE* f : files) std::fclose(f);
  return es.epoch_overruns == 0 ? 0 : 3;
}
