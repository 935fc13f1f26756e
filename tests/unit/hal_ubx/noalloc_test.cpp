// No heap use while decoding: tests/common/alloc_counter.hpp counts operator
// new and malloc in this binary; the test builds the decoder first,
// then feeds every fixture and a stream of encoded ephemeris subframes.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "hal/ubx/bds_dnav.hpp"
#include "hal/ubx/gal_inav.hpp"
#include "hal/ubx/gps_lnav.hpp"
#include "hal/ubx/ubx_decoder.hpp"
#include "hal/ubx/ubx_writer.hpp"
#include "hal/nmea/nmea_writer.hpp"
#include "tests/common/alloc_counter.hpp"
#include "tests/unit/hal_ubx/test_files.hpp"

namespace {
using skyray::test::g_allocations;
std::atomic<bool>& g_counting = skyray::test::g_alloc_counting;
}  // namespace

namespace skyray::hal {
namespace {

struct CountingSink : UbxMessageSink {
  int epochs = 0, eph = 0;
  void on_obs_epoch(const ObsEpoch&) override { ++epochs; }
  void on_ephemeris(const KeplerEphemeris&) override { ++eph; }
};

void add_frame(std::vector<std::uint8_t>* s, std::uint8_t gnss, std::uint8_t sv, std::uint8_t sig, const std::uint32_t* w,
               int n) {
  SfrbxMessage m;
  m.gnss_id = gnss;
  m.sv_id = sv;
  m.sig_id = sig;
  m.num_words = static_cast<std::uint8_t>(n);
  m.version = 2;
  for (int i = 0; i < n; ++i) m.words[i] = w[i];
  std::uint8_t payload[80], frame[88];
  const auto len = encode_rxm_sfrbx(m, payload, sizeof payload);
  const auto f = write_ubx_frame(2, 0x13, payload, len.value(), frame, sizeof frame);
  s->insert(s->end(), frame, frame + f.value());
}

TEST(NoAlloc, DecodingRealAndEncodedStreamsDoesNotAllocate) {
  auto stream = test::read_binary(test::rawx_fixture("pygpsdata-RXMRAWX.ubx"));
  const auto rxm = test::read_binary(test::rawx_fixture("pygpsdata-RXM.ubx"));
  ASSERT_EQ(stream.size(), 10384u);
  stream.insert(stream.end(), rxm.begin(), rxm.end());
  KeplerEphemeris e;
  e.sat = SatId{GnssSystem::kGps, 3};
  e.iode = e.iodc = 9;
  e.sqrt_a = 5153.6;
  e.week = 2050;
  e.ttr = GnssTime::from_week_tow(2050, 345600.0);
  e.toe = e.toc = add_s(e.ttr, 7200.0);
  e.toes = 352800.0;
  LnavSubframe sf[3];
  lnav_encode_ephemeris(e, &sf[0], &sf[1], &sf[2]);
  std::uint32_t w[10];
  for (const auto& s : sf) {
    lnav_unpack_words(s, w);
    add_frame(&stream, 0, 3, 0, w, 10);
  }
  e.sat = SatId{GnssSystem::kBeidou, 2};
  e.toes = 352800.0;
  BdsSubframe pages[kBdsD2Pages];
  bds_encode_d2(e, pages);
  for (const auto& p : pages) {
    bds_unpack_words(p, w);
    add_frame(&stream, 3, 2, 1, w, 10);
  }
  e.sat = SatId{GnssSystem::kGalileo, 4};
  InavWord iw[5];
  inav_encode_ephemeris(e, iw);
  for (const auto& x : iw) {
    std::uint32_t page[kInavPageWords];
    inav_word_to_page(x, page);
    add_frame(&stream, 2, 4, 1, page, kInavPageWords);
  }

  CountingSink sink;
  auto* dec = new UbxDecoder(&sink);  // init may allocate; decoding may not
  char nmea[kNmeaMaxSentence + 1];
  g_allocations = 0;
  g_counting = true;
  for (std::size_t i = 0; i < stream.size(); i += 7) dec->feed(stream.data() + i, std::min<std::size_t>(7, stream.size() - i));
  GgaFields g;
  g.lat_deg = 22.3;
  const bool nmea_ok = write_gga(g, NmeaFormat{}, nmea, sizeof nmea).ok();
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_TRUE(nmea_ok);
  EXPECT_EQ(sink.epochs, 14);
  EXPECT_EQ(sink.eph, 3);
  // The hook itself works: a vector allocation is seen.
  g_counting = true;
  std::vector<int>* v = new std::vector<int>(10);
  g_counting = false;
  EXPECT_GE(g_allocations.load(), 1);
  delete v;
#if defined(SKYRAY_COUNTS_MALLOC)
  // And so is a plain malloc.
  const long before = g_allocations.load();
  g_counting = true;
  void* volatile raw = std::malloc(16);  // volatile: an unused malloc/free pair may be elided
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), before + 1);
  std::free(raw);
#endif
  delete dec;
}

}  // namespace
}  // namespace skyray::hal
