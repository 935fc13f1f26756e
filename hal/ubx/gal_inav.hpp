// Galileo I/NAV on E1-B (Galileo OS SIS ICD issue 2.0, sections 4.3.2 and
// 4.3.5). u-blox SFRBX delivers one nominal page as 8 dwrds (9 on some
// firmware; the 9th is ignored) = 256 bits: the even part in bits 0..119 and
// the odd part from bit 128 (docs/protocols.md 1.3). The 128-bit word is the
// 112 data bits of the even part plus the first 16 data bits of the odd part.
// CRC-24Q covers 4 zero bits + even bits 0..113 + odd bits 0..81.
#pragma once
#include <cstddef>
#include <cstdint>

#include "core/common/status.hpp"
#include "core/gnss/ephemeris.hpp"

namespace skyray::hal {

constexpr std::size_t kInavPageWords = 8;
constexpr std::size_t kInavWordBytes = 16;  ///< one 128-bit I/NAV word
constexpr int kInavMaxWordType = 6;

struct InavWord {
  std::uint8_t bits[kInavWordBytes] = {};
  int type() const;
};

/// CRC-24Q (Galileo OS SIS ICD 4.3.2.3 / RTCM 10403 polynomial 0x1864CFB) over `bits_len` bits.
std::uint32_t crc24q_bits(const std::uint8_t* data, std::size_t bits_len);

/// Extract the 128-bit word from a page. kBadChecksum on CRC failure,
/// kUnsupported for an alert page, kMalformed for wrong even/odd order.
Status inav_page_to_word(const std::uint32_t* page_words, std::size_t num_words, InavWord* out);
/// Build a nominal page (even + odd part, tail/pad zero, CRC filled) from a word.
void inav_word_to_page(const InavWord& word, std::uint32_t page_words[kInavPageWords]);

/// Ephemeris from word types 1..5 (words[k-1] is type k), all with one IODnav.
/// Times: GST week/TOW from word 5 give ttr; toe/toc in GPST (GST = GPST),
/// week = GST week + 1024 (a GPS week); code = I/NAV E1-B (bit 0) with E5b/E1
/// clock (bit 9); svh = E5b HS<<7 | E5b DVS<<6 | E1-B HS<<1 | E1-B DVS (RINEX 3).
Status inav_decode_ephemeris(const InavWord words[5], SatId sat, KeplerEphemeris* eph);
/// Encode word types 1..5 at broadcast resolution; ttr gives WN/TOW of word 5.
void inav_encode_ephemeris(const KeplerEphemeris& eph, InavWord words[5]);

}  // namespace skyray::hal
