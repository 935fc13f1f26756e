#include <gtest/gtest.h>

#include "core/gnss/sat_id.hpp"
#include "core/gnss/signals.hpp"

namespace skyray {
namespace {

TEST(SatId, IndexRoundTripAndRinexNames) {
  for (int i = 0; i < kMaxSatellites; ++i) EXPECT_EQ(sat_from_index(i).index(), i);
  EXPECT_EQ(sat_from_index(kMaxSatellites).index(), -1);
  SatId s;
  ASSERT_TRUE(parse_sat_id("C12", 3, &s));
  EXPECT_EQ(s.sys, GnssSystem::kBeidou);
  EXPECT_EQ(s.prn, 12);
  char name[4];
  s.to_rinex(name);
  EXPECT_STREQ(name, "C12");
  ASSERT_TRUE(parse_sat_id(" 5", 2, &s));  // RINEX 2 without letter: GPS
  EXPECT_EQ(s.sys, GnssSystem::kGps);
  ASSERT_TRUE(parse_sat_id("S20", 3, &s));
  EXPECT_EQ(s.prn, 120);
  EXPECT_FALSE(parse_sat_id("G33", 3, &s));
  EXPECT_FALSE(parse_sat_id("X01", 3, &s));
  EXPECT_FALSE(parse_sat_id("G0x", 3, &s));
}

TEST(Signals, SlotsPrioritiesFrequencies) {
  EXPECT_EQ(frequency_slot(GnssSystem::kBeidou, '2'), 0);  // B1I
  EXPECT_EQ(frequency_slot(GnssSystem::kGalileo, '7'), 1);
  EXPECT_GT(code_priority(GnssSystem::kGps, {'1', 'C'}), code_priority(GnssSystem::kGps, {'1', 'W'}));
  EXPECT_EQ(code_priority(GnssSystem::kGps, {'1', 'Z'}), 0);
  EXPECT_DOUBLE_EQ(signal_frequency_hz(GnssSystem::kBeidou, {'2', 'I'}, 0), 1561.098e6);
  EXPECT_DOUBLE_EQ(signal_frequency_hz(GnssSystem::kGlonass, {'1', 'C'}, -7), 1602e6 - 7 * 0.5625e6);
  EXPECT_DOUBLE_EQ(signal_frequency_hz(GnssSystem::kGlonass, {'1', 'C'}, 9), 0.0);
}

}  // namespace
}  // namespace skyray
