// GPS / QZSS L1 C/A LNAV subframes (IS-GPS-200 20.3.2-20.3.3; QZSS IS-QZSS
// uses the same layout). A subframe is kept "packed": the 24 data bits of
// each of the 10 words, parity dropped, 240 bits MSB first (RTKLIB's layout,
// docs/protocols.md 1.3 table). u-blox SFRBX delivers each 30-bit word in
// bits 29..0 of a dwrd with parity checked and D30* inversion undone, so
// data24 = (dwrd >> 6) & 0xFFFFFF.
#pragma once
#include <cstddef>
#include <cstdint>

#include "core/common/status.hpp"
#include "core/gnss/ephemeris.hpp"

namespace skyray::hal {

constexpr std::size_t kLnavWords = 10;
constexpr std::size_t kLnavBits = 240;
constexpr std::size_t kLnavBytes = 30;
constexpr std::uint8_t kLnavPreamble = 0x8B;

struct LnavSubframe {
  std::uint8_t bits[kLnavBytes] = {};
};

/// Pack ten SFRBX dwrds (30 LSBs each; bits 31..30 are padding and ignored).
LnavSubframe lnav_pack_words(const std::uint32_t* words);
/// Inverse, with the six parity bits of each word set per IS-GPS-200 Table 20-XIV
/// and D29*/D30* of the previous word in bits 31..30, as u-blox delivers them
/// (word 1 follows a word 10, whose D29/D30 are 0 by the ICD's t bits).
void lnav_unpack_words(const LnavSubframe& sf, std::uint32_t* words);

bool lnav_has_preamble(const LnavSubframe& sf);
/// Subframe ID from the HOW (1..5), 0 if the preamble is missing.
int lnav_subframe_id(const LnavSubframe& sf);
/// HOW TOW count x 6 [s]: GPS time of the start of the *next* subframe.
double lnav_how_tow_s(const LnavSubframe& sf);

/// Ephemeris from subframes 1, 2, 3 of one upload. Checks subframe ids, and
/// IODE(SF2) == IODE(SF3) == 8 LSBs of IODC (RTKLIB decode_frame_eph).
/// `reference_week` resolves the 10-bit WN (e.g. the RAWX week). Times:
/// ttr = SF1 HOW time (RTKLIB convention), toe/toc in GPST, `week` is the
/// week of toe (RINEX "GPS week to go with TOE"), fit_h 4 or 6 h from the fit flag.
Status lnav_decode_ephemeris(const LnavSubframe& sf1, const LnavSubframe& sf2, const LnavSubframe& sf3,
                             SatId sat, int reference_week, KeplerEphemeris* eph);
/// Klobuchar alpha/beta from subframe 4 page 18 (SV ID 56, IS-GPS-200 20.3.3.5.1.7).
/// kNotFound for any other page.
Status lnav_decode_klobuchar(const LnavSubframe& sf4, KlobucharParams* ion);

/// Broadcast-resolution encoders (tests, simulators). TLM/HOW are filled
/// with the preamble, the subframe id and a TOW count from ttr.
void lnav_encode_ephemeris(const KeplerEphemeris& eph, LnavSubframe* sf1, LnavSubframe* sf2, LnavSubframe* sf3);
void lnav_encode_klobuchar(const KlobucharParams& ion, double how_tow_s, LnavSubframe* sf4);

}  // namespace skyray::hal

namespace skyray::hal {
/// Six parity bits D25..D30 of a word from its 24 data bits and D29*/D30* of the
/// previous word (IS-GPS-200 Table 20-XIV), source data (no D30* complement).
std::uint32_t lnav_parity(std::uint32_t data24, std::uint32_t prev_d29, std::uint32_t prev_d30);
/// True if all ten dwrds pass the parity check, taking D29*/D30* from bits 31..30.
bool lnav_check_parity(const std::uint32_t* words);
}  // namespace skyray::hal
