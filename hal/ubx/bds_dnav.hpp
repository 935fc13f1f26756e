// BeiDou B1I D1 (MEO/IGSO) and D2 (GEO) navigation messages (BDS-SIS-ICD-2.0
// sections 5.2 and 5.3). A subframe is kept as the ten 30-bit words back to
// back, parity bits left in place (300 bits in a 38-byte buffer), because
// u-blox delivers each word that way in the 30 LSBs of a dwrd, info bits first
// (docs/protocols.md 1.3; field offsets agree with RTKLIB rcvraw.c).
// D1 ephemeris: subframes 1-3. D2 ephemeris: subframe 1, pages 1 and 3..10.
#pragma once
#include <cstddef>
#include <cstdint>

#include "core/common/status.hpp"
#include "core/gnss/ephemeris.hpp"

namespace skyray::hal {

constexpr std::size_t kBdsWords = 10;
constexpr std::size_t kBdsBits = 300;
constexpr std::size_t kBdsBytes = 38;
constexpr int kBdsD2Pages = 10;
constexpr std::uint32_t kBdsPreamble = 0x712;  ///< 11 bits 11100010010

struct BdsSubframe {
  std::uint8_t bits[kBdsBytes] = {};
};

/// GEO satellites use D2: PRN 1-5 and 59-63 (RTKLIB's rule; C17 is not GEO).
bool bds_is_geo(int prn);

BdsSubframe bds_pack_words(const std::uint32_t* words);
void bds_unpack_words(const BdsSubframe& sf, std::uint32_t* words);
bool bds_has_preamble(const BdsSubframe& sf);
/// FraID (1..5), 0 without preamble.
int bds_subframe_id(const BdsSubframe& sf);
/// Seconds of BDT week at the start of the subframe.
std::uint32_t bds_sow(const BdsSubframe& sf);
/// D2 subframe 1 page number (1..10).
int bds_d2_page(const BdsSubframe& sf);

/// D1: subframes 1, 2, 3 of one upload (FraIDs 1,2,3, SOW +6 s steps, toc == toe).
/// Times: toe/toc/ttr in GPST (from BDT), toes in BDT seconds, week = BDT week of toe.
Status bds_decode_d1(const BdsSubframe sf[3], SatId sat, KeplerEphemeris* eph);
/// D2: pages[k] is subframe 1 page k+1 (page 2 is unused); SOW +3 s per page.
Status bds_decode_d2(const BdsSubframe pages[kBdsD2Pages], SatId sat, KeplerEphemeris* eph);

/// Klobuchar alpha/beta broadcast in every D1 subframe 1 (BDS-SIS-ICD-2.0
/// 5.2.4.7, GPS scale factors). kMalformed if `sf1` is not subframe 1.
Status bds_decode_d1_klobuchar(const BdsSubframe& sf1, KlobucharParams* ion);
void bds_encode_d1_klobuchar(const KlobucharParams& ion, BdsSubframe* sf1);

/// Encoders at broadcast resolution; ttr gives the SOW of subframe 1 / page 1.
void bds_encode_d1(const KeplerEphemeris& eph, BdsSubframe sf[3]);
void bds_encode_d2(const KeplerEphemeris& eph, BdsSubframe pages[kBdsD2Pages]);

}  // namespace skyray::hal
