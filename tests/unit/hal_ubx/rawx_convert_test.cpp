// RAWX -> ObsEpoch rules on hand-built messages (docs/protocols.md 4, item 2):
// week 0, version 0 codes, QZSS numbering, GLONASS slot 255, cpStdev limit,
// -0.5 phase sentinel, BDS GEO half cycle, lock time going down, clock reset,
// two signals in one slot, capacity.
#include <gtest/gtest.h>

#include "hal/ubx/rawx_to_obs.hpp"
#include "hal/ubx/rxm_rawx.hpp"
#include "hal/ubx/ubx_signal_map.hpp"

namespace skyray::hal {
namespace {

RawxMeas meas(std::uint8_t gnss, std::uint8_t sv, std::uint8_t sig, std::uint16_t lock_ms, std::uint8_t trk = 0x07) {
  RawxMeas m;
  m.pr_m = 2.0e7 + sv;
  m.cp_cyc = 1.0e8 + sv;
  m.dop_hz = -100.5f;
  m.gnss_id = gnss;
  m.sv_id = sv;
  m.sig_id = sig;
  m.locktime_ms = lock_ms;
  m.cno_dbhz = 40;
  m.cp_stdev = 1;
  m.trk_stat = trk;
  return m;
}

RawxMessage* message(std::uint8_t version) {
  auto* r = new RawxMessage;
  r->week = 2327;
  r->rcv_tow_s = 223793.5;
  r->version = version;
  r->rec_stat = rawx_rec::kLeapSec;
  return r;
}

const SatObs* find(const ObsEpoch& e, GnssSystem sys, int prn) {
  for (int i = 0; i < e.n; ++i)
    if (e.sats[i].sat.sys == sys && e.sats[i].sat.prn == prn) return &e.sats[i];
  return nullptr;
}

TEST(RawxConvert, SatelliteNumbering) {
  EXPECT_EQ(ubx_satellite(5, 1), (SatId{GnssSystem::kQzss, 1}));  // PRN 193
  EXPECT_FALSE(ubx_satellite(6, 255).valid());                     // GLONASS slot unknown
  EXPECT_FALSE(ubx_satellite(4, 1).valid());                       // IMES
  EXPECT_EQ(ubx_satellite(1, 120), (SatId{GnssSystem::kSbas, 120}));
}

TEST(RawxConvert, VersionZeroUsesRtklibDefaultCodes) {
  SignalCode c = ubx_signal_code(2, 5, 0);
  EXPECT_EQ(c.band, '1');
  EXPECT_EQ(c.attr, 'X');
  c = ubx_signal_code(3, 2, 0);
  EXPECT_EQ(c.band, '2');
  EXPECT_EQ(c.attr, 'I');
  c = ubx_signal_code(3, 2, 1);  // B2I with sigId honoured
  EXPECT_EQ(c.band, '7');
  EXPECT_TRUE(ubx_signal_code(0, 2, 1).empty());  // GPS sigId 2 is not defined
}

TEST(RawxConvert, ValidityRulesAndGeoHalfCycle) {
  RawxMessage* r = message(1);
  r->meas[0] = meas(0, 3, 0, 5000);
  r->meas[1] = meas(0, 4, 0, 5000, 0x05);  // no cpValid
  r->meas[2] = meas(0, 5, 0, 5000);
  r->meas[2].cp_stdev = 6;                 // above CPSTD_VALID
  r->meas[3] = meas(0, 6, 0, 5000);
  r->meas[3].cp_cyc = -0.5;                // sentinel
  r->meas[4] = meas(0, 7, 0, 5000, 0x02);  // no prValid
  r->meas[5] = meas(3, 2, 1, 5000);        // BDS GEO C02, B1I D2
  r->meas[6] = meas(3, 20, 0, 5000);       // BDS MEO C20
  r->meas[7] = meas(6, 255, 0, 5000);      // dropped
  r->meas[8] = meas(5, 2, 0, 5000);        // QZSS J02
  r->num_meas = 9;
  RawxObsConverter conv;
  ObsEpoch* e = new ObsEpoch;
  ASSERT_EQ(conv.convert(*r, e), Status::kOk);
  EXPECT_EQ(e->n, 8);
  EXPECT_NEAR(diff_s(e->time, GnssTime::from_week_tow(2327, 223793.5)), 0.0, 1e-9);
  EXPECT_EQ(find(*e, GnssSystem::kGps, 3)->sig[0].cp_cyc, 1.0e8 + 3);
  EXPECT_EQ(find(*e, GnssSystem::kGps, 4)->sig[0].cp_cyc, 0.0);
  EXPECT_EQ(find(*e, GnssSystem::kGps, 4)->sig[0].lli & 2, 0);
  EXPECT_EQ(find(*e, GnssSystem::kGps, 5)->sig[0].cp_cyc, 0.0);
  EXPECT_EQ(find(*e, GnssSystem::kGps, 6)->sig[0].cp_cyc, 0.0);
  EXPECT_EQ(find(*e, GnssSystem::kGps, 7)->sig[0].pr_m, 0.0);
  EXPECT_EQ(find(*e, GnssSystem::kGps, 7)->sig[0].lli & 2, 2);  // halfCyc clear
  EXPECT_EQ(find(*e, GnssSystem::kBeidou, 2)->sig[0].cp_cyc, 1.0e8 + 2 + 0.5);
  EXPECT_EQ(find(*e, GnssSystem::kBeidou, 20)->sig[0].cp_cyc, 1.0e8 + 20);
  ASSERT_NE(find(*e, GnssSystem::kQzss, 2), nullptr);
  EXPECT_EQ(find(*e, GnssSystem::kGps, 3)->sig[0].dop_hz, -100.5);
  EXPECT_EQ(conv.stats().unknown_satellite, 1u);
  delete e;
  delete r;
}

TEST(RawxConvert, SlipOnLockTimeDownAndClockReset) {
  RawxMessage* r = message(1);
  r->num_meas = 1;
  RawxObsConverter conv;
  ObsEpoch* e = new ObsEpoch;
  r->meas[0] = meas(0, 9, 0, 3000);
  ASSERT_EQ(conv.convert(*r, e), Status::kOk);
  r->meas[0].locktime_ms = 4000;
  ASSERT_EQ(conv.convert(*r, e), Status::kOk);
  EXPECT_EQ(e->sats[0].sig[0].lli & 1, 0);
  r->meas[0].locktime_ms = 1000;  // went down: re-acquired in between
  ASSERT_EQ(conv.convert(*r, e), Status::kOk);
  EXPECT_EQ(e->sats[0].sig[0].lli & 1, 1);
  r->meas[0].locktime_ms = 2000;
  ASSERT_EQ(conv.convert(*r, e), Status::kOk);
  EXPECT_EQ(e->sats[0].sig[0].lli & 1, 0);
  r->meas[0].trk_stat = 0x0F;  // subHalfCyc flipped
  ASSERT_EQ(conv.convert(*r, e), Status::kOk);
  EXPECT_EQ(e->sats[0].sig[0].lli & 1, 1);
  r->meas[0].locktime_ms = 3000;
  r->rec_stat = rawx_rec::kClkReset;
  ASSERT_EQ(conv.convert(*r, e), Status::kOk);
  EXPECT_EQ(e->sats[0].sig[0].lli & 1, 1);
  delete e;
  delete r;
}

TEST(RawxConvert, WeekZeroTwoSignalsOneSlotAndCapacity) {
  RawxMessage* r = message(1);
  RawxObsConverter conv;
  ObsEpoch* e = new ObsEpoch;
  r->week = 0;
  r->num_meas = 1;
  r->meas[0] = meas(0, 1, 0, 100);
  EXPECT_EQ(conv.convert(*r, e), Status::kInvalidArgument);
  EXPECT_EQ(e->n, 0);
  r->week = 2327;
  // E1B then E1C for E11: E1C has the higher RTKLIB priority and wins slot 0.
  r->meas[0] = meas(2, 11, 1, 100);
  r->meas[0].pr_m = 1.0;
  r->meas[1] = meas(2, 11, 0, 100);
  r->meas[1].pr_m = 2.0;
  r->meas[2] = meas(2, 11, 5, 100);  // E5bI -> slot 1
  r->num_meas = 3;
  ASSERT_EQ(conv.convert(*r, e), Status::kOk);
  ASSERT_EQ(e->n, 1);
  EXPECT_EQ(e->sats[0].sig[0].pr_m, 2.0);
  EXPECT_EQ(e->sats[0].sig[0].code.attr, 'C');
  EXPECT_EQ(e->sats[0].sig[1].code.band, '7');
  // More satellites than kMaxObsPerEpoch: the rest is kept and the overflow reported.
  r->num_meas = 0;
  for (int prn = 1; prn <= 63 && r->num_meas < kMaxRawxMeas; ++prn) r->meas[r->num_meas++] = meas(3, static_cast<std::uint8_t>(prn), 0, 100);
  for (int prn = 1; prn <= 32; ++prn) r->meas[r->num_meas++] = meas(0, static_cast<std::uint8_t>(prn), 0, 100);
  EXPECT_EQ(conv.convert(*r, e), Status::kCapacityExceeded);
  EXPECT_EQ(e->n, kMaxObsPerEpoch);
  EXPECT_EQ(conv.stats().dropped_capacity, static_cast<std::uint32_t>(63 + 32 - kMaxObsPerEpoch));
  delete e;
  delete r;
}

}  // namespace
}  // namespace skyray::hal
