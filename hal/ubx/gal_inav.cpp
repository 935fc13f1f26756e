#include "hal/ubx/gal_inav.hpp"

#include <cmath>

#include "hal/ubx/nav_bits.hpp"

namespace skyray::hal {
namespace {

constexpr double kSemicircle = 3.1415926535898;  // Galileo OS SIS ICD 5.1.1 pi
constexpr std::size_t kWordBits = 128;
constexpr std::size_t kPageBits = 32 * kInavPageWords;
constexpr int kCodeInavE1b = 1 << 0;
constexpr int kCodeClockE5bE1 = 1 << 9;

double p2(int e) { return std::ldexp(1.0, e); }

// Word layouts, Galileo OS SIS ICD Tables 40-43 (word types 1-5).
constexpr BitField kType = bits_u(0, 6);
constexpr BitField kIod = bits_u(6, 10);
namespace w1 {
constexpr BitField kToe = bits_u(16, 14);
constexpr BitField kM0 = bits_s(30, 32);
constexpr BitField kEcc = bits_u(62, 32);
constexpr BitField kSqrtA = bits_u(94, 32);
}  // namespace w1
namespace w2 {
constexpr BitField kOmega0 = bits_s(16, 32);
constexpr BitField kI0 = bits_s(48, 32);
constexpr BitField kOmega = bits_s(80, 32);
constexpr BitField kIdot = bits_s(112, 14);
}  // namespace w2
namespace w3 {
constexpr BitField kOmegaDot = bits_s(16, 24);
constexpr BitField kDeltaN = bits_s(40, 16);
constexpr BitField kCuc = bits_s(56, 16);
constexpr BitField kCus = bits_s(72, 16);
constexpr BitField kCrc = bits_s(88, 16);
constexpr BitField kCrs = bits_s(104, 16);
constexpr BitField kSisa = bits_u(120, 8);
}  // namespace w3
namespace w4 {
constexpr BitField kSvId = bits_u(16, 6);
constexpr BitField kCic = bits_s(22, 16);
constexpr BitField kCis = bits_s(38, 16);
constexpr BitField kToc = bits_u(54, 14);
constexpr BitField kAf0 = bits_s(68, 31);
constexpr BitField kAf1 = bits_s(99, 21);
constexpr BitField kAf2 = bits_s(120, 6);
}  // namespace w4
namespace w5 {
constexpr BitField kBgdE5a = bits_s(47, 10);
constexpr BitField kBgdE5b = bits_s(57, 10);
constexpr BitField kE5bHs = bits_u(67, 2);
constexpr BitField kE1bHs = bits_u(69, 2);
constexpr BitField kE5bDvs = bits_u(71, 1);
constexpr BitField kE1bDvs = bits_u(72, 1);
constexpr BitField kWeek = bits_u(73, 12);
constexpr BitField kTow = bits_u(85, 20);
}  // namespace w5

std::int64_t get(const InavWord& w, const BitField& f) { return get_field(w.bits, kWordBits, f); }
double getd(const InavWord& w, const BitField& f, double s) { return get_scaled(w.bits, kWordBits, f, s); }
void put(InavWord* w, const BitField& f, std::int64_t raw) { set_field(w->bits, kWordBits, f, raw); }
void putd(InavWord* w, const BitField& f, double v, double s) { set_scaled(w->bits, kWordBits, f, v, s); }

void page_bytes(const std::uint32_t* words, std::uint8_t out[32]) {
  for (std::size_t i = 0; i < kInavPageWords; ++i)
    for (std::size_t b = 0; b < 4; ++b) out[4 * i + b] = static_cast<std::uint8_t>((words[i] >> (24 - 8 * b)) & 0xFFu);
}

std::uint32_t page_crc(const std::uint8_t page[32]) {
  std::uint8_t crc_in[25] = {};
  // 4 zero bits, even part bits 0..113, odd part bits 0..81 = 200 bits.
  for (std::size_t i = 0; i < 114; ++i) set_bits(crc_in, 200, 4 + i, 1, get_bits(page, kPageBits, i, 1));
  for (std::size_t i = 0; i < 82; ++i) set_bits(crc_in, 200, 118 + i, 1, get_bits(page, kPageBits, 128 + i, 1));
  return crc24q_bits(crc_in, 200);
}

}  // namespace

int InavWord::type() const { return static_cast<int>(get(*this, kType)); }

std::uint32_t crc24q_bits(const std::uint8_t* data, std::size_t bits_len) {
  std::uint32_t crc = 0;
  for (std::size_t i = 0; i < bits_len; ++i) {
    const std::uint32_t in = (data[i >> 3] >> (7u - (i & 7u))) & 1u;
    const std::uint32_t top = (crc >> 23) & 1u;
    crc = (crc << 1) & 0xFFFFFFu;
    if (top ^ in) crc ^= 0x864CFBu;
  }
  return crc;
}

Status inav_page_to_word(const std::uint32_t* page_words, std::size_t num_words, InavWord* out) {
  if (page_words == nullptr || out == nullptr) return Status::kInvalidArgument;
  if (num_words < kInavPageWords) return Status::kMalformed;  // 8-word messages without E1-B layout
  std::uint8_t page[32];
  page_bytes(page_words, page);
  const std::uint32_t even_odd1 = get_bits(page, kPageBits, 0, 1), alert1 = get_bits(page, kPageBits, 1, 1);
  const std::uint32_t even_odd2 = get_bits(page, kPageBits, 128, 1), alert2 = get_bits(page, kPageBits, 129, 1);
  if (even_odd1 != 0 || even_odd2 != 1) return Status::kMalformed;
  if (page_crc(page) != get_bits(page, kPageBits, 128 + 82, 24)) return Status::kBadChecksum;
  if (alert1 != 0 || alert2 != 0) return Status::kUnsupported;  // alert pages carry no word
  *out = InavWord{};
  for (std::size_t i = 0; i < 112; ++i) set_bits(out->bits, kWordBits, i, 1, get_bits(page, kPageBits, 2 + i, 1));
  for (std::size_t i = 0; i < 16; ++i) set_bits(out->bits, kWordBits, 112 + i, 1, get_bits(page, kPageBits, 130 + i, 1));
  return Status::kOk;
}

void inav_word_to_page(const InavWord& word, std::uint32_t page_words[kInavPageWords]) {
  std::uint8_t page[32] = {};
  set_bits(page, kPageBits, 128, 1, 1);  // odd part
  for (std::size_t i = 0; i < 112; ++i) set_bits(page, kPageBits, 2 + i, 1, get_bits(word.bits, kWordBits, i, 1));
  for (std::size_t i = 0; i < 16; ++i) set_bits(page, kPageBits, 130 + i, 1, get_bits(word.bits, kWordBits, 112 + i, 1));
  set_bits(page, kPageBits, 128 + 82, 24, page_crc(page));
  for (std::size_t i = 0; i < kInavPageWords; ++i) page_words[i] = get_bits(page, kPageBits, 32 * i, 32);
}

Status inav_decode_ephemeris(const InavWord words[5], SatId sat, KeplerEphemeris* eph) {
  if (eph == nullptr) return Status::kInvalidArgument;
  for (int k = 0; k < 5; ++k)
    if (words[k].type() != k + 1) return Status::kMalformed;
  const auto iod = get(words[0], kIod);
  // Word 5 has no IODnav; words 1-4 must belong to one batch (ICD 4.3.5.1).
  for (int k = 1; k < 4; ++k)
    if (get(words[k], kIod) != iod) return Status::kInvalidArgument;
  if (get(words[3], w4::kSvId) != sat.prn) return Status::kInvalidArgument;
  KeplerEphemeris e;
  e.sat = sat;
  e.iode = e.iodc = static_cast<int>(iod);
  e.toes = getd(words[0], w1::kToe, 60.0);
  e.m0_rad = getd(words[0], w1::kM0, p2(-31)) * kSemicircle;
  e.e = getd(words[0], w1::kEcc, p2(-33));
  e.sqrt_a = getd(words[0], w1::kSqrtA, p2(-19));
  e.a_m = e.sqrt_a * e.sqrt_a;
  e.omega0_rad = getd(words[1], w2::kOmega0, p2(-31)) * kSemicircle;
  e.i0_rad = getd(words[1], w2::kI0, p2(-31)) * kSemicircle;
  e.omega_rad = getd(words[1], w2::kOmega, p2(-31)) * kSemicircle;
  e.idot_radps = getd(words[1], w2::kIdot, p2(-43)) * kSemicircle;
  e.omega_dot_radps = getd(words[2], w3::kOmegaDot, p2(-43)) * kSemicircle;
  e.delta_n_radps = getd(words[2], w3::kDeltaN, p2(-43)) * kSemicircle;
  e.cuc_rad = getd(words[2], w3::kCuc, p2(-29));
  e.cus_rad = getd(words[2], w3::kCus, p2(-29));
  e.crc_m = getd(words[2], w3::kCrc, p2(-5));
  e.crs_m = getd(words[2], w3::kCrs, p2(-5));
  e.sva = static_cast<int>(get(words[2], w3::kSisa));
  e.cic_rad = getd(words[3], w4::kCic, p2(-29));
  e.cis_rad = getd(words[3], w4::kCis, p2(-29));
  const double toc_s = getd(words[3], w4::kToc, 60.0);
  e.af0_s = getd(words[3], w4::kAf0, p2(-34));
  e.af1_sps = getd(words[3], w4::kAf1, p2(-46));
  e.af2_sps2 = getd(words[3], w4::kAf2, p2(-59));
  e.tgd_s[0] = getd(words[4], w5::kBgdE5a, p2(-32));
  e.tgd_s[1] = getd(words[4], w5::kBgdE5b, p2(-32));
  e.svh = static_cast<int>((get(words[4], w5::kE5bHs) << 7) | (get(words[4], w5::kE5bDvs) << 6) |
                           (get(words[4], w5::kE1bHs) << 1) | get(words[4], w5::kE1bDvs));
  e.code = kCodeInavE1b | kCodeClockE5bE1;
  const int gps_week = static_cast<int>(get(words[4], w5::kWeek)) + kGstWeekOffset;
  e.ttr = GnssTime::from_week_tow(gps_week, static_cast<double>(get(words[4], w5::kTow)));
  e.toe = nearest_week(GnssTime::from_week_tow(gps_week, e.toes), e.ttr);
  double tow = 0.0;
  e.toe.to_week_tow(&e.week, &tow);
  e.toc = nearest_week(GnssTime::from_week_tow(e.week, toc_s), e.toe);
  *eph = e;
  return Status::kOk;
}

void inav_encode_ephemeris(const KeplerEphemeris& e, InavWord w[5]) {
  for (int k = 0; k < 5; ++k) {
    w[k] = InavWord{};
    put(&w[k], kType, k + 1);
    if (k < 4) put(&w[k], kIod, e.iode & 1023);
  }
  putd(&w[0], w1::kToe, e.toes, 60.0);
  putd(&w[0], w1::kM0, e.m0_rad / kSemicircle, p2(-31));
  putd(&w[0], w1::kEcc, e.e, p2(-33));
  putd(&w[0], w1::kSqrtA, e.sqrt_a, p2(-19));
  putd(&w[1], w2::kOmega0, e.omega0_rad / kSemicircle, p2(-31));
  putd(&w[1], w2::kI0, e.i0_rad / kSemicircle, p2(-31));
  putd(&w[1], w2::kOmega, e.omega_rad / kSemicircle, p2(-31));
  putd(&w[1], w2::kIdot, e.idot_radps / kSemicircle, p2(-43));
  putd(&w[2], w3::kOmegaDot, e.omega_dot_radps / kSemicircle, p2(-43));
  putd(&w[2], w3::kDeltaN, e.delta_n_radps / kSemicircle, p2(-43));
  putd(&w[2], w3::kCuc, e.cuc_rad, p2(-29));
  putd(&w[2], w3::kCus, e.cus_rad, p2(-29));
  putd(&w[2], w3::kCrc, e.crc_m, p2(-5));
  putd(&w[2], w3::kCrs, e.crs_m, p2(-5));
  put(&w[2], w3::kSisa, e.sva & 255);
  put(&w[3], w4::kSvId, e.sat.prn & 63);
  putd(&w[3], w4::kCic, e.cic_rad, p2(-29));
  putd(&w[3], w4::kCis, e.cis_rad, p2(-29));
  putd(&w[3], w4::kToc, e.toc.tow_s(), 60.0);
  putd(&w[3], w4::kAf0, e.af0_s, p2(-34));
  putd(&w[3], w4::kAf1, e.af1_sps, p2(-46));
  putd(&w[3], w4::kAf2, e.af2_sps2, p2(-59));
  putd(&w[4], w5::kBgdE5a, e.tgd_s[0], p2(-32));
  putd(&w[4], w5::kBgdE5b, e.tgd_s[1], p2(-32));
  put(&w[4], w5::kE5bHs, (e.svh >> 7) & 3);
  put(&w[4], w5::kE5bDvs, (e.svh >> 6) & 1);
  put(&w[4], w5::kE1bHs, (e.svh >> 1) & 3);
  put(&w[4], w5::kE1bDvs, e.svh & 1);
  int week = 0;
  double tow = 0.0;
  e.ttr.to_week_tow(&week, &tow);
  put(&w[4], w5::kWeek, (week - kGstWeekOffset) & 4095);
  put(&w[4], w5::kTow, static_cast<std::int64_t>(std::floor(tow)));
}

}  // namespace skyray::hal
