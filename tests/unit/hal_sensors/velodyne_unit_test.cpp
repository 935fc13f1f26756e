// Unit tests of the Velodyne decoders against hand-computed values
// (datasheet elevations and firing times, trigonometry done by hand).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "hal/velodyne/data_packet_decoder.hpp"
#include "hal/velodyne/firing_timing.hpp"
#include "hal/velodyne/model_detector.hpp"
#include "hal/velodyne/position_packet.hpp"
#include "hal/velodyne/revolution_assembler.hpp"
#include "tests/unit/hal_sensors/velodyne_packet_builder.hpp"

namespace {

using namespace skyray;
using test::VelodynePacketBuilder;
constexpr double kDeg = M_PI / 180.0;

hal::VelodyneDataDecoder make_decoder(hal::VelodyneModel model) {
  hal::LaserTable t;
  const auto cal = model == hal::VelodyneModel::kVlp16 ? hal::default_vlp16_calibration() : hal::default_hdl32e_calibration();
  EXPECT_EQ(hal::build_laser_table(model, cal, t), Status::kOk);
  hal::VelodyneDataDecoder d;
  EXPECT_EQ(d.init(t, hal::VelodyneDecoderConfig{}), Status::kOk);
  return d;
}

hal::VelodyneDataPacket& scratch() {
  static hal::VelodyneDataPacket p;
  return p;
}

TEST(VelodyneLaserTable, FactoryElevationsAndRings) {
  const auto v = hal::default_vlp16_calibration();
  const double vlp[16] = {-15, 1, -13, 3, -11, 5, -9, 7, -7, 9, -5, 11, -3, 13, -1, 15};  // VLP-16 manual
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(v.lasers[i].vert_correction_rad, vlp[i] * kDeg, 1e-7) << i;
  const auto h = hal::default_hdl32e_calibration();
  EXPECT_NEAR(h.lasers[0].vert_correction_rad, -30.67 * kDeg, 1e-6);
  EXPECT_NEAR(h.lasers[1].vert_correction_rad, -9.33 * kDeg, 1e-6);
  EXPECT_NEAR(h.lasers[30].vert_correction_rad, -10.67 * kDeg, 1e-5);  // -30.67 + 15 * 4/3
  EXPECT_NEAR(h.lasers[31].vert_correction_rad, 10.67 * kDeg, 1e-5);
  hal::LaserTable t;
  ASSERT_EQ(hal::build_laser_table(hal::VelodyneModel::kVlp16, v, t), Status::kOk);
  EXPECT_EQ(t.ring[0], 0);   // -15 deg lowest
  EXPECT_EQ(t.ring[1], 8);   // +1 deg: 8 beams below
  EXPECT_EQ(t.ring[14], 7);  // -1 deg
  EXPECT_EQ(t.ring[15], 15);
  // A 16-laser table is not a HDL-32E calibration.
  EXPECT_EQ(hal::build_laser_table(hal::VelodyneModel::kHdl32e, v, t), Status::kInvalidArgument);
  auto bad = v;
  bad.lasers[3].vert_correction_rad = NAN;
  EXPECT_EQ(hal::build_laser_table(hal::VelodyneModel::kVlp16, bad, t), Status::kInvalidArgument);
}

TEST(VelodyneTiming, DatasheetFiringOffsets) {
  // VLP-16: block 1, index 17 = second sequence, laser 1: 110.592 + 55.296 + 2.304.
  EXPECT_NEAR(hal::point_time_offset_us(hal::VelodyneModel::kVlp16, 1, 17, false), 168.192, 1e-9);
  // Dual mode: blocks 2 and 3 are both firing 1.
  EXPECT_NEAR(hal::point_time_offset_us(hal::VelodyneModel::kVlp16, 3, 0, true), 110.592, 1e-9);
  // HDL-32E: block 3, index 5: 3 x 46.080 + 5 x 1.152.
  EXPECT_NEAR(hal::point_time_offset_us(hal::VelodyneModel::kHdl32e, 3, 5, false), 144.0, 1e-9);
}

TEST(VelodyneDecoder, Vlp16StrongestGeometryAndInterpolation) {
  auto d = make_decoder(hal::VelodyneModel::kVlp16);
  VelodynePacketBuilder b(0x37, 0x22, 1000);
  b.azimuths(0, 40);                // 0.40 deg per block
  b.ret(0, 0, 5000, 77);            // 10 m, laser 0 (-15 deg), azimuth 0
  b.ret(1, 17, 2500, 12);           // 5 m, laser 1 (+1 deg), second sequence of block 1
  auto& p = scratch();
  ASSERT_EQ(d.decode(b.bytes.data(), b.bytes.size(), p), Status::kOk);
  ASSERT_EQ(p.num_points, 2);
  EXPECT_EQ(p.timestamp_us_of_hour, 1000u);
  EXPECT_EQ(p.return_mode, hal::VelodyneReturnMode::kStrongest);
  const auto& a = p.points[0];
  EXPECT_NEAR(a.range_m, 10.0, 1e-5);
  EXPECT_NEAR(a.x_m, 10.0 * std::cos(15 * kDeg), 1e-4);  // 9.6593
  EXPECT_NEAR(a.y_m, 0.0, 1e-5);
  EXPECT_NEAR(a.z_m, -10.0 * std::sin(15 * kDeg), 1e-4);  // -2.5882
  EXPECT_EQ(a.intensity, 77);
  EXPECT_EQ(a.ring, 0);
  EXPECT_EQ(a.kind, hal::VelodyneReturnKind::kStrongest);
  EXPECT_NEAR(a.time_s, 0.0, 1e-9);
  const auto& c = p.points[1];
  // 0.40 deg + 0.40 deg x (55.296 + 2.304) / 110.592 = 0.608333 deg.
  EXPECT_NEAR(c.azimuth_rad, 0.6083333 * kDeg, 2e-7);
  EXPECT_NEAR(c.time_s, 168.192e-6, 1e-10);
  EXPECT_EQ(c.laser_id, 1);
  EXPECT_EQ(c.ring, 8);
  // ROS frame: x = r cos(el) cos(az), y = -r cos(el) sin(az).
  EXPECT_NEAR(c.x_m, 5.0 * std::cos(1 * kDeg) * std::cos(0.6083333 * kDeg), 1e-5);
  EXPECT_NEAR(c.y_m, -5.0 * std::cos(1 * kDeg) * std::sin(0.6083333 * kDeg), 1e-5);
  EXPECT_NEAR(c.z_m, 5.0 * std::sin(1 * kDeg), 1e-5);
}

TEST(VelodyneDecoder, AzimuthWrapInsidePacket) {
  auto d = make_decoder(hal::VelodyneModel::kVlp16);
  VelodynePacketBuilder b(0x37, 0x22, 0);
  b.azimuths(35880, 40);  // 358.8, 359.2, 359.6, 0.0, 0.4 ...
  b.ret(2, 16, 1000, 1);  // block at 359.6 deg, second sequence: 359.6 + 0.2 = 359.8
  b.ret(2, 31, 1000, 1);  // 359.6 + 0.4 (55.296 + 15 x 2.304)/110.592 = 359.925
  b.ret(3, 0, 1000, 1);   // 0.0 deg exactly
  auto& p = scratch();
  ASSERT_EQ(d.decode(b.bytes.data(), b.bytes.size(), p), Status::kOk);
  ASSERT_EQ(p.num_points, 3);
  EXPECT_NEAR(p.points[0].azimuth_rad, 359.8 * kDeg, 3e-6);
  EXPECT_NEAR(p.points[1].azimuth_rad, 359.925 * kDeg, 3e-6);
  EXPECT_NEAR(p.points[2].azimuth_rad, 0.0, 1e-6);
}

TEST(VelodyneDecoder, DualReturnPairsAndDeduplication) {
  auto d = make_decoder(hal::VelodyneModel::kVlp16);
  VelodynePacketBuilder b(0x39, 0x22, 0);
  b.azimuths(1000, 40, 2);      // pairs share an azimuth
  b.ret(2, 3, 4000, 10);        // pair 1, last return 8 m
  b.ret(3, 3, 4000, 10);        // strongest == last: one point
  b.ret(4, 5, 3000, 5);         // pair 2: last 6 m
  b.ret(5, 5, 1500, 90);        // strongest 3 m
  auto& p = scratch();
  ASSERT_EQ(d.decode(b.bytes.data(), b.bytes.size(), p), Status::kOk);
  ASSERT_EQ(p.num_points, 3);
  EXPECT_EQ(p.points[0].kind, hal::VelodyneReturnKind::kDualIdentical);
  EXPECT_EQ(p.points[1].kind, hal::VelodyneReturnKind::kDualLast);
  EXPECT_EQ(p.points[2].kind, hal::VelodyneReturnKind::kDualStrongest);
  // Pair 1, laser 3: 110.592 + 3 x 2.304 us; azimuth 10.40 deg + 0.40 x 6.912 / 110.592.
  EXPECT_NEAR(p.points[0].time_s, 117.504e-6, 1e-10);
  EXPECT_NEAR(p.points[0].azimuth_rad, (10.40 + 0.40 * 6.912 / 110.592) * kDeg, 3e-7);
  // Both returns of pair 2 fire at the same time and azimuth.
  EXPECT_FLOAT_EQ(p.points[1].time_s, p.points[2].time_s);
  EXPECT_FLOAT_EQ(p.points[1].azimuth_rad, p.points[2].azimuth_rad);
  EXPECT_NEAR(p.points[1].range_m, 6.0, 1e-5);
  EXPECT_NEAR(p.points[2].range_m, 3.0, 1e-5);
}

TEST(VelodyneDecoder, ZeroDistanceBadFlagModesAndSizes) {
  auto d = make_decoder(hal::VelodyneModel::kVlp16);
  VelodynePacketBuilder b(0x38, 0x99, 0);  // last-return mode, unknown product id
  b.azimuths(0, 40).fill_all(1000, 1);
  b.ret(0, 0, 0, 200);  // distance 0: no return
  auto& p = scratch();
  ASSERT_EQ(d.decode(b.bytes.data(), b.bytes.size(), p), Status::kOk);
  EXPECT_EQ(p.num_points, 12 * 32 - 1);
  EXPECT_EQ(p.points[0].kind, hal::VelodyneReturnKind::kLast);
  EXPECT_EQ(p.product_id, 0x99);  // reported, not used
  b.bytes[5 * 100 + 1] = 0xDD;    // corrupt block 5's flag
  EXPECT_EQ(d.decode(b.bytes.data(), b.bytes.size(), p), Status::kMalformed);
  EXPECT_EQ(p.valid_blocks, 5);
  EXPECT_EQ(p.num_points, 5 * 32 - 1);
  b.bytes[1] = 0xDD;  // first block bad: nothing
  EXPECT_EQ(d.decode(b.bytes.data(), b.bytes.size(), p), Status::kMalformed);
  EXPECT_EQ(p.num_points, 0);
  VelodynePacketBuilder m(0x40, 0x22, 0);
  EXPECT_EQ(d.decode(m.bytes.data(), m.bytes.size(), p), Status::kUnsupported);
  EXPECT_EQ(d.decode(m.bytes.data(), 1205, p), Status::kMalformed);
  EXPECT_EQ(d.decode(m.bytes.data(), 1207, p), Status::kMalformed);
  EXPECT_EQ(d.decode(nullptr, 1206, p), Status::kMalformed);
  hal::VelodyneDataDecoder uninit;
  EXPECT_EQ(uninit.decode(m.bytes.data(), m.bytes.size(), p), Status::kInvalidArgument);
}

TEST(VelodyneDecoder, RangeLimits) {
  hal::LaserTable t;
  ASSERT_EQ(hal::build_laser_table(hal::VelodyneModel::kHdl32e, hal::default_hdl32e_calibration(), t), Status::kOk);
  hal::VelodyneDataDecoder d;
  hal::VelodyneDecoderConfig cfg;
  cfg.min_range_m = 1.0f;
  cfg.max_range_m = 50.0f;
  ASSERT_EQ(d.init(t, cfg), Status::kOk);
  VelodynePacketBuilder b(0x37, 0x21, 0);
  b.azimuths(100, 20);
  b.ret(0, 0, 400, 1);     // 0.8 m: too close
  b.ret(0, 1, 1000, 1);    // 2 m
  b.ret(0, 2, 30000, 1);   // 60 m: too far
  auto& p = scratch();
  ASSERT_EQ(d.decode(b.bytes.data(), b.bytes.size(), p), Status::kOk);
  EXPECT_EQ(p.num_points, 1);
  EXPECT_EQ(p.dropped_by_range, 2);
  // HDL-32E laser 1 at -9.33 deg; index 1 fires 1.152 us after the block.
  EXPECT_NEAR(p.points[0].z_m, 2.0 * std::sin(-9.33 * kDeg), 1e-5);
  EXPECT_NEAR(p.points[0].time_s, 1.152e-6, 1e-11);
  cfg.max_range_m = 0.5f;
  EXPECT_EQ(d.init(t, cfg), Status::kInvalidArgument);
}

TEST(VelodyneModelDetector, InfersFromTimingNotProductId) {
  // VLP-16 single return: packets 12 x 110.592 = 1327 us apart, 0.4 deg blocks,
  // sent with HDL-32E's product id (as in velodyne-pcap-small).
  hal::VelodyneModelDetector det;
  VelodynePacketBuilder a(0x37, 0x21, 3599999500u);  // across the top of the hour
  a.azimuths(0, 40);
  EXPECT_EQ(det.feed(a.bytes.data(), a.bytes.size()), hal::VelodyneModel::kUnknown);
  VelodynePacketBuilder b(0x37, 0x21, 827u);  // 500 + 827 = 1327 us later
  b.azimuths(480, 40);
  EXPECT_EQ(det.feed(b.bytes.data(), b.bytes.size()), hal::VelodyneModel::kVlp16);
  EXPECT_EQ(det.product_id_mismatches(), 1u);

  hal::VelodyneModelDetector hdl;
  VelodynePacketBuilder c(0x37, 0x22, 1000);  // HDL-32E timing with VLP-16's id
  c.azimuths(0, 20);
  VelodynePacketBuilder e(0x37, 0x22, 1553);  // 553 us
  e.azimuths(240, 20);
  hdl.feed(c.bytes.data(), c.bytes.size());
  EXPECT_EQ(hdl.feed(e.bytes.data(), e.bytes.size()), hal::VelodyneModel::kHdl32e);

  hal::VelodyneModelDetector odd;  // 900 us apart fits neither model
  VelodynePacketBuilder f(0x37, 0x22, 900);
  f.azimuths(0, 40);
  odd.feed(c.bytes.data(), c.bytes.size());
  EXPECT_EQ(odd.feed(f.bytes.data(), f.bytes.size()), hal::VelodyneModel::kUnknown);

  hal::VelodyneModelDetector configured(hal::VelodyneModel::kHdl32e);  // configuration wins
  EXPECT_EQ(configured.feed(a.bytes.data(), a.bytes.size()), hal::VelodyneModel::kHdl32e);
}

TEST(VelodyneAssembler, CutsAtWrapAndCountsTruncation) {
  auto d = make_decoder(hal::VelodyneModel::kVlp16);
  static hal::VelodyneRevolutionAssembler<500> asm500;
  auto& p = scratch();
  std::uint16_t az = 34000;
  int completed = 0;
  std::uint32_t first_frame_points = 0;
  for (int k = 0; k < 6; ++k) {  // 6 packets x 4.8 deg from 340 deg: one wrap
    VelodynePacketBuilder b(0x37, 0x22, static_cast<std::uint32_t>(k) * 1327u);
    b.azimuths(az, 40).fill_all(2000, 3);
    ASSERT_EQ(d.decode(b.bytes.data(), b.bytes.size(), p), Status::kOk);
    if (asm500.add(p, k * 1327e-6)) {
      ++completed;
      first_frame_points = asm500.frame_info().num_points + asm500.frame_info().truncated;
      EXPECT_EQ(asm500.frame_info().num_points, 500u);
      EXPECT_GT(asm500.frame_info().truncated, 0u);
    }
    az = static_cast<std::uint16_t>((az + 480) % 36000);
  }
  EXPECT_EQ(completed, 1);
  // Points from 340.0 deg to just below 360 deg: blocks at 340.0 .. 359.6 = 50
  // blocks, every point before the block at 0.0 deg: 50 x 32 = 1600.
  EXPECT_EQ(first_frame_points, 1600u);
  ASSERT_TRUE(asm500.flush());
  EXPECT_EQ(asm500.frame_info().num_points, 500u);
  EXPECT_EQ(asm500.frame_info().truncated, 6u * 384u - 1600u - 500u);
  EXPECT_NEAR(asm500.frame()[0].azimuth_rad, 0.0, 1e-6);
  EXPECT_NEAR(asm500.frame()[0].time_s, 0.0, 1e-9);
  EXPECT_FALSE(asm500.flush());
  EXPECT_EQ(asm500.frames_completed(), 2u);
  asm500.reset();
  EXPECT_EQ(asm500.frames_completed(), 0u);
  EXPECT_EQ(asm500.frame_info().num_points, 0u);
  EXPECT_FALSE(asm500.flush());
}

TEST(VelodynePositionPacket, NmeaPpsAndTimestamp) {
  std::vector<std::uint8_t> b(512, 0);
  const std::uint32_t us = 1234567u;
  for (int i = 0; i < 4; ++i) b[0xC6 + i] = static_cast<std::uint8_t>(us >> (8 * i));
  b[0xCA] = 2;
  // The classic NMEA 0183 example sentence with its published checksum 6A.
  const char* s = "$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6A\r\n";
  std::memcpy(b.data() + 0xCE, s, std::strlen(s));
  hal::VelodynePositionPacket p;
  ASSERT_EQ(hal::decode_velodyne_position_packet(b.data(), b.size(), p), Status::kOk);
  EXPECT_EQ(p.timestamp_us_of_hour, us);
  EXPECT_EQ(p.pps, hal::VelodynePpsStatus::kLocked);
  EXPECT_TRUE(p.nmea_checksum_ok);
  EXPECT_EQ(p.nmea_length, std::strlen(s) - 2);
  b[0xCE + 10] = '9';  // corrupt a digit
  ASSERT_EQ(hal::decode_velodyne_position_packet(b.data(), b.size(), p), Status::kOk);
  EXPECT_FALSE(p.nmea_checksum_ok);
  // 128 bytes with no NUL: bounded, still terminated.
  std::memset(b.data() + 0xCE, 'A', 512 - 0xCE);
  b[0xCA] = 7;
  ASSERT_EQ(hal::decode_velodyne_position_packet(b.data(), b.size(), p), Status::kOk);
  EXPECT_EQ(p.nmea_length, 128);
  EXPECT_EQ(p.nmea[128], '\0');
  EXPECT_EQ(p.pps, hal::VelodynePpsStatus::kInvalid);
  EXPECT_EQ(hal::decode_velodyne_position_packet(b.data(), 511, p), Status::kMalformed);
}

}  // namespace
