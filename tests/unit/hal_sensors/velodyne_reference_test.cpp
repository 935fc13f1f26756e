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
// Nebula's dual-return azimuths differ from ours in a known way that we do
// NOT reproduce in hal/ (docs/protocols.md 2.3, docs/hal-sensors.md). From
// its vlp16_decoder.cpp (read, not copied) and confirmed by the data: the
// "strongest" blocks 1,3,..,9 take the next pair's azimuth with a zero
// rotation rate, and the last pair (blocks 10, 11) gets a zero rate too.
// The block x and in-block offset tau of each reference point follow from its
// time_stamp (nebula uses the single-mode table t = 55.296 us (2x + j/16) +
// 2.304 us (j%16) even in dual mode). For those points the test moves our
// point to nebula's azimuth rule (using the mean pair step S measured from
// the block headers) and then applies the same 1 cm bound as for all others.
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
// Nebula-minus-ours azimuth (deg) for a point of nebula block x fired tau us
// into its block, with pair step S deg: our azimuth is pair azimuth + S tau / 110.592.
double nebula_shift_deg(unsigned block, double tau_us, double step_deg) {
  const double ours_interp = step_deg * tau_us / 110.592;
  if (block >= 10) return -ours_interp;                    // no interpolation
  if (block % 2 == 1) return step_deg - ours_interp;       // next pair's azimuth, no interpolation
  return 0.0;
}


struct MatchReport {
  std::size_t matched_regular = 0;  ///< interpolated blocks: our point as is
  std::size_t matched_rule = 0;     ///< quirk blocks: our point moved to nebula's azimuth rule
  std::size_t unmatched = 0;
  double worst_regular_m = 0.0;
  double worst_rule_m = 0.0;
  std::vector<bool> used;
};

MatchReport match_sets(const std::vector<test::NebulaPoint>& ref, const std::vector<hal::VelodynePoint>& ours,
                       double step_deg, double tol_m) {
  std::multimap<long, std::size_t> by_ring_range;  // ring * 1e6 + range in mm
  auto key = [](unsigned ring, double range_m) { return static_cast<long>(ring) * 1000000 + std::lround(range_m * 1000.0); };
  for (std::size_t i = 0; i < ours.size(); ++i) by_ring_range.emplace(key(ours[i].ring, ours[i].range_m), i);
  MatchReport rep;
  rep.used.assign(ours.size(), false);
  for (const auto& r : ref) {
    const unsigned block = nebula_block(r.time_stamp);
    const bool quirk = nebula_quirk_block(block);
    const double tau_us = static_cast<double>(r.time_stamp) * 1e-3 - 110.592 * block;
    const double shift_rad = nebula_shift_deg(block, tau_us, step_deg) / kRadToDeg;
    double best = tol_m;
    std::size_t best_i = ours.size();
    auto range = by_ring_range.equal_range(key(r.channel, r.distance));
    for (auto it = range.first; it != range.second; ++it) {
      const auto& p = ours[it->second];
      if (rep.used[it->second] || p.intensity != r.intensity) continue;
      double x = p.x_m, y = p.y_m;
      if (quirk) {
        const double xy = std::hypot(x, y);
        const double az = p.azimuth_rad + shift_rad;
        x = xy * std::cos(az);
        y = -xy * std::sin(az);
      }
      const double d = std::sqrt((x - r.x) * (x - r.x) + (y - r.y) * (y - r.y) + (p.z_m - r.z) * (p.z_m - r.z));
      if (d <= best) {
        best = d;
        best_i = it->second;
      }
    }
    if (best_i == ours.size()) {
      if (std::getenv("VDIAG")) {
        std::printf("unmatched ref ring %u az %.3f d %.3f I %u t %u rt %u\n", r.channel, r.azimuth * kRadToDeg,
                    r.distance, r.intensity, r.time_stamp, r.return_type);
      }
      ++rep.unmatched;
      continue;
    }
    rep.used[best_i] = true;
    if (quirk) {
      ++rep.matched_rule;
      rep.worst_rule_m = std::max(rep.worst_rule_m, best);
    } else {
      ++rep.matched_regular;
      rep.worst_regular_m = std::max(rep.worst_regular_m, best);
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
  double step_sum_deg = 0.0;  // pair step from the block headers of the frame's packets
  std::size_t step_count = 0;
  for (std::size_t i = 0; i < data.size(); ++i) {
    detector.feed(data[i]->payload.data(), data[i]->payload.size());
    hal::VelodyneBlockHeaders h;
    ASSERT_TRUE(hal::read_velodyne_block_headers(data[i]->payload.data(), data[i]->payload.size(), h));
    if (i >= 452) {
      step_sum_deg += ((36000 + h.azimuth_cdeg[10] - h.azimuth_cdeg[0]) % 36000) / 100.0 / 5.0;
      ++step_count;
    }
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

  const double step_deg = step_sum_deg / static_cast<double>(step_count);
  EXPECT_NEAR(step_deg, 0.4, 0.01);  // 10 Hz: 360 deg x 110.592 us x 10 = 0.398 deg per firing pair
  const MatchReport rep = match_sets(ref, cropped, step_deg, 0.01);
  std::printf("reference %zu, ours %zu: %zu interpolated points within 1 cm (worst %.4f m), %zu quirk-block points "
              "within 1 cm under nebula's azimuth rule (worst %.4f m), %zu unmatched\n",
              ref.size(), cropped.size(), rep.matched_regular, rep.worst_regular_m, rep.matched_rule, rep.worst_rule_m,
              rep.unmatched);
  EXPECT_EQ(rep.unmatched, 0u);  // every reference point has its own partner within 1 cm
  EXPECT_LE(rep.worst_regular_m, 0.01);
  EXPECT_LE(rep.worst_rule_m, 0.01);
  EXPECT_GT(rep.matched_regular, 12000u);  // the quirk blocks are the minority (~18 %)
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
