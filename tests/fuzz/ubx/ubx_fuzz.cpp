// Fuzz target "ubx": framer + RAWX/SFRBX/NAV-PVT decoders + ephemeris
// assemblers on arbitrary bytes with arbitrary chunking.
//  * byte 0 seeds the chunk sizes, so libFuzzer explores split points too;
//  * the rest is fed as a stream to UbxDecoder (all message decoders and the
//    RAWX -> ObsEpoch converter), then flushed;
//  * the same bytes are also handed straight to every payload decoder and, as
//    SFRBX words, to the subframe decoders, so their bounds are hit without
//    needing a valid checksum;
//  * invariant: every input byte is in a good frame, skipped, or still buffered.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <initializer_list>
#include <new>

#include "hal/ubx/bds_dnav.hpp"
#include "hal/ubx/gal_inav.hpp"
#include "hal/ubx/gps_lnav.hpp"
#include "hal/ubx/nav_pvt.hpp"
#include "hal/ubx/rxm_rawx.hpp"
#include "hal/ubx/rxm_sfrbx.hpp"
#include "hal/ubx/ubx_decoder.hpp"

namespace {

using namespace skyray;
using namespace skyray::hal;

struct AccountingSink : UbxMessageSink {
  std::uint64_t good_bytes = 0;
  void on_frame(const UbxFrame& f) override { good_bytes += f.length + kUbxOverheadBytes; }
  void on_obs_epoch(const ObsEpoch& e) override {
    if (e.n < 0 || e.n > kMaxObsPerEpoch) std::abort();
  }
};

// Large state lives in static storage, as it would on the ECU.
UbxDecoder g_decoder;
RawxMessage g_rawx;
EphemerisAssembler g_assembler;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  std::uint32_t rng = data[0] * 2654435761u + 1u;
  const std::uint8_t* p = data + 1;
  const std::size_t n = size - 1;

  AccountingSink sink;
  g_decoder.~UbxDecoder();
  new (&g_decoder) UbxDecoder(&sink);
  std::size_t pos = 0;
  while (pos < n) {
    rng = rng * 1103515245u + 12345u;
    std::size_t chunk = 1 + (rng >> 16) % 300;
    if (chunk > n - pos) chunk = n - pos;
    g_decoder.feed(p + pos, chunk);
    pos += chunk;
  }
  g_decoder.flush();
  const UbxFramerStats& st = g_decoder.framer_stats();
  if (st.bytes_skipped + sink.good_bytes != n) std::abort();

  // Payload decoders on the raw bytes.
  decode_rxm_rawx(p, n, &g_rawx);
  NavPvt pvt;
  decode_nav_pvt(p, n, &pvt);
  SfrbxMessage sf;
  g_assembler.reset();  // no state carried between inputs: crashes must replay
  if (decode_rxm_sfrbx(p, n, &sf) == Status::kOk) {
    AssemblerOutput out;
    // Feed the same message under each system so every assembler path runs.
    for (std::uint8_t gnss : {std::uint8_t{0}, std::uint8_t{2}, std::uint8_t{3}, std::uint8_t{5}}) {
      SfrbxMessage m = sf;
      m.gnss_id = gnss;
      g_assembler.add(m, &out);
    }
    if (sf.num_words >= kLnavWords) {
      const LnavSubframe s = lnav_pack_words(sf.words);
      KlobucharParams ion;
      lnav_decode_klobuchar(s, &ion);
      KeplerEphemeris e;
      lnav_decode_ephemeris(s, s, s, SatId{GnssSystem::kGps, 1}, 2100, &e);
      lnav_check_parity(sf.words);
      BdsSubframe b[kBdsD2Pages];
      for (auto& x : b) x = bds_pack_words(sf.words);
      bds_decode_d1(b, SatId{GnssSystem::kBeidou, 20}, &e);
      bds_decode_d2(b, SatId{GnssSystem::kBeidou, 2}, &e);
    }
    InavWord w[5];
    if (inav_page_to_word(sf.words, sf.num_words, &w[0]) == Status::kOk) {
      for (int k = 1; k < 5; ++k) w[k] = w[0];
      KeplerEphemeris e;
      inav_decode_ephemeris(w, SatId{GnssSystem::kGalileo, 5}, &e);
    }
  }
  return 0;
}
