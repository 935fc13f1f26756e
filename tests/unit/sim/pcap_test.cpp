// Velodyne pcap output decoded here independently (libpcap record layout,
// Ethernet/IPv4/UDP headers, HDL-32E/VLP-16 block layout of protocols.md 2.1)
// and compared, firing by firing, with the PCD points of the same sweep.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "hal/velodyne/data_packet_decoder.hpp"
#include "hal/velodyne/laser_calibration.hpp"
#include "ports/sim/city_builder.hpp"
#include "ports/sim/lidar_sim.hpp"
#include "ports/sim/velodyne_pcap_writer.hpp"
#include "tests/unit/sim/scratch_dir.hpp"

namespace fs = std::filesystem;

namespace skyray::sim {
namespace {

unsigned le16(const unsigned char* b) { return static_cast<unsigned>(b[0] | (b[1] << 8)); }
std::uint32_t le32(const unsigned char* b) {
  return static_cast<std::uint32_t>(b[0]) | (static_cast<std::uint32_t>(b[1]) << 8) |
         (static_cast<std::uint32_t>(b[2]) << 16) | (static_cast<std::uint32_t>(b[3]) << 24);
}

struct Decoded {
  double range_m, azimuth_deg, elevation_deg;
};

void check_model(const LidarModel& model, unsigned product_id) {
  PresetParams preset;
  ASSERT_TRUE(preset_by_name("medium", &preset));
  const Scene scene = build_city(preset, 9, 10.0);
  const VehicleRig rig = VehicleRig::standard();
  QueryScratch scratch;
  scene.make_scratch(&scratch);
  const fs::path file = test::scratch_path("skyray_sim_" + model.name + ".pcap");
  VelodynePcapWriter w;
  ASSERT_TRUE(w.open(file.string(), model, 1275188580.0));
  std::vector<LidarPoint> first_points;
  for (int k = 0; k < 2; ++k) {
    LidarFrameSpec spec;
    spec.t_start_s = 2.0 + 0.1 * k;
    spec.seed = 9;
    spec.index = static_cast<std::uint64_t>(k);
    spec.noise = false;
    LidarRawSweep raw;
    const std::vector<LidarPoint> pts = simulate_lidar_frame(scene, rig, model, spec, &scratch, &raw);
    if (k == 0) first_points = pts;
    ASSERT_TRUE(w.add_sweep(raw));
  }
  ASSERT_TRUE(w.close());

  std::ifstream in(file, std::ios::binary);
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  fs::remove(file);
  ASSERT_GT(bytes.size(), 24u);
  EXPECT_EQ(le32(bytes.data()), 0xA1B2C3D4u);
  EXPECT_EQ(le32(bytes.data() + 20), 1u);  // Ethernet
  const int lasers = static_cast<int>(model.elevation_deg.size());
  const double rate_deg_per_us = 360.0 * model.rate_hz * 1e-6;
  std::vector<Decoded> fired;
  std::size_t off = 24;
  long packets = 0;
  std::uint32_t last_stamp = 0;
  while (off + 16 <= bytes.size()) {
    const std::uint32_t incl = le32(bytes.data() + off + 8);
    ASSERT_EQ(incl, 1248u);
    ASSERT_LE(off + 16 + incl, bytes.size());
    const unsigned char* eth = bytes.data() + off + 16;
    EXPECT_EQ((eth[12] << 8) | eth[13], 0x0800);
    const unsigned char* ip = eth + 14;
    EXPECT_EQ(ip[9], 17);
    // IPv4 header checksum must verify to 0xFFFF.
    std::uint32_t sum = 0;
    for (int i = 0; i < 20; i += 2) sum += static_cast<std::uint32_t>((ip[i] << 8) | ip[i + 1]);
    while (sum >> 16) sum = (sum & 0xFFFF) + (sum >> 16);
    EXPECT_EQ(sum, 0xFFFFu);
    const unsigned char* udp = ip + 20;
    EXPECT_EQ((udp[2] << 8) | udp[3], 2368);
    const unsigned char* pl = udp + 8;
    EXPECT_EQ(pl[1204], 0x37);
    EXPECT_EQ(pl[1205], product_id);
    const std::uint32_t stamp = le32(pl + 1200);
    if (packets > 0) {
      EXPECT_GT(stamp, last_stamp);
    }
    last_stamp = stamp;
    for (int b = 0; b < 12; ++b) {
      const unsigned char* blk = pl + 100 * b;
      ASSERT_EQ(le16(blk), 0xEEFFu);
      const double az = le16(blk + 2) / 100.0;
      for (int j = 0; j < 32; ++j) {
        const int laser = j % lasers;
        const int seq = j / lasers;  // VLP-16: second firing sequence of the block
        const double t_us = seq * model.sequence_us + laser * model.firing_us;
        Decoded d;
        d.range_m = le16(blk + 4 + 3 * j) * 0.002;
        d.azimuth_deg = std::fmod(az + rate_deg_per_us * t_us, 360.0);
        d.elevation_deg = model.elevation_deg[static_cast<std::size_t>(laser)];
        if (d.range_m > 0) fired.push_back(d);
      }
    }
    ++packets;
    off += 16 + incl;
  }
  EXPECT_EQ(off, bytes.size());
  ASSERT_GE(fired.size(), first_points.size());
  // Firings come in the same order as the PCD points of the first sweep.
  for (std::size_t k = 0; k < first_points.size(); k += 11) {
    const Decoded& d = fired[k];
    const double a = d.azimuth_deg * 3.141592653589793 / 180.0, e = d.elevation_deg * 3.141592653589793 / 180.0;
    const Eigen::Vector3d p(d.range_m * std::cos(e) * std::cos(a), -d.range_m * std::cos(e) * std::sin(a),
                            d.range_m * std::sin(e));
    const Eigen::Vector3d q(first_points[k].x_m, first_points[k].y_m, first_points[k].z_m);
    // 1 mm range rounding + 0.005 deg azimuth rounding.
    ASSERT_LT((p - q).norm(), 0.0011 + d.range_m * 9e-5) << model.name << " firing " << k;
  }
}

// Cross-check with the project's own HAL decoder (written independently from
// docs/protocols.md): its points must be the PCD points of the same sweep.
void check_with_hal(const LidarModel& model, hal::VelodyneModel hal_model, const hal::LaserCalibration& calib) {
  PresetParams preset;
  ASSERT_TRUE(preset_by_name("deep", &preset));
  const Scene scene = build_city(preset, 4, 10.0);
  QueryScratch scratch;
  scene.make_scratch(&scratch);
  const fs::path file = test::scratch_path("skyray_sim_hal_" + model.name + ".pcap");
  VelodynePcapWriter w;
  ASSERT_TRUE(w.open(file.string(), model, 1275188580.0));
  std::vector<LidarPoint> pts;
  for (int k = 0; k < 2; ++k) {
    LidarFrameSpec spec;
    spec.t_start_s = 3.0 + 0.1 * k;
    spec.seed = 4;
    spec.index = static_cast<std::uint64_t>(k);
    spec.noise = false;
    LidarRawSweep raw;
    const std::vector<LidarPoint> p = simulate_lidar_frame(scene, VehicleRig::standard(), model, spec, &scratch, &raw);
    if (k == 0) pts = p;
    ASSERT_TRUE(w.add_sweep(raw));
  }
  ASSERT_TRUE(w.close());
  std::ifstream in(file, std::ios::binary);
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  fs::remove(file);

  hal::LaserTable table;
  ASSERT_EQ(hal::build_laser_table(hal_model, calib, table), Status::kOk);
  hal::VelodyneDataDecoder dec;
  ASSERT_EQ(dec.init(table, hal::VelodyneDecoderConfig{}), Status::kOk);
  static hal::VelodyneDataPacket pkt;
  std::size_t next = 0;
  double worst = 0.0;
  for (std::size_t off = 24; off + 16 + 1248 <= bytes.size() && next < pts.size(); off += 16 + 1248) {
    ASSERT_EQ(dec.decode(bytes.data() + off + 16 + 42, 1206, pkt), Status::kOk);
    for (std::size_t i = 0; i < pkt.num_points && next < pts.size(); ++i, ++next) {
      const hal::VelodynePoint& h = pkt.points[i];
      const Eigen::Vector3d a(h.x_m, h.y_m, h.z_m), b(pts[next].x_m, pts[next].y_m, pts[next].z_m);
      EXPECT_EQ(h.ring, pts[next].ring);
      worst = std::max(worst, (a - b).norm() / std::max(1.0, b.norm()));
      // 1 mm range rounding, plus the azimuth the decoder interpolates from
      // 0.01-deg block azimuths: +-0.005 deg at each end of a 0.4 deg VLP-16
      // block step makes the rate 2.5 % uncertain, up to ~0.025 deg late in a block.
      ASSERT_LT((a - b).norm(), 0.002 + b.norm() * 5e-4) << model.name << " point " << next;
    }
  }
  EXPECT_EQ(next, pts.size());
  std::printf("%s: %zu points, worst error %.2e x range\n", model.name.c_str(), next, worst);
}

TEST(VelodynePcap, ProjectHalDecoderReadsHdl32ePackets) {
  check_with_hal(hdl32e_model(), hal::VelodyneModel::kHdl32e, hal::default_hdl32e_calibration());
}
TEST(VelodynePcap, ProjectHalDecoderReadsVlp16Packets) {
  check_with_hal(vlp16_model(), hal::VelodyneModel::kVlp16, hal::default_vlp16_calibration());
}

TEST(VelodynePcap, Hdl32eDecodesToThePcdPoints) { check_model(hdl32e_model(), 0x21); }
TEST(VelodynePcap, Vlp16DecodesToThePcdPoints) { check_model(vlp16_model(), 0x22); }

}  // namespace
}  // namespace skyray::sim
