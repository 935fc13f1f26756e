// The one RXM-SFRBX frame in pygpsdata-RXM.ubx (pyubx2, BSD-3): GPS SV 5,
// L1 C/A, 10 words, version 2. It is subframe 4 with data ID 1 and page SV ID
// 30 (an almanac page), sent at HOW TOW 231 234 s, which is the gpsTOW of the
// RXM-MEASX frame at the start of the same file. Several words have bits
// 31..30 set: they carry D29*/D30* of the previous word (with them all ten
// words pass the IS-GPS-200 parity check), and the data decode ignores them.
#include <gtest/gtest.h>

#include <vector>

#include "hal/common/byte_reader.hpp"
#include "hal/ubx/gps_lnav.hpp"
#include "hal/ubx/rxm_sfrbx.hpp"
#include "hal/ubx/ubx_decoder.hpp"
#include "tests/unit/hal_ubx/test_files.hpp"

namespace skyray::hal {
namespace {

struct FrameSink : UbxMessageSink {
  std::vector<std::pair<int, int>> ids;
  std::vector<std::uint8_t> measx;
  std::vector<SfrbxMessage> sfrbx;
  void on_frame(const UbxFrame& f) override {
    ids.emplace_back(f.msg_class, f.msg_id);
    if (f.msg_class == 0x02 && f.msg_id == 0x14) measx.assign(f.payload, f.payload + f.length);
  }
  void on_sfrbx(const SfrbxMessage& m) override { sfrbx.push_back(m); }
};

TEST(SfrbxRealData, FramesAndGpsSubframe4Page) {
  const auto bytes = test::read_binary(test::rawx_fixture("pygpsdata-RXM.ubx"));
  ASSERT_EQ(bytes.size(), 1525u);
  FrameSink sink;
  auto* dec = new UbxDecoder(&sink);
  dec->feed(bytes.data(), bytes.size());
  // PROVENANCE.md: RXM-MEASX, 02-20, 02-61, RXM-SFRBX, 02-36, all with good checksums.
  const std::vector<std::pair<int, int>> want = {{2, 0x14}, {2, 0x20}, {2, 0x61}, {2, 0x13}, {2, 0x36}};
  EXPECT_EQ(sink.ids, want);
  EXPECT_EQ(dec->framer_stats().bad_checksum, 0u);
  EXPECT_EQ(dec->framer_stats().bytes_skipped, 0u);
  ASSERT_EQ(sink.sfrbx.size(), 1u);
  const SfrbxMessage& m = sink.sfrbx[0];
  EXPECT_EQ(m.gnss_id, 0);
  EXPECT_EQ(m.sv_id, 5);
  EXPECT_EQ(m.num_words, 10);
  EXPECT_EQ(m.version, 2);
  EXPECT_EQ(m.words[0], 0x22C0502Eu);  // TLM: preamble 0x8B in bits 29..22

  int padded = 0;
  for (int i = 0; i < 10; ++i) padded += (m.words[i] >> 30) != 0;
  EXPECT_EQ(padded, 4);

  const LnavSubframe sf = lnav_pack_words(m.words);
  EXPECT_TRUE(lnav_has_preamble(sf));
  EXPECT_EQ(lnav_subframe_id(sf), 4);
  EXPECT_EQ(lnav_how_tow_s(sf), 231234.0);
  // All ten words pass IS-GPS-200 Table 20-XIV with D29*/D30* from bits 31..30.
  EXPECT_TRUE(lnav_check_parity(m.words));
  // Not page 18, so no Klobuchar; the assembler takes it as a valid subframe.
  KlobucharParams ion;
  EXPECT_EQ(lnav_decode_klobuchar(sf, &ion), Status::kNotFound);
  EXPECT_EQ(dec->assembler_stats().subframes, 1u);
  EXPECT_EQ(dec->assembler_stats().bad_frames, 0u);

  // Independent time: RXM-MEASX gpsTOW (U4 ms at offset 4).
  ASSERT_GE(sink.measx.size(), 8u);
  ByteReader r(sink.measx.data(), sink.measx.size(), Endian::kLittle);
  r.skip(4);
  EXPECT_EQ(r.u32(), 231234000u);
  delete dec;
}

TEST(SfrbxRealData, FlippedDataBitFailsParity) {
  const auto bytes = test::read_binary(test::rawx_fixture("pygpsdata-RXM.ubx"));
  SfrbxMessage m;
  ASSERT_EQ(decode_rxm_sfrbx(bytes.data() + 1436 + 6, 48, &m), Status::kOk);
  ASSERT_TRUE(lnav_check_parity(m.words));
  for (int w = 0; w < 10; ++w) {
    for (int b = 0; b < 30; ++b) {
      SfrbxMessage f = m;
      f.words[w] ^= 1u << b;
      EXPECT_FALSE(lnav_check_parity(f.words)) << w << " " << b;
    }
  }
}

}  // namespace
}  // namespace skyray::hal
