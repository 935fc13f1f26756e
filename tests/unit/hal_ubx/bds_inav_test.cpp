// BeiDou D1/D2 and Galileo I/NAV framing rules on hand-built words.
#include <gtest/gtest.h>

#include "hal/ubx/bds_dnav.hpp"
#include "hal/ubx/ephemeris_assembler.hpp"
#include "hal/ubx/gal_inav.hpp"

namespace skyray::hal {
namespace {

TEST(Bds, GeoMeoSplitByPrn) {
  for (int prn : {1, 2, 5, 59, 60, 63}) EXPECT_TRUE(bds_is_geo(prn)) << prn;
  for (int prn : {6, 13, 17, 30, 58}) EXPECT_FALSE(bds_is_geo(prn)) << prn;
}

TEST(Bds, HeaderFieldsFromHandBuiltWords) {
  // SOW 0x12345 = 74565 s: 8 MSBs in word 1 bits 18-25, 12 LSBs in word 2 bits 0-11
  // (BDS-SIS-ICD-2.0 Figure 5-4); FraID 2; dwrd holds the word in bits 29..0.
  std::uint32_t w[10] = {};
  w[0] = (0x712u << 19) | (2u << 12) | (0x12u << 4);
  w[1] = 0x345u << 18;
  const BdsSubframe sf = bds_pack_words(w);
  EXPECT_TRUE(bds_has_preamble(sf));
  EXPECT_EQ(bds_subframe_id(sf), 2);
  EXPECT_EQ(bds_sow(sf), 74565u);
  std::uint32_t back[10];
  bds_unpack_words(sf, back);
  EXPECT_EQ(back[0], w[0]);
  EXPECT_EQ(back[1], w[1]);
}

KeplerEphemeris bds_sample(int prn) {
  KeplerEphemeris e;
  e.sat = SatId{GnssSystem::kBeidou, static_cast<std::uint8_t>(prn)};
  e.week = 694;
  e.toes = 601200.0;
  e.ttr = bdt_to_gpst(GnssTime::from_week_tow(694 + kBdtWeekOffset, 601200.0));
  e.toe = e.ttr;
  e.toc = e.ttr;
  e.sqrt_a = 6493.3;
  e.e = 2e-4;
  e.iode = 1;
  return e;
}

TEST(Bds, D1SubframesFromDifferentFramesAreRejected) {
  BdsSubframe a[3], b[3];
  bds_encode_d1(bds_sample(13), a);
  KeplerEphemeris later = bds_sample(13);
  later.ttr = add_s(later.ttr, 30.0);
  bds_encode_d1(later, b);
  KeplerEphemeris out;
  EXPECT_EQ(bds_decode_d1(a, later.sat, &out), Status::kOk);
  EXPECT_EQ(out.week, 694);
  EXPECT_EQ(out.toes, 601200.0);
  // toe in GPST is BDT + 14 s.
  EXPECT_NEAR(diff_s(out.toe, GnssTime::from_week_tow(694 + 1356, 601214.0)), 0.0, 1e-9);
  BdsSubframe mixed[3] = {a[0], b[1], a[2]};
  EXPECT_EQ(bds_decode_d1(mixed, later.sat, &out), Status::kInvalidArgument);
}

TEST(Bds, D2NeedsAllPagesInOrder) {
  BdsSubframe p[kBdsD2Pages];
  bds_encode_d2(bds_sample(3), p);
  KeplerEphemeris out;
  EXPECT_EQ(bds_decode_d2(p, SatId{GnssSystem::kBeidou, 3}, &out), Status::kOk);
  std::swap(p[4], p[5]);
  EXPECT_EQ(bds_decode_d2(p, SatId{GnssSystem::kBeidou, 3}, &out), Status::kMalformed);
}

TEST(Crc24q, CatalogueCheckValue) {
  // CRC-24/LTE-A = CRC-24Q (poly 0x864CFB, init 0, no reflection): check("123456789") = 0xCDE703.
  const std::uint8_t msg[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(crc24q_bits(msg, 72), 0xCDE703u);
}

TEST(Inav, PageChecksAlertAndParts) {
  InavWord w;
  w.bits[0] = 0x04;  // word type 1
  w.bits[5] = 0xA5;
  std::uint32_t page[kInavPageWords];
  inav_word_to_page(w, page);
  InavWord back;
  ASSERT_EQ(inav_page_to_word(page, kInavPageWords, &back), Status::kOk);
  EXPECT_EQ(back.type(), 1);
  for (std::size_t i = 0; i < kInavWordBytes; ++i) EXPECT_EQ(back.bits[i], w.bits[i]);
  // One flipped data bit fails CRC-24Q.
  std::uint32_t bad[kInavPageWords];
  std::copy(page, page + kInavPageWords, bad);
  bad[2] ^= 0x00010000u;
  EXPECT_EQ(inav_page_to_word(bad, kInavPageWords, &back), Status::kBadChecksum);
  // Even/odd parts swapped.
  std::copy(page, page + kInavPageWords, bad);
  bad[0] |= 0x80000000u;
  EXPECT_EQ(inav_page_to_word(bad, kInavPageWords, &back), Status::kMalformed);
  // Too few words (E5b-style 8-word messages are shorter on some receivers).
  EXPECT_EQ(inav_page_to_word(page, 4, &back), Status::kMalformed);
}

TEST(Inav, AlertPageIsDropped) {
  InavWord w;
  w.bits[0] = 0x08;
  std::uint32_t page[kInavPageWords];
  inav_word_to_page(w, page);
  // Set the page-type bit of the even part and recompute the CRC as a receiver would send it.
  std::uint8_t bytes[32];
  for (int i = 0; i < 8; ++i)
    for (int b = 0; b < 4; ++b) bytes[4 * i + b] = static_cast<std::uint8_t>(page[i] >> (24 - 8 * b));
  bytes[0] |= 0x40;
  std::uint8_t crc_in[25] = {};
  for (int i = 0; i < 114; ++i) {
    const int bit = (bytes[i / 8] >> (7 - i % 8)) & 1;
    crc_in[(4 + i) / 8] = static_cast<std::uint8_t>(crc_in[(4 + i) / 8] | (bit << (7 - (4 + i) % 8)));
  }
  for (int i = 0; i < 82; ++i) {
    const int bit = (bytes[16 + i / 8] >> (7 - i % 8)) & 1;
    crc_in[(118 + i) / 8] = static_cast<std::uint8_t>(crc_in[(118 + i) / 8] | (bit << (7 - (118 + i) % 8)));
  }
  const std::uint32_t crc = crc24q_bits(crc_in, 200);
  page[0] |= 0x40000000u;
  // CRC sits at odd-part bits 82..105 = page bits 210..233: words 6 (bits 18..31) and 7 (bits 0..9).
  page[6] = (page[6] & ~0x3FFFu) | (crc >> 10);
  page[7] = (page[7] & ~0xFFC00000u) | ((crc & 0x3FFu) << 22);
  InavWord back;
  EXPECT_EQ(inav_page_to_word(page, kInavPageWords, &back), Status::kUnsupported);
}

TEST(Inav, IodnavMismatchIsNotAnEphemeris) {
  KeplerEphemeris e;
  e.sat = SatId{GnssSystem::kGalileo, 11};
  e.iode = 40;
  e.sqrt_a = 5440.6;
  e.ttr = GnssTime::from_week_tow(2108, 201000.0);
  e.toes = 201000.0;
  e.toe = e.ttr;
  e.toc = e.ttr;
  InavWord w[5];
  inav_encode_ephemeris(e, w);
  KeplerEphemeris out;
  ASSERT_EQ(inav_decode_ephemeris(w, e.sat, &out), Status::kOk);
  EXPECT_EQ(out.week, 2108);
  EXPECT_EQ(out.iode, 40);
  KeplerEphemeris f = e;
  f.iode = 41;
  InavWord v[5];
  inav_encode_ephemeris(f, v);
  InavWord mixed[5] = {w[0], w[1], v[2], w[3], w[4]};
  EXPECT_EQ(inav_decode_ephemeris(mixed, e.sat, &out), Status::kInvalidArgument);
  // Word 4 carries the SVID: a page filed under the wrong satellite is rejected.
  EXPECT_EQ(inav_decode_ephemeris(w, SatId{GnssSystem::kGalileo, 12}, &out), Status::kInvalidArgument);
}

}  // namespace
}  // namespace skyray::hal
