// hal/app stream adapters: Xsens bytes -> GPST attitude samples, Velodyne
// packet time -> GPST, and the MTData2 writer they are tested through.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hal/app/velodyne_frame_source.hpp"
#include "hal/app/xsens_attitude_source.hpp"
#include "hal/xsens/mtdata2_writer.hpp"

namespace skyray {
namespace {

using Bytes = std::vector<std::uint8_t>;

struct Packet {
  bool utc = true;
  hal::XsensUtcTime time{250000000, 2020, 6, 3, 3, 3, 0, 0x07};
  bool ticks = true;
  std::uint32_t fine = 4000000000u;
  double q[4] = {1, 0, 0, 0};
  hal::XsensCoordinates frame = hal::XsensCoordinates::kEnu;
};

Bytes encode(const Packet& p) {
  std::uint8_t payload[256];
  hal::MtData2Writer w(payload, sizeof payload);
  w.packet_counter(7);
  if (p.ticks) w.sample_time_fine(p.fine);
  if (p.utc) w.utc_time(p.time);
  w.quaternion(p.q, hal::XsensPrecision::kFloat32, p.frame);
  EXPECT_TRUE(w.ok());
  Bytes out(300);
  const auto n = hal::write_xbus_frame(0xFF, hal::kXbusMidMtData2, payload, w.size(), out.data(), out.size());
  EXPECT_TRUE(n.ok());
  out.resize(n.value());
  return out;
}

std::vector<hal::XsensAttitudeSample> feed(hal::XsensAttitudeSource& src, const Bytes& b, std::size_t chunk) {
  std::vector<hal::XsensAttitudeSample> out;
  std::size_t pos = 0;
  while (pos < b.size()) {
    hal::XsensAttitudeSample s;
    bool ready = false;
    const std::size_t n = std::min(chunk, b.size() - pos);
    pos += src.consume(&b[pos], n, &s, &ready);
    if (ready) out.push_back(s);
  }
  return out;
}

TEST(MtData2Writer, RoundTripThroughTheDecoder) {
  std::uint8_t payload[128];
  hal::MtData2Writer w(payload, sizeof payload);
  const double q[4] = {0.5, -0.5, 0.5, -0.5};
  w.packet_counter(65535);
  w.sample_time_fine(123456789u);
  w.utc_time(hal::XsensUtcTime{999999999u, 2026, 12, 31, 23, 59, 59, 0x04});
  w.quaternion(q, hal::XsensPrecision::kFloat64, hal::XsensCoordinates::kNwu);
  w.status_word(0x2u);
  ASSERT_TRUE(w.ok());
  hal::MtData2 m;
  ASSERT_EQ(hal::decode_mtdata2(payload, w.size(), m), Status::kOk);
  EXPECT_EQ(m.packet_counter, 65535);
  EXPECT_EQ(m.sample_time_fine, 123456789u);
  EXPECT_EQ(m.utc.nanosecond, 999999999u);
  EXPECT_EQ(m.utc.year, 2026);
  EXPECT_EQ(m.utc.second, 59);
  EXPECT_EQ(m.utc.flags, 0x04);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(m.quaternion[i], q[i]);
  EXPECT_EQ(m.orientation_frame, hal::XsensCoordinates::kNwu);
  EXPECT_EQ(m.status_word, 0x2u);
  EXPECT_EQ(m.present, hal::kXsPacketCounter | hal::kXsSampleTimeFine | hal::kXsUtcTime | hal::kXsQuaternion |
                           hal::kXsStatusWord);
  // Too small a buffer is remembered, not overrun.
  std::uint8_t tiny[10];
  hal::MtData2Writer t(tiny, sizeof tiny);
  t.quaternion(q, hal::XsensPrecision::kFloat32, hal::XsensCoordinates::kEnu);
  EXPECT_FALSE(t.ok());
}

TEST(XbusFrameWriter, ExtendedLengthFramesAreReadBack) {
  Bytes data(300, 0xAB);
  Bytes out(400);
  const auto n = hal::write_xbus_frame(0xFF, 0x36, data.data(), data.size(), out.data(), out.size());
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(n.value(), 307u);
  EXPECT_EQ(out[3], 0xFF);  // extended length marker
  hal::XbusFramer<512> fr;
  hal::XbusFrame f;
  bool ready = false;
  fr.consume(out.data(), n.value(), f, ready);
  ASSERT_TRUE(ready);
  EXPECT_EQ(f.size, 300u);
  EXPECT_FALSE(hal::write_xbus_frame(0xFF, 0x36, data.data(), data.size(), out.data(), 306).ok());
}

TEST(XsensAttitudeSource, UtcTimeIsPutOnGpstWithTheLeapSeconds) {
  hal::XsensAttitudeSource src;
  const auto s = feed(src, encode(Packet{}), 1);
  ASSERT_EQ(s.size(), 1u);
  // 2020-06-03 03:03:00.25 UTC = 03:03:18.25 GPST (18 leap seconds since 2017).
  EXPECT_NEAR(s[0].t_gpst_s, from_calendar(2020, 6, 3, 3, 3, 18.25).to_seconds(), 1e-6);
  EXPECT_TRUE(s[0].from_utc);
  EXPECT_EQ(s[0].q_wxyz[0], 1.0);
}

TEST(XsensAttitudeSource, SampleTimeFineCarriesTheAnchorAcrossItsWrap) {
  hal::XsensAttitudeSource src;
  Packet first;  // fine 4 000 000 000: 29 496 730 ticks below the 32-bit wrap
  Packet later;
  later.utc = false;
  later.fine = first.fine + 300000000u;  // wraps; 30 000 s later
  Packet orphan;
  orphan.utc = false;
  orphan.ticks = false;
  Bytes b = encode(orphan);  // nothing to anchor it to: no sample
  for (const Bytes& p : {encode(first), encode(later)}) b.insert(b.end(), p.begin(), p.end());
  const auto s = feed(src, b, 7);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(s[1].t_gpst_s - s[0].t_gpst_s, 30000.0, 1e-6);
  EXPECT_FALSE(s[1].from_utc);
  EXPECT_EQ(src.stats().no_time, 1u);
}

TEST(XsensAttitudeSource, InvalidUtcFlagsGiveNoTime) {
  hal::XsensAttitudeSource src;
  Packet p;
  p.time.flags = 0x03;  // time of week and week valid, UTC (leap seconds) not
  EXPECT_TRUE(feed(src, encode(p), 64).empty());
  EXPECT_EQ(src.stats().no_time, 1u);
}

TEST(XsensAttitudeSource, NwuIsTurnedIntoEnuAndNedIsRefused) {
  hal::XsensAttitudeSource src;
  Packet nwu;
  nwu.frame = hal::XsensCoordinates::kNwu;  // identity in NWU: the body x axis points north
  Packet ned;
  ned.frame = hal::XsensCoordinates::kNed;
  Bytes b = encode(nwu);
  const Bytes n = encode(ned);
  b.insert(b.end(), n.begin(), n.end());
  const auto s = feed(src, b, 5);
  ASSERT_EQ(s.size(), 1u);
  // Body x -> ENU: rotate (1,0,0) by q; north is (0,1,0).
  const double w = s[0].q_wxyz[0], x = s[0].q_wxyz[1], y = s[0].q_wxyz[2], z = s[0].q_wxyz[3];
  const double ex = 1 - 2 * (y * y + z * z), ey = 2 * (x * y + w * z), ez = 2 * (x * z - w * y);
  EXPECT_NEAR(ex, 0.0, 1e-7);
  EXPECT_NEAR(ey, 1.0, 1e-7);
  EXPECT_NEAR(ez, 0.0, 1e-7);
  EXPECT_EQ(src.stats().unsupported_frame, 1u);
}

TEST(XsensAttitudeSource, ACorruptFrameIsDroppedAndTheNextOneDecodes) {
  hal::XsensAttitudeSource src;
  Bytes bad = encode(Packet{});
  bad[10] ^= 0x40;  // checksum now fails
  Bytes b = bad;
  const Bytes good = encode(Packet{});
  b.insert(b.end(), good.begin(), good.end());
  EXPECT_EQ(feed(src, b, 3).size(), 1u);
  EXPECT_EQ(src.framer_counters().bad_checksum, 1u);
}

TEST(VelodynePacketTime, HourComesFromTheReceiveClockWithin30Minutes) {
  // 2020-06-03 03:00:00 UTC as Unix time.
  const std::int64_t hour_unix_s = 1591153200;
  const GnssTime hour_gpst = utc_to_gpst(from_calendar(2020, 6, 3, 3, 0, 0.0));
  // Stamp 12.345678 s into the hour, received 2 s later.
  GnssTime t = hal::velodyne_packet_gpst(12345678u, (hour_unix_s + 14) * 1000000000LL);
  EXPECT_EQ(t.sec, hour_gpst.sec + 12);
  EXPECT_NEAR(t.frac, 0.345678, 1e-9);
  // Stamped just before the hour, received just after it: the previous hour.
  t = hal::velodyne_packet_gpst(3599999000u, (hour_unix_s + 1) * 1000000000LL);
  EXPECT_NEAR(diff_s(t, hour_gpst), -0.001, 1e-9);
  // Stamped just after the hour, clock still just before it: the next hour.
  t = hal::velodyne_packet_gpst(500000u, (hour_unix_s - 1) * 1000000000LL);
  EXPECT_NEAR(diff_s(t, hour_gpst), 0.5, 1e-9);
}

TEST(VelodyneFrameSource, RefusesPacketsWithoutAClockOrWithABadFlag) {
  static hal::VelodyneFrameSource<1000> src;
  ASSERT_EQ(src.init(hal::VelodyneModel::kHdl32e, hal::default_hdl32e_calibration(), {}), Status::kOk);
  Bytes p(hal::kVelodyneDataPacketBytes, 0);
  bool ready = true;
  EXPECT_EQ(src.add_packet(p.data(), p.size(), 0, &ready), Status::kNotFound);
  EXPECT_FALSE(ready);
  EXPECT_NE(src.add_packet(p.data(), p.size(), 1591153200000000000LL, &ready), Status::kOk);  // no FF EE flag
  EXPECT_EQ(src.stats().no_clock, 1u);
  EXPECT_EQ(src.stats().bad_packets, 1u);
  EXPECT_FALSE(src.flush());
}

/// An HDL-32E strongest-return packet: 12 blocks of one firing sequence each
/// (46.08 us, 0.1659 deg apart at 10 Hz), every laser at 10 m.
Bytes hdl32e_packet(int index, std::uint32_t us_of_hour) {
  Bytes p(hal::kVelodyneDataPacketBytes, 0);
  for (int b = 0; b < 12; ++b) {
    const int seq = index * 12 + b;
    const auto az = static_cast<std::uint16_t>(std::lround(seq * 16.5888) % 36000);
    std::uint8_t* blk = &p[static_cast<std::size_t>(b) * 100];
    blk[0] = 0xFF;
    blk[1] = 0xEE;
    blk[2] = static_cast<std::uint8_t>(az & 0xFF);
    blk[3] = static_cast<std::uint8_t>(az >> 8);
    for (int l = 0; l < 32; ++l) {
      blk[4 + 3 * l] = 0x88;  // 5000 x 2 mm = 10 m
      blk[5 + 3 * l] = 0x13;
      blk[6 + 3 * l] = 1;
    }
  }
  for (int i = 0; i < 4; ++i) p[1200 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(us_of_hour >> (8 * i));
  p[1204] = 0x37;
  p[1205] = 0x21;
  return p;
}

TEST(VelodyneFrameSource, AGapDropsTheRevolutionInProgress) {
  constexpr std::int64_t kClock_ns = 1591153200LL * 1000000000LL + 5000000000LL;  // 03:00:05 UTC
  static hal::VelodyneFrameSource<80000> src;
  ASSERT_EQ(src.init(hal::VelodyneModel::kHdl32e, hal::default_hdl32e_calibration(), {}), Status::kOk);
  // 181 packets make one turn. Turn 1 is whole; turn 2 loses its packets
  // 250..299 (27.6 ms); turn 3 is whole again.
  std::vector<std::size_t> sizes;
  std::vector<double> times;
  for (int k = 0; k < 3 * 181 + 5; ++k) {
    if (k >= 250 && k < 300) continue;
    const Bytes p = hdl32e_packet(k, 5000000u + static_cast<std::uint32_t>(k) * 553u);
    bool ready = false;
    ASSERT_EQ(src.add_packet(p.data(), p.size(), kClock_ns, &ready), Status::kOk);
    if (ready) {
      sizes.push_back(src.frame_size());
      times.push_back(src.frame_time_gpst_s());
    }
  }
  EXPECT_EQ(src.stats().gaps, 1u);
  EXPECT_EQ(src.stats().truncated_points, 0u);
  // Turn 1 (full), the part of turn 2 after the gap, turn 3 (full); the part
  // of turn 2 before the gap (packets 181..249) is in none of them.
  ASSERT_EQ(sizes.size(), 3u);
  EXPECT_NEAR(static_cast<double>(sizes[0]), 2170 * 32, 2 * 12 * 32);
  EXPECT_NEAR(static_cast<double>(sizes[1]), (362 - 300) * 12 * 32, 2 * 12 * 32);
  EXPECT_NEAR(static_cast<double>(sizes[2]), 2170 * 32, 2 * 12 * 32);
  // Times: GPST = UTC + 18 s; the frame after the gap starts at packet 300.
  const double t0 = utc_to_gpst(from_calendar(2020, 6, 3, 3, 0, 5.0)).to_seconds();
  EXPECT_NEAR(times[0] - t0, 0.0, 1e-4);
  EXPECT_NEAR(times[1] - t0, 300 * 553e-6, 1e-4);
}

TEST(VelodyneFrameSource, AnUnsynchronisedSensorClockIsReplacedByTheReceiveClock) {
  // The sensor says 140 s into its hour while the receive clock is 1671 s into
  // the UTC hour (the TIER IV capture): placing by the hour would be 25 min off.
  constexpr std::int64_t kHour_unix_s = 1673398800;  // 2023-01-11 01:00:00 UTC
  static hal::VelodyneFrameSource<80000> src;
  ASSERT_EQ(src.init(hal::VelodyneModel::kHdl32e, hal::default_hdl32e_calibration(), {}), Status::kOk);
  std::vector<double> times;
  for (int k = 0; k < 2 * 181 + 5; ++k) {
    // The receive clock jitters (+-0.3 ms); the sensor's spacing is exact.
    const std::int64_t clock_ns = (kHour_unix_s + 1671) * 1000000000LL + k * 553000LL + (k % 3) * 300000LL;
    const Bytes p = hdl32e_packet(k, 140000000u + static_cast<std::uint32_t>(k) * 553u);
    bool ready = false;
    ASSERT_EQ(src.add_packet(p.data(), p.size(), clock_ns, &ready), Status::kOk);
    if (ready) times.push_back(src.frame_time_gpst_s());
  }
  EXPECT_TRUE(src.stats().receive_clock);
  EXPECT_NEAR(src.stats().sensor_clock_offset_s, 140.0 - 1671.0, 1e-6);
  ASSERT_EQ(times.size(), 2u);
  const double first_gpst = utc_to_gpst(from_calendar(2023, 1, 11, 1, 27, 51.0)).to_seconds();
  EXPECT_NEAR(times[0] - first_gpst, 0.0, 1e-5);  // the first packet's receive time
  EXPECT_NEAR(times[1] - times[0], 181 * 553e-6, 553e-6);  // one turn by the sensor's clock
}

TEST(VelodyneFrameSource, ASynchronisedSensorKeepsItsOwnTime) {
  // Sensor on UTC, receive clock 40 ms late (network + capture latency).
  constexpr std::int64_t kHour_unix_s = 1673398800;
  static hal::VelodyneFrameSource<80000> src;
  ASSERT_EQ(src.init(hal::VelodyneModel::kHdl32e, hal::default_hdl32e_calibration(), {}), Status::kOk);
  std::vector<double> times;
  for (int k = 0; k < 181 + 5; ++k) {
    const std::int64_t clock_ns = (kHour_unix_s + 1671) * 1000000000LL + 40000000LL + k * 553000LL;
    const Bytes p = hdl32e_packet(k, 1671000000u + static_cast<std::uint32_t>(k) * 553u);
    bool ready = false;
    ASSERT_EQ(src.add_packet(p.data(), p.size(), clock_ns, &ready), Status::kOk);
    if (ready) times.push_back(src.frame_time_gpst_s());
  }
  EXPECT_FALSE(src.stats().receive_clock);
  EXPECT_NEAR(src.stats().sensor_clock_offset_s, -0.040, 1e-6);
  ASSERT_EQ(times.size(), 1u);
  EXPECT_NEAR(times[0] - utc_to_gpst(from_calendar(2023, 1, 11, 1, 27, 51.0)).to_seconds(), 0.0, 1e-5);
}

}  // namespace
}  // namespace skyray
