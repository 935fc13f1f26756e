// Real-data test: the two small captures of velodyne-pcap-small (MIT,
// rust-lidar-utils). Truth is PROVENANCE.md: packet counts, product id,
// azimuth coverage, block step, capture duration, the $GPRMC sentence.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "hal/velodyne/data_packet_decoder.hpp"
#include "hal/velodyne/firing_timing.hpp"
#include "hal/velodyne/model_detector.hpp"
#include "hal/velodyne/position_packet.hpp"
#include "hal/velodyne/revolution_assembler.hpp"
#include "tests/common/test_data.hpp"
#include "tests/unit/hal_sensors/sensor_test_io.hpp"

namespace {

using namespace skyray;

struct CaptureSummary {
  std::size_t data_packets = 0;
  std::size_t position_packets = 0;
  hal::VelodyneModel detected = hal::VelodyneModel::kUnknown;
  std::uint8_t product_id = 0;
  double coverage_deg = 0.0;       ///< unwrapped azimuth swept by the block azimuths
  double mean_block_step_deg = 0.0;
  double sensor_span_us = 0.0;     ///< last - first packet timestamp
  std::size_t points = 0;
  double median_range_m = 0.0;
  float max_range_m = 0.0f;
  std::vector<hal::VelodynePositionPacket> positions;
  std::uint32_t frames = 0;
};

CaptureSummary summarize(const std::string& file) {
  CaptureSummary s;
  const auto bytes = test::read_binary(test::shared_data("velodyne-pcap-small/" + file));
  EXPECT_FALSE(bytes.empty()) << "missing shared data: " << file;
  const auto records = test::udp_records(bytes);
  hal::VelodyneModelDetector detector;
  std::vector<const test::UdpRecord*> data;
  for (const auto& r : records) {
    if (r.dst_port == hal::kVelodyneDataPort && r.payload.size() == hal::kVelodyneDataPacketBytes) {
      data.push_back(&r);
      detector.feed(r.payload.data(), r.payload.size());
    } else if (r.dst_port == hal::kVelodynePositionPort) {
      hal::VelodynePositionPacket p;
      EXPECT_EQ(hal::decode_velodyne_position_packet(r.payload.data(), r.payload.size(), p), Status::kOk);
      s.positions.push_back(p);
    }
  }
  s.data_packets = data.size();
  s.position_packets = s.positions.size();
  s.detected = detector.model();
  if (data.empty() || s.detected == hal::VelodyneModel::kUnknown) return s;

  const hal::LaserCalibration cal =
      s.detected == hal::VelodyneModel::kVlp16 ? hal::default_vlp16_calibration() : hal::default_hdl32e_calibration();
  hal::LaserTable table;
  EXPECT_EQ(hal::build_laser_table(s.detected, cal, table), Status::kOk);
  hal::VelodyneDataDecoder decoder;
  EXPECT_EQ(decoder.init(table, hal::VelodyneDecoderConfig{}), Status::kOk);
  static hal::VelodyneDataPacket pkt;
  static hal::VelodyneRevolutionAssembler<100000> assembler;
  assembler.reset();
  std::vector<float> ranges;
  int previous_az = -1;
  std::size_t steps = 0;
  for (const auto* r : data) {
    EXPECT_EQ(decoder.decode(r->payload.data(), r->payload.size(), pkt), Status::kOk);
    s.product_id = pkt.product_id;
    hal::VelodyneBlockHeaders h;
    EXPECT_TRUE(hal::read_velodyne_block_headers(r->payload.data(), r->payload.size(), h));
    for (std::uint16_t az : h.azimuth_cdeg) {
      if (previous_az >= 0) {
        s.coverage_deg += ((36000 + az - previous_az) % 36000) / 100.0;
        ++steps;
      }
      previous_az = az;
    }
    for (std::size_t i = 0; i < pkt.num_points; ++i) ranges.push_back(pkt.points[i].range_m);
    if (assembler.add(pkt, static_cast<double>(r->timestamp_ns) * 1e-9)) ++s.frames;
  }
  if (assembler.flush()) ++s.frames;
  s.mean_block_step_deg = s.coverage_deg / static_cast<double>(steps);
  s.sensor_span_us = static_cast<double>(
      (3600000000u + data.back()->payload[1200] + (data.back()->payload[1201] << 8) + (data.back()->payload[1202] << 16) +
       (static_cast<std::uint32_t>(data.back()->payload[1203]) << 24) -
       (data.front()->payload[1200] + (data.front()->payload[1201] << 8) + (data.front()->payload[1202] << 16) +
        (static_cast<std::uint32_t>(data.front()->payload[1203]) << 24))) %
      3600000000u);
  s.points = ranges.size();
  std::sort(ranges.begin(), ranges.end());
  if (!ranges.empty()) {
    s.median_range_m = ranges[ranges.size() / 2];
    s.max_range_m = ranges.back();
  }
  return s;
}

TEST(VelodyneSmallPcap, Vlp16CaptureWithHdl32eProductId) {
  const CaptureSummary s = summarize("vlp16_lidarutils.pcap");
  EXPECT_EQ(s.data_packets, 84u);
  EXPECT_EQ(s.position_packets, 16u);
  EXPECT_EQ(s.product_id, hal::kVelodyneProductIdHdl32e);  // the wrong id PROVENANCE warns about
  EXPECT_EQ(s.detected, hal::VelodyneModel::kVlp16);        // ... which the detector must not believe
  EXPECT_NEAR(s.coverage_deg, 400.0, 20.0);
  EXPECT_NEAR(s.mean_block_step_deg, 0.4, 0.03);           // 2 firing sequences per block at 10 Hz
  // 83 packet steps of 12 x 110.592 us: the VLP-16 block duration.
  EXPECT_NEAR(s.sensor_span_us, 83 * 12 * hal::kVlp16BlockUs, 0.01 * 83 * 12 * hal::kVlp16BlockUs);
  EXPECT_GT(s.points, 84u * 384u / 4u);
  EXPECT_GT(s.median_range_m, 0.5);
  EXPECT_LT(s.median_range_m, 50.0);
  EXPECT_LE(s.max_range_m, 131.1f);  // 16-bit distance x 2 mm
  EXPECT_EQ(s.frames, 2u);           // one wrap in ~400 deg, then the flushed rest
  for (const auto& p : s.positions) EXPECT_EQ(p.nmea_length, 0u);  // "NMEA empty"
}

TEST(VelodyneSmallPcap, Hdl32eCapture) {
  const CaptureSummary s = summarize("hdl32e_lidarutils.pcap");
  EXPECT_EQ(s.data_packets, 91u);
  EXPECT_EQ(s.position_packets, 9u);
  EXPECT_EQ(s.product_id, hal::kVelodyneProductIdHdl32e);
  EXPECT_EQ(s.detected, hal::VelodyneModel::kHdl32e);
  EXPECT_NEAR(s.coverage_deg, 215.0, 15.0);
  EXPECT_NEAR(s.mean_block_step_deg, 0.2, 0.02);
  EXPECT_NEAR(s.sensor_span_us, 90 * 12 * hal::kHdl32eBlockUs, 0.01 * 90 * 12 * hal::kHdl32eBlockUs);
  EXPECT_GT(s.median_range_m, 0.5);
  EXPECT_LT(s.median_range_m, 60.0);
  EXPECT_LE(s.max_range_m, 131.1f);
  // Block azimuths run 221.73 deg -> 74.44 deg: the 360 deg wrap falls inside.
  EXPECT_EQ(s.frames, 2u);
  ASSERT_FALSE(s.positions.empty());
  const std::string nmea = s.positions.front().nmea;
  EXPECT_EQ(nmea.rfind("$GPRMC,214616,A,3708.3443,N,12139.4299,W,", 0), 0u) << nmea;
  EXPECT_NE(nmea.find(",111212,"), std::string::npos);
  EXPECT_TRUE(s.positions.front().nmea_checksum_ok);
}

}  // namespace
