// Real-data test: our VLP-16 decode of nebula's test bag (rewritten as pcap
// in velodyne-vlp16-decoded-reference) against nebula's reference cloud for
// bag message 1673400472138016708 (14,831 points, PCD v0.7 binary).
//
// Conventions matched (PROVENANCE.md + nebula vlp16_decoder.cpp, read):
// ROS axes (x = d cos(el) cos(az), y = -d cos(el) sin(az)); channel = ring
// (elevation rank); min/max range 0.3/300 m; cloud_max_angle 359 deg drops
// points above 359.00 deg; dual-return duplicates kept once. The cloud is one
// revolution from the azimuth wrap in packet 452 to the wrap in packet 602,
// which is the frame our assembler closes at packet 602.
//
// Two nebula quirks we deliberately do NOT reproduce (docs/protocols.md 2.3,
// docs/hal-sensors.md): in dual mode its "strongest" blocks 1,3,..,9 take the
// next pair's azimuth, and block 10 gets a zero rotation rate. The reference
// time_stamp identifies the block (nebula's single-mode timing table:
// t = 55.296 us (2x + j/16) + 2.304 us (j%16)), so for points of those
// blocks the test checks ring, range and intensity exactly and the azimuth
// within one block step (0.45 deg) instead of the 1 cm position bound.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <vector>

#include "hal/velodyne/data_packet_decoder.hpp"
#include "hal/velodyne/model_detector.hpp"
#include "hal/velodyne/revolution_assembler.hpp"
#include "tests/common/test_data.hpp"
#include "tests/unit/hal_sensors/sensor_test_io.hpp"
#include "tests/unit/hal_sensors/velodyne_reference_data.hpp"

namespace {

using namespace skyray;

const std::string kDir = "velodyne-vlp16-decoded-reference/";
constexpr double kRadToDeg = 57.29577951308232;

unsigned nebula_block(std::uint32_t time_stamp_ns) { return static_cast<unsigned>(time_stamp_ns / 110592u); }
bool nebula_quirk_block(unsigned block) { return block >= 10 || block % 2 == 1; }
// Expected nebula-minus-ours azimuth for a quirk block: the strongest blocks
// 1..9 carry the next pair's azimuth (about +0.4 deg at 10 Hz dual mode).
double expected_quirk_shift_deg(unsigned block) { return block < 10 ? 0.4 : 0.0; }

double wrap_deg(double d) {
  while (d > 180.0) d -= 360.0;
  while (d < -180.0) d += 360.0;
  return d;
}

struct MatchReport {
  std::size_t matched_1cm = 0;       ///< regular points within 1 cm
  std::size_t matched_quirk = 0;     ///< quirk-block points: same ring/range/intensity, azimuth within a block step
  std::size_t unmatched = 0;
  double worst_regular_m = 0.0;
  std::vector<bool> used;
};

MatchReport match_sets(const std::vector<test::NebulaPoint>& ref, const std::vector<hal::VelodynePoint>& ours) {
  std::multimap<long, std::size_t> by_ring_range;  // ring * 1e6 + range in mm
  auto key = [](unsigned ring, double range_m) { return static_cast<long>(ring) * 1000000 + std::lround(range_m * 1000.0); };
  for (std::size_t i = 0; i < ours.size(); ++i) by_ring_range.emplace(key(ours[i].ring, ours[i].range_m), i);
  MatchReport rep;
  rep.used.assign(ours.size(), false);
  for (const auto& r : ref) {
    const unsigned block = nebula_block(r.time_stamp);
    const bool quirk = nebula_quirk_block(block);
    double best = 1e9;
    std::size_t best_i = ours.size();
    auto range = by_ring_range.equal_range(key(r.channel, r.distance));
    for (auto it = range.first; it != range.second; ++it) {
      const auto& p = ours[it->second];
      if (rep.used[it->second] || p.intensity != r.intensity) continue;
      const double shift = wrap_deg(r.azimuth * kRadToDeg - p.azimuth_rad * kRadToDeg);
      if (std::fabs(shift) > 0.45) continue;
      const double d = std::sqrt((p.x_m - r.x) * (p.x_m - r.x) + (p.y_m - r.y) * (p.y_m - r.y) + (p.z_m - r.z) * (p.z_m - r.z));
      if (!quirk && d > 0.01) continue;
      const double cost = quirk ? std::fabs(shift - expected_quirk_shift_deg(block)) : d;
      if (cost < best) {
        best = cost;
        best_i = it->second;
      }
    }
    if (best_i == ours.size()) {
      if (std::getenv("VDIAG")) {
        std::printf("unmatched ref ring %u az %.3f d %.3f I %u t %u rt %u\n", r.channel, r.azimuth * kRadToDeg, r.distance, r.intensity, r.time_stamp, r.return_type);
        for (const auto& p : ours)
          if (p.ring == r.channel && std::fabs(wrap_deg(p.azimuth_rad * kRadToDeg - r.azimuth * kRadToDeg)) < 0.8)
            std::printf("   ours az %.3f d %.3f I %u kind %d t %.1f\n", p.azimuth_rad * kRadToDeg, p.range_m, p.intensity, static_cast<int>(p.kind), p.time_s * 1e6);
      }
      ++rep.unmatched;
      continue;
    }
    rep.used[best_i] = true;
    if (quirk) {
      ++rep.matched_quirk;
    } else {
      ++rep.matched_1cm;
      const auto& p = ours[best_i];
      rep.worst_regular_m = std::max<double>(rep.worst_regular_m, std::sqrt((p.x_m - r.x) * (p.x_m - r.x) + (p.y_m - r.y) * (p.y_m - r.y) + (p.z_m - r.z) * (p.z_m - r.z)));
    }
  }
  return rep;
}

TEST(VelodyneReference, Vlp16DualReturnScanMatchesNebula) {
  const auto pcap = test::read_binary(test::shared_data(kDir + "vlp16_from_db3.pcap"));
  const auto pcd = test::read_binary(test::shared_data(kDir + "expected_1673400472138016708.pcd"));
  const auto yaml = test::read_text(test::shared_data(kDir + "VLP16_calibration.yaml"));
  ASSERT_FALSE(pcap.empty()) << "missing shared data: " << test::shared_data(kDir);
  const auto ref = test::parse_nebula_pcd(pcd);
  ASSERT_EQ(ref.size(), 14831u);

  hal::LaserCalibration cal;
  ASSERT_TRUE(test::parse_velodyne_calibration_yaml(yaml, cal));
  // The file's elevations are the factory table: an independent check of our defaults.
  const hal::LaserCalibration factory = hal::default_vlp16_calibration();
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(cal.lasers[i].vert_correction_rad, factory.lasers[i].vert_correction_rad, 1e-6);

  hal::LaserTable table;
  ASSERT_EQ(hal::build_laser_table(hal::VelodyneModel::kVlp16, cal, table), Status::kOk);
  hal::VelodyneDataDecoder decoder;
  hal::VelodyneDecoderConfig cfg;
  cfg.min_range_m = 0.3f;
  cfg.max_range_m = 300.0f;
  ASSERT_EQ(decoder.init(table, cfg), Status::kOk);

  const auto records = test::udp_records(pcap);
  std::vector<const test::UdpRecord*> data;
  for (const auto& r : records)
    if (r.dst_port == hal::kVelodyneDataPort && r.payload.size() == hal::kVelodyneDataPacketBytes) data.push_back(&r);
  ASSERT_EQ(data.size(), 603u);  // 151 + 151 + 151 + 150 bag packets

  hal::VelodyneModelDetector detector;  // not configured: must infer VLP-16
  static hal::VelodyneDataPacket pkt;
  static hal::VelodyneRevolutionAssembler<40000> assembler;
  std::vector<hal::VelodynePoint> frame;
  std::size_t frames = 0;
  for (std::size_t i = 0; i < data.size(); ++i) {
    detector.feed(data[i]->payload.data(), data[i]->payload.size());
    ASSERT_EQ(decoder.decode(data[i]->payload.data(), data[i]->payload.size(), pkt), Status::kOk) << i;
    EXPECT_EQ(pkt.return_mode, hal::VelodyneReturnMode::kDual);
    EXPECT_EQ(pkt.product_id, hal::kVelodyneProductIdVlp16);
    if (assembler.add(pkt, static_cast<double>(data[i]->timestamp_ns) * 1e-9)) {
      ++frames;
      if (i == 602) frame.assign(assembler.frame(), assembler.frame() + assembler.frame_info().num_points);
      EXPECT_EQ(assembler.frame_info().truncated, 0u);
    }
  }
  EXPECT_EQ(detector.model(), hal::VelodyneModel::kVlp16);
  EXPECT_EQ(frames, 4u);  // wraps in packets 150, 301, 451 and 602
  ASSERT_FALSE(frame.empty());

  std::vector<hal::VelodynePoint> cropped;  // nebula cloud_max_angle = 359 deg
  for (const auto& p : frame)
    if (p.azimuth_rad * kRadToDeg <= 359.005) cropped.push_back(p);

  const MatchReport rep = match_sets(ref, cropped);
  std::printf("reference %zu, ours %zu: %zu within 1 cm (worst %.4f m), %zu quirk-block, %zu unmatched\n", ref.size(),
              cropped.size(), rep.matched_1cm, rep.worst_regular_m, rep.matched_quirk, rep.unmatched);
  EXPECT_EQ(rep.unmatched, 0u);
  EXPECT_LE(rep.worst_regular_m, 0.01);
  // Most points are regular; the quirk blocks hold only the block-10 returns
  // and the strongest returns that differ from the last ones.
  EXPECT_GT(rep.matched_1cm, 12000u);
  // Our extra points may only sit at the crop/cut edges, where nebula's own
  // shifted azimuths decided differently.
  std::size_t extra = 0;
  for (std::size_t i = 0; i < cropped.size(); ++i) {
    if (rep.used[i]) continue;
    ++extra;
    const double az = cropped[i].azimuth_rad * kRadToDeg;
    EXPECT_TRUE(az < 0.5 || az > 358.5) << "unexplained extra point at " << az << " deg";
  }
  EXPECT_LE(extra, 30u);
}

}  // namespace
