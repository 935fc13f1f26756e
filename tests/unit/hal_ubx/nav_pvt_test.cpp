// NAV-PVT decoding from a payload laid out byte by byte in the test.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "hal/ubx/nav_pvt.hpp"

namespace skyray::hal {
namespace {

void le(std::vector<std::uint8_t>* p, std::size_t off, std::uint64_t v, int n) {
  for (int i = 0; i < n; ++i) (*p)[off + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
}

std::vector<std::uint8_t> hand_payload() {
  std::vector<std::uint8_t> p(92, 0);
  le(&p, 0, 223811000u, 4);  // iTOW
  le(&p, 4, 2024, 2);
  p[6] = 8; p[7] = 13; p[8] = 14; p[9] = 9; p[10] = 53;
  p[11] = 0x07;                          // validDate | validTime | fullyResolved
  le(&p, 12, 25, 4);                     // tAcc 25 ns
  le(&p, 16, static_cast<std::uint32_t>(-123456), 4);  // nano
  p[20] = 3;                             // 3D
  p[21] = 0x81;                          // gnssFixOK, carrSoln = 2 (fixed)
  p[23] = 17;                            // numSV
  le(&p, 24, 1141698000u, 4);            // lon 114.1698 deg
  le(&p, 28, 223017000u, 4);             // lat 22.3017 deg
  le(&p, 32, 12345, 4);                  // height 12.345 m
  le(&p, 36, static_cast<std::uint32_t>(-2500), 4);  // hMSL -2.5 m
  le(&p, 40, 1500, 4);
  le(&p, 44, 2500, 4);
  le(&p, 48, static_cast<std::uint32_t>(-1000), 4);  // velN -1 m/s
  le(&p, 52, 2000, 4);
  le(&p, 56, 30, 4);
  le(&p, 60, 2236, 4);
  le(&p, 64, 11656505, 4);               // headMot 116.56505 deg
  le(&p, 68, 120, 4);
  le(&p, 72, 500000, 4);                 // headAcc 5 deg
  le(&p, 76, 135, 2);                    // pDOP 1.35
  le(&p, 84, static_cast<std::uint32_t>(-9000000), 4);  // headVeh -90 deg
  le(&p, 88, static_cast<std::uint16_t>(-250), 2);      // magDec -2.5 deg
  le(&p, 90, 100, 2);
  return p;
}

TEST(NavPvt, DecodesEveryFieldInItsUnit) {
  const auto p = hand_payload();
  NavPvt v;
  ASSERT_EQ(decode_nav_pvt(p.data(), p.size(), &v), Status::kOk);
  EXPECT_EQ(v.itow_ms, 223811000u);
  EXPECT_EQ(v.year, 2024);
  EXPECT_EQ(v.second, 53);
  EXPECT_EQ(v.nano_ns, -123456);
  EXPECT_EQ(v.fix_type, PvtFixType::k3D);
  EXPECT_TRUE(v.gnss_fix_ok());
  EXPECT_EQ(v.carrier_solution(), 2);
  EXPECT_EQ(v.num_sv, 17);
  EXPECT_NEAR(v.lon_deg, 114.1698, 1e-9);
  EXPECT_NEAR(v.lat_deg, 22.3017, 1e-9);
  EXPECT_NEAR(v.height_m, 12.345, 1e-9);
  EXPECT_NEAR(v.height_msl_m, -2.5, 1e-9);
  EXPECT_NEAR(v.h_acc_m, 1.5, 1e-9);
  EXPECT_NEAR(v.vel_n_mps, -1.0, 1e-9);
  EXPECT_NEAR(v.vel_e_mps, 2.0, 1e-9);
  EXPECT_NEAR(v.ground_speed_mps, 2.236, 1e-9);
  EXPECT_NEAR(v.head_mot_deg, 116.56505, 1e-9);
  EXPECT_NEAR(v.head_acc_deg, 5.0, 1e-9);
  EXPECT_NEAR(v.pdop, 1.35, 1e-9);
  EXPECT_TRUE(v.has_vehicle_heading);
  EXPECT_NEAR(v.head_veh_deg, -90.0, 1e-9);
  EXPECT_NEAR(v.mag_dec_deg, -2.5, 1e-9);
  // 2024-08-13 (Tuesday of GPS week 2327) 14:09:53 UTC - 123456 ns, GPS-UTC = 18 s:
  // TOW = 2*86400 + 14*3600 + 9*60 + 53 + 18 - 0.000123456 s, the iTOW of the payload.
  GnssTime t;
  ASSERT_TRUE(v.gpst(&t));
  int week = 0;
  double tow = 0.0;
  t.to_week_tow(&week, &tow);
  EXPECT_EQ(week, 2327);
  EXPECT_NEAR(tow, 223811.0 - 0.000123456, 1e-9);
  v.valid = 0x01;
  EXPECT_FALSE(v.gpst(&t));
}

TEST(NavPvt, OldShortPayloadAndTruncation) {
  const auto p = hand_payload();
  NavPvt v;
  ASSERT_EQ(decode_nav_pvt(p.data(), 84, &v), Status::kOk);
  EXPECT_FALSE(v.has_vehicle_heading);
  EXPECT_EQ(decode_nav_pvt(p.data(), 83, &v), Status::kMalformed);
  auto q = p;
  q[20] = 9;  // fixType out of range
  EXPECT_EQ(decode_nav_pvt(q.data(), q.size(), &v), Status::kMalformed);
}

TEST(NavPvt, EncoderWritesTheSameBytes) {
  const auto p = hand_payload();
  NavPvt v;
  ASSERT_EQ(decode_nav_pvt(p.data(), p.size(), &v), Status::kOk);
  std::uint8_t out[92];
  const auto n = encode_nav_pvt(v, out, sizeof out);
  ASSERT_TRUE(n.ok());
  ASSERT_EQ(n.value(), 92u);
  EXPECT_EQ(std::memcmp(out, p.data(), 92), 0);
  EXPECT_FALSE(encode_nav_pvt(v, out, 91).ok());
}

}  // namespace
}  // namespace skyray::hal
