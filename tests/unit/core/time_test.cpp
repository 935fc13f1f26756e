#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "core/time/gnss_time.hpp"

namespace skyray {
namespace {

TEST(GnssTime, CalendarToWeekTow) {
  // RTKLIB's .pos header for the TST drive: 2019/04/28 12:44:34.0 GPST = week 2051, 45874.0 s.
  int week = 0;
  double tow = 0.0;
  from_calendar(2019, 4, 28, 12, 44, 34.0).to_week_tow(&week, &tow);
  EXPECT_EQ(week, 2051);
  EXPECT_DOUBLE_EQ(tow, 45874.0);
  // GPS epoch and the first rollover (1999-08-22 = week 1024, tow 0).
  EXPECT_EQ(from_calendar(1980, 1, 6, 0, 0, 0.0).sec, 0);
  from_calendar(1999, 8, 22, 0, 0, 0.0).to_week_tow(&week, &tow);
  EXPECT_EQ(week, 1024);
  EXPECT_DOUBLE_EQ(tow, 0.0);
  // Second rollover 2019-04-07 = week 2048.
  from_calendar(2019, 4, 7, 0, 0, 0.0).to_week_tow(&week, &tow);
  EXPECT_EQ(week, 2048);
}

// Hostile times (a corrupted TOW or week, NaN, inf) saturate at +-kTimeLimitS
// instead of overflowing the integer seconds (undefined behaviour, found by
// fuzz_rinex_nav); differences and week/TOW stay finite and ordered.
TEST(GnssTime, HostileInputsSaturate) {
  const auto lim = static_cast<std::int64_t>(kTimeLimitS);
  EXPECT_EQ(GnssTime::from_seconds(1e300).sec, lim);
  EXPECT_EQ(GnssTime::from_seconds(-1e300).sec, -lim);
  EXPECT_EQ(GnssTime::from_seconds(std::numeric_limits<double>::infinity()).sec, lim);
  EXPECT_EQ(GnssTime::from_seconds(std::numeric_limits<double>::quiet_NaN()).sec, lim);
  EXPECT_EQ(GnssTime::from_week_tow(2051, 5.11218e105).sec, lim);
  EXPECT_EQ(GnssTime::from_week_tow(std::numeric_limits<int>::min(), -1e300).sec, -lim);
  const GnssTime far = GnssTime::from_seconds(-1e300);
  EXPECT_EQ(add_s(far, -1e300).sec, -lim);
  EXPECT_EQ(add_s(far, -604800.0).sec, -lim);
  EXPECT_EQ(add_s(GnssTime::from_seconds(1.2e9), std::numeric_limits<double>::quiet_NaN()).sec, lim);
  GnssTime raw;  // a caller may set sec to anything
  raw.sec = std::numeric_limits<std::int64_t>::min();
  EXPECT_TRUE(std::isfinite(diff_s(raw, GnssTime::from_seconds(796435200.0))));
  EXPECT_EQ(add_s(raw, -604800.0).sec, -lim);
  for (const GnssTime& t : {GnssTime::from_seconds(1e300), GnssTime::from_seconds(-1e300)}) {
    EXPECT_GE(t.frac, 0.0);
    EXPECT_LT(t.frac, 1.0);
    int week = 0;
    double tow = -1.0;
    t.to_week_tow(&week, &tow);
    EXPECT_GE(tow, 0.0);
    EXPECT_LT(tow, 604800.0);
  }
  EXPECT_GT(diff_s(GnssTime::from_seconds(1e300), GnssTime::from_seconds(1.2e9)), 9e12);
  // Ordinary times are untouched: exact to the fraction.
  const GnssTime t = add_s(GnssTime::from_week_tow(2051, 45874.25), 0.5);
  EXPECT_EQ(t.sec, 2051LL * 604800 + 45874);
  EXPECT_DOUBLE_EQ(t.frac, 0.75);
}

TEST(GnssTime, CalendarRoundTripAndFractions) {
  const GnssTime t = from_calendar(2020, 6, 3, 3, 2, 27.004);
  int y, mo, d, h, mi;
  double s;
  to_calendar(t, &y, &mo, &d, &h, &mi, &s);
  EXPECT_EQ(y, 2020);
  EXPECT_EQ(mo, 6);
  EXPECT_EQ(d, 3);
  EXPECT_EQ(h, 3);
  EXPECT_EQ(mi, 2);
  EXPECT_NEAR(s, 27.004, 1e-9);
  // Differences keep sub-nanosecond precision far from the epoch.
  const GnssTime a = add_s(t, 1e-10);
  EXPECT_NEAR(diff_s(a, t), 1e-10, 1e-15);
  EXPECT_NEAR(diff_s(add_s(t, -0.07), t), -0.07, 1e-15);
}

TEST(GnssTime, LeapSecondsAndScales) {
  EXPECT_EQ(leap_seconds_at_gpst(from_calendar(2019, 4, 28, 0, 0, 0.0)), 18);
  EXPECT_EQ(leap_seconds_at_gpst(from_calendar(2016, 6, 1, 0, 0, 0.0)), 17);
  EXPECT_EQ(leap_seconds_at_gpst(from_calendar(2005, 4, 2, 0, 0, 0.0)), 13);
  // 2017-01-01 00:00:00 UTC = 00:00:18 GPST; one second earlier in GPST is still 17.
  EXPECT_EQ(leap_seconds_at_gpst(from_calendar(2017, 1, 1, 0, 0, 18.0)), 18);
  EXPECT_EQ(leap_seconds_at_gpst(from_calendar(2017, 1, 1, 0, 0, 16.0)), 17);
  const GnssTime utc = from_calendar(2020, 6, 3, 3, 0, 0.0);
  EXPECT_DOUBLE_EQ(diff_s(utc_to_gpst(utc), utc), 18.0);
  EXPECT_DOUBLE_EQ(diff_s(gpst_to_utc(utc_to_gpst(utc)), utc), 0.0);
  // BDT = GPST - 14 s; BDT week 0 = GPS week 1356.
  const GnssTime g = from_calendar(2019, 4, 28, 12, 0, 0.0);
  EXPECT_DOUBLE_EQ(diff_s(gpst_to_bdt(g), g), -14.0);
  int week = 0;
  double tow = 0.0;
  bdt_to_gpst(from_calendar(2006, 1, 1, 0, 0, 0.0)).to_week_tow(&week, &tow);
  EXPECT_EQ(week, kBdtWeekOffset);
  EXPECT_DOUBLE_EQ(tow, 14.0);
}

TEST(GnssTime, WeekRolloverResolution) {
  EXPECT_EQ(resolve_week(3, 1024, 2051), 2051);      // 2051 % 1024 = 3
  EXPECT_EQ(resolve_week(1023, 1024, 2049), 2047);   // just before the 2048 rollover
  EXPECT_EQ(resolve_week(0, 1024, 2047), 2048);      // just after it
  EXPECT_EQ(resolve_week(700, 8192, 2051), 700);     // far: 13-bit weeks stay as they are
  const GnssTime ref = GnssTime::from_week_tow(2051, 10.0);
  EXPECT_EQ(diff_s(nearest_week(GnssTime::from_week_tow(2051, 604000.0), ref), ref), 604000.0 - 10.0 - 604800.0);
  EXPECT_EQ(diff_s(nearest_day(add_s(ref, 86000.0), ref), ref), 86000.0 - 86400.0);
}

}  // namespace
}  // namespace skyray
