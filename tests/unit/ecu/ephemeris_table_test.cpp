// EphemerisTable: RTKLIB cmpeph order (ttr, toe, sat), duplicate replacement,
// eviction of the oldest toe, all checked against hand-built records.
#include <gtest/gtest.h>

#include "hal/app/ephemeris_table.hpp"

namespace skyray::hal {
namespace {

KeplerEphemeris make(int prn, int iode, std::int64_t toe_s, std::int64_t ttr_s) {
  KeplerEphemeris e;
  e.sat = SatId{GnssSystem::kGps, static_cast<std::uint8_t>(prn)};
  e.iode = iode;
  e.toe.sec = toe_s;
  e.ttr.sec = ttr_s;
  return e;
}

TEST(EphemerisTable, KeepsTransmissionTimeThenToeThenSatelliteOrder) {
  EphemerisTable<8> t;
  t.insert(make(5, 1, 7200, 300));
  t.insert(make(3, 2, 7200, 100));
  t.insert(make(9, 3, 0, 300));    // same ttr as G05, earlier toe: goes before it
  t.insert(make(2, 4, 7200, 300)); // same ttr and toe as G05, lower PRN: before it
  ASSERT_EQ(t.size(), 4);
  const int want_prn[4] = {3, 9, 2, 5};
  for (int i = 0; i < 4; ++i) EXPECT_EQ(t[i].sat.prn, want_prn[i]) << i;
  EXPECT_EQ(t.stats().inserted, 4u);
  EXPECT_EQ(t.stats().replaced, 0u);
}

TEST(EphemerisTable, EqualKeysKeepArrivalOrderLikeStableSort) {
  EphemerisTable<4> t;
  KeplerEphemeris a = make(7, 10, 7200, 100), b = make(7, 11, 7200, 100);
  t.insert(a);
  t.insert(b);
  ASSERT_EQ(t.size(), 2);
  EXPECT_EQ(t[0].iode, 10);
  EXPECT_EQ(t[1].iode, 11);
}

TEST(EphemerisTable, ReplacesSameSatIodeToe) {
  EphemerisTable<4> t;
  t.insert(make(7, 10, 7200, 100));
  t.insert(make(8, 20, 7200, 150));
  KeplerEphemeris again = make(7, 10, 7200, 200);  // re-broadcast, later transmission
  again.af0_s = 1e-4;
  t.insert(again);
  ASSERT_EQ(t.size(), 2);
  EXPECT_EQ(t.stats().replaced, 1u);
  EXPECT_EQ(t.stats().inserted, 2u);
  // Re-sorted by its new ttr: after G08 (ttr 150).
  EXPECT_EQ(t[0].sat.prn, 8);
  EXPECT_EQ(t[1].sat.prn, 7);
  EXPECT_EQ(t[1].af0_s, 1e-4);
  // Same sat and IODE but another toe is a different record.
  t.insert(make(7, 10, 14400, 250));
  EXPECT_EQ(t.size(), 3);
}

TEST(EphemerisTable, FullTableEvictsOldestToeAndCountsIt) {
  EphemerisTable<3> t;
  t.insert(make(1, 1, 7200, 10));
  t.insert(make(2, 1, 0, 20));  // oldest toe
  t.insert(make(3, 1, 3600, 30));
  t.insert(make(4, 1, 10800, 40));
  ASSERT_EQ(t.size(), 3);
  EXPECT_EQ(t.stats().evicted, 1u);
  EXPECT_EQ(t.stats().inserted, 4u);
  for (int i = 0; i < t.size(); ++i) EXPECT_NE(t[i].sat.prn, 2);
  t.insert(make(5, 1, 20000, 50));  // now G03 (toe 3600) goes
  EXPECT_EQ(t.stats().evicted, 2u);
  EXPECT_EQ(t[0].sat.prn, 1);
  EXPECT_EQ(t[1].sat.prn, 4);
  EXPECT_EQ(t[2].sat.prn, 5);
  EXPECT_EQ(t.view().size(), 3u);
}

}  // namespace
}  // namespace skyray::hal
