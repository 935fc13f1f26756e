// GPS LNAV subframe rules on hand-built subframes: IODE consistency, 10-bit
// week rollover, toe in the next week, padding bits, subframe order.
#include <gtest/gtest.h>

#include <cmath>

#include "hal/ubx/gps_lnav.hpp"
#include "hal/ubx/nav_bits.hpp"

namespace skyray::hal {
namespace {

constexpr double kPi = 3.1415926535898;

/// A plausible GPS ephemeris (values picked by hand, all on broadcast LSBs).
KeplerEphemeris sample(int week, double ttr_tow, double toe_tow) {
  KeplerEphemeris e;
  e.sat = SatId{GnssSystem::kGps, 12};
  e.iode = 77;
  e.iodc = 0x100 + 77;
  e.sva = 2;
  e.week = week;
  e.ttr = GnssTime::from_week_tow(week, ttr_tow);
  e.toes = std::fmod(toe_tow, 604800.0);
  e.toe = nearest_week(GnssTime::from_week_tow(week, e.toes), e.ttr);
  e.toc = e.toe;
  e.sqrt_a = 5153.5 + 0x1p-19;
  e.e = 0.01;
  e.m0_rad = -1.0;  // negative, spans words 4/5 in SF2
  e.i0_rad = 0.3 * kPi;
  e.omega0_rad = -2.0;
  e.omega_rad = 1.5;
  e.omega_dot_radps = -8e-9;
  e.af0_s = -1.5e-4;
  e.tgd_s[0] = -1.1e-8;
  return e;
}

TEST(Lnav, WordPackingIgnoresPaddingAndDropsParity) {
  std::uint32_t w[10] = {};
  w[0] = (0x8Bu << 22) | 0xC0000000u;  // preamble, padding bits set
  w[1] = (1234u << 13) | (3u << 8);    // TOW count 1234, subframe id 3 (HOW bits 20-22)
  const LnavSubframe sf = lnav_pack_words(w);
  EXPECT_TRUE(lnav_has_preamble(sf));
  EXPECT_EQ(lnav_subframe_id(sf), 3);
  EXPECT_EQ(lnav_how_tow_s(sf), 1234.0 * 6.0);
  EXPECT_EQ(sf.bits[0], 0x8B);
}

TEST(Lnav, ParityOfKnownWord) {
  // All-zero data with D29* = D30* = 0 has all-zero parity; with D30* = 1 the
  // equations for D26, D28, D29 flip (IS-GPS-200 Table 20-XIV).
  EXPECT_EQ(lnav_parity(0, 0, 0), 0u);
  EXPECT_EQ(lnav_parity(0, 0, 1), 0x16u);  // D26 D28 D29 -> 010110
  EXPECT_EQ(lnav_parity(0, 1, 0), 0x29u);  // D25 D27 D30 -> 101001
}

TEST(Lnav, MixedUploadIsRejected) {
  LnavSubframe s1, s2, s3;
  lnav_encode_ephemeris(sample(2050, 345600, 352800), &s1, &s2, &s3);
  KeplerEphemeris out;
  ASSERT_EQ(lnav_decode_ephemeris(s1, s2, s3, SatId{GnssSystem::kGps, 12}, 2050, &out), Status::kOk);
  KeplerEphemeris other = sample(2050, 345600, 352800);
  other.iode = 78;
  other.iodc = 78;
  LnavSubframe t1, t2, t3;
  lnav_encode_ephemeris(other, &t1, &t2, &t3);
  EXPECT_EQ(lnav_decode_ephemeris(s1, t2, s3, other.sat, 2050, &out), Status::kInvalidArgument);
  EXPECT_EQ(lnav_decode_ephemeris(s1, s2, t3, other.sat, 2050, &out), Status::kInvalidArgument);
  EXPECT_EQ(lnav_decode_ephemeris(s2, s1, s3, other.sat, 2050, &out), Status::kMalformed);
}

TEST(Lnav, WeekRolloverAndToeInNextWeek) {
  // Transmitted at the very end of week 2050 (WN mod 1024 = 2), toe 2 h into week 2051.
  const KeplerEphemeris want = sample(2050, 604200, 604800 + 7200);
  LnavSubframe s1, s2, s3;
  lnav_encode_ephemeris(want, &s1, &s2, &s3);
  EXPECT_EQ(get_field(s1.bits, kLnavBits, bits_u(48, 10)), 2);
  for (int ref : {2050, 1800, 2300}) {
    KeplerEphemeris got;
    ASSERT_EQ(lnav_decode_ephemeris(s1, s2, s3, want.sat, ref, &got), Status::kOk);
    EXPECT_EQ(got.week, 2051) << ref;
    EXPECT_EQ(got.toes, 7200.0);
    EXPECT_NEAR(diff_s(got.toe, GnssTime::from_week_tow(2051, 7200.0)), 0.0, 1e-9);
    EXPECT_NEAR(diff_s(got.ttr, GnssTime::from_week_tow(2050, 604200.0)), 0.0, 1e-9);
  }
  // A reference more than 512 weeks away picks the other era: that is the 10-bit limit.
  KeplerEphemeris got;
  ASSERT_EQ(lnav_decode_ephemeris(s1, s2, s3, want.sat, 2050 - 600, &got), Status::kOk);
  EXPECT_EQ(got.week, 2051 - 1024);
}

TEST(Lnav, SignedFieldsSurviveTheirBroadcastWidth) {
  const KeplerEphemeris want = sample(2050, 345600, 352800);
  LnavSubframe s1, s2, s3;
  lnav_encode_ephemeris(want, &s1, &s2, &s3);
  KeplerEphemeris got;
  ASSERT_EQ(lnav_decode_ephemeris(s1, s2, s3, want.sat, 2050, &got), Status::kOk);
  EXPECT_NEAR(got.m0_rad, -1.0, 0x1p-31 * kPi);
  EXPECT_NEAR(got.omega0_rad, -2.0, 0x1p-31 * kPi);
  EXPECT_NEAR(got.af0_s, -1.5e-4, 0x1p-31);
  EXPECT_NEAR(got.tgd_s[0], -1.1e-8, 0x1p-31);
  EXPECT_EQ(got.sqrt_a, 5153.5 + 0x1p-19);
  EXPECT_EQ(got.iodc, 0x100 + 77);
  EXPECT_EQ(got.sva, 2);
}

TEST(Lnav, KlobucharOnlyFromPage18) {
  KlobucharParams ion;
  ion.alpha[0] = 10 * 0x1p-30;
  ion.beta[3] = -3 * 65536.0;
  LnavSubframe sf4;
  lnav_encode_klobuchar(ion, 1200.0, &sf4);
  KlobucharParams got;
  ASSERT_EQ(lnav_decode_klobuchar(sf4, &got), Status::kOk);
  EXPECT_EQ(got.alpha[0], 10 * 0x1p-30);
  EXPECT_EQ(got.beta[3], -3 * 65536.0);
  set_field(sf4.bits, kLnavBits, bits_u(50, 6), 55);  // page 17 (special messages)
  EXPECT_EQ(lnav_decode_klobuchar(sf4, &got), Status::kNotFound);
}

}  // namespace
}  // namespace skyray::hal
