// EphemerisAssembler bookkeeping: QZSS through the LNAV path, repeats of one
// upload reported once, CNAV/E5b signals ignored, old SFRBX versions accepted,
// broken frames counted.
#include <gtest/gtest.h>

#include "hal/ubx/ephemeris_assembler.hpp"

namespace skyray::hal {
namespace {

KeplerEphemeris lnav_sample(GnssSystem sys, int prn) {
  KeplerEphemeris e;
  e.sat = SatId{sys, static_cast<std::uint8_t>(prn)};
  e.iode = 21;
  e.iodc = 21;
  e.week = 2100;
  e.ttr = GnssTime::from_week_tow(2100, 86400.0);
  e.toes = 93600.0;
  e.toe = GnssTime::from_week_tow(2100, e.toes);
  e.toc = e.toe;
  e.sqrt_a = 6493.0;
  e.e = 0.075;
  return e;
}

int feed_lnav(EphemerisAssembler* a, const KeplerEphemeris& e, std::uint8_t gnss, std::uint8_t version,
              std::uint8_t sig, AssemblerOutput* last) {
  LnavSubframe sf[3];
  lnav_encode_ephemeris(e, &sf[0], &sf[1], &sf[2]);
  int reported = 0;
  for (const auto& s : sf) {
    SfrbxMessage m;
    m.gnss_id = gnss;
    m.sv_id = e.sat.prn;
    m.version = version;
    m.sig_id = sig;
    m.num_words = 10;
    lnav_unpack_words(s, m.words);
    a->add(m, last);
    reported += last->has_ephemeris;
  }
  return reported;
}

TEST(Assembler, QzssUsesLnavAndRepeatsAreReportedOnce) {
  auto* a = new EphemerisAssembler(2100);
  AssemblerOutput out;
  const KeplerEphemeris q = lnav_sample(GnssSystem::kQzss, 3);  // J03 = PRN 195
  EXPECT_EQ(feed_lnav(a, q, 5, 2, 0, &out), 1);
  EXPECT_EQ(out.eph.sat, q.sat);
  EXPECT_EQ(out.eph.week, 2100);
  EXPECT_EQ(feed_lnav(a, q, 5, 2, 0, &out), 0);  // same upload again
  KeplerEphemeris next = q;
  next.iode = next.iodc = 22;
  EXPECT_EQ(feed_lnav(a, next, 5, 2, 0, &out), 1);
  EXPECT_EQ(a->stats().ephemerides, 2u);
  delete a;
}

TEST(Assembler, SignalFilterAndVersions) {
  auto* a = new EphemerisAssembler(2100);
  AssemblerOutput out;
  const KeplerEphemeris g = lnav_sample(GnssSystem::kGps, 8);
  EXPECT_EQ(feed_lnav(a, g, 0, 2, 4, &out), 0);  // sigId 4 = L2 CM (CNAV): not LNAV
  EXPECT_EQ(a->stats().ignored, 3u);
  EXPECT_EQ(feed_lnav(a, g, 0, 1, 4, &out), 1);  // version 1: byte 2 is reserved, not a sigId
  SfrbxMessage glo;
  glo.gnss_id = 6;
  glo.sv_id = 4;
  glo.num_words = 4;
  EXPECT_EQ(a->add(glo, &out), Status::kUnsupported);
  SfrbxMessage junk;
  junk.gnss_id = 0;
  junk.sv_id = 9;
  junk.num_words = 10;  // all zero: no preamble
  EXPECT_EQ(a->add(junk, &out), Status::kMalformed);
  EXPECT_EQ(a->stats().bad_frames, 1u);
  SfrbxMessage e5b;
  e5b.gnss_id = 2;
  e5b.sv_id = 9;
  e5b.version = 2;
  e5b.sig_id = 5;  // E5b I: page layout differs, not decoded here
  e5b.num_words = 8;
  EXPECT_EQ(a->add(e5b, &out), Status::kUnsupported);
  delete a;
}

}  // namespace
}  // namespace skyray::hal
