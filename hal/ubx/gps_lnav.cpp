#include "hal/ubx/gps_lnav.hpp"

#include <cmath>
#include <initializer_list>

#include "hal/ubx/nav_bits.hpp"

namespace skyray::hal {
namespace {

// Semicircles -> radians with the ICD's pi (IS-GPS-200 20.3.3.4.3.1; RTKLIB SC2RAD).
constexpr double kSemicircle = 3.1415926535898;

// Field positions in the packed 240-bit subframe (docs/protocols.md 1.3,
// IS-GPS-200 Figures 20-1 and Tables 20-I/20-III). Word w, ICD bit b -> 24*(w-1) + b-1.
namespace sf {
constexpr BitField kTowCount = bits_u(24, 17);
constexpr BitField kSubframeId = bits_u(43, 3);
// Subframe 1
constexpr BitField kWeek = bits_u(48, 10);
constexpr BitField kL2Code = bits_u(58, 2);
constexpr BitField kUra = bits_u(60, 4);
constexpr BitField kHealth = bits_u(64, 6);
constexpr BitField kIodcMsb = bits_u(70, 2);
constexpr BitField kL2PFlag = bits_u(72, 1);
constexpr BitField kTgd = bits_s(160, 8);
constexpr BitField kIodcLsb = bits_u(168, 8);
constexpr BitField kToc = bits_u(176, 16);
constexpr BitField kAf2 = bits_s(192, 8);
constexpr BitField kAf1 = bits_s(200, 16);
constexpr BitField kAf0 = bits_s(216, 22);
// Subframe 2
constexpr BitField kIode2 = bits_u(48, 8);
constexpr BitField kCrs = bits_s(56, 16);
constexpr BitField kDeltaN = bits_s(72, 16);
constexpr BitField kM0 = bits_s(88, 32);
constexpr BitField kCuc = bits_s(120, 16);
constexpr BitField kEcc = bits_u(136, 32);
constexpr BitField kCus = bits_s(168, 16);
constexpr BitField kSqrtA = bits_u(184, 32);
constexpr BitField kToe = bits_u(216, 16);
constexpr BitField kFitFlag = bits_u(232, 1);
// Subframe 3
constexpr BitField kCic = bits_s(48, 16);
constexpr BitField kOmega0 = bits_s(64, 32);
constexpr BitField kCis = bits_s(96, 16);
constexpr BitField kI0 = bits_s(112, 32);
constexpr BitField kCrc = bits_s(144, 16);
constexpr BitField kOmega = bits_s(160, 32);
constexpr BitField kOmegaDot = bits_s(192, 24);
constexpr BitField kIode3 = bits_u(216, 8);
constexpr BitField kIdot = bits_s(224, 14);
// Subframe 4 page 18 (IS-GPS-200 Figure 20-1 sheet 8)
constexpr BitField kDataId = bits_u(48, 2);
constexpr BitField kPageSvId = bits_u(50, 6);
constexpr BitField kAlpha[4] = {bits_s(56, 8), bits_s(64, 8), bits_s(72, 8), bits_s(80, 8)};
constexpr BitField kBeta[4] = {bits_s(88, 8), bits_s(96, 8), bits_s(104, 8), bits_s(112, 8)};
}  // namespace sf

constexpr int kPage18SvId = 56;

double p2(int e) { return std::ldexp(1.0, e); }
std::int64_t get(const LnavSubframe& s, const BitField& f) { return get_field(s.bits, kLnavBits, f); }
double getd(const LnavSubframe& s, const BitField& f, double scale) { return get_scaled(s.bits, kLnavBits, f, scale); }
void put(LnavSubframe* s, const BitField& f, std::int64_t raw) { set_field(s->bits, kLnavBits, f, raw); }
void putd(LnavSubframe* s, const BitField& f, double v, double scale) { set_scaled(s->bits, kLnavBits, f, v, scale); }

void put_tlm_how(LnavSubframe* s, int subframe_id, double how_tow_s) {
  put(s, bits_u(0, 8), kLnavPreamble);
  long tow = std::lround(how_tow_s / 6.0) % 100800;
  if (tow < 0) tow += 100800;
  put(s, sf::kTowCount, tow);
  put(s, sf::kSubframeId, subframe_id);
}

std::uint32_t bit(std::uint32_t d, int i) { return (d >> (24 - i)) & 1u; }  // ICD d_i, i = 1..24

}  // namespace

std::uint32_t lnav_parity(std::uint32_t d, std::uint32_t p29, std::uint32_t p30) {
  auto x = [&](std::initializer_list<int> idx) {
    std::uint32_t v = 0;
    for (int i : idx) v ^= bit(d, i);
    return v;
  };
  const std::uint32_t d25 = p29 ^ x({1, 2, 3, 5, 6, 10, 11, 12, 13, 14, 17, 18, 20, 23});
  const std::uint32_t d26 = p30 ^ x({2, 3, 4, 6, 7, 11, 12, 13, 14, 15, 18, 19, 21, 24});
  const std::uint32_t d27 = p29 ^ x({1, 3, 4, 5, 7, 8, 12, 13, 14, 15, 16, 19, 20, 22});
  const std::uint32_t d28 = p30 ^ x({2, 4, 5, 6, 8, 9, 13, 14, 15, 16, 17, 20, 21, 23});
  const std::uint32_t d29 = p30 ^ x({1, 3, 5, 6, 7, 9, 10, 14, 15, 16, 17, 18, 21, 22, 24});
  const std::uint32_t d30 = p29 ^ x({3, 5, 6, 8, 9, 10, 11, 13, 15, 19, 22, 23, 24});
  return (d25 << 5) | (d26 << 4) | (d27 << 3) | (d28 << 2) | (d29 << 1) | d30;
}

bool lnav_check_parity(const std::uint32_t* words) {
  for (std::size_t i = 0; i < kLnavWords; ++i) {
    const std::uint32_t w = words[i];
    if (lnav_parity((w >> 6) & 0xFFFFFFu, (w >> 31) & 1u, (w >> 30) & 1u) != (w & 0x3Fu)) return false;
  }
  return true;
}

LnavSubframe lnav_pack_words(const std::uint32_t* words) {
  LnavSubframe s;
  for (std::size_t i = 0; i < kLnavWords; ++i) {
    set_bits(s.bits, kLnavBits, 24 * i, 24, (words[i] >> 6) & 0xFFFFFFu);
  }
  return s;
}

void lnav_unpack_words(const LnavSubframe& sf, std::uint32_t* words) {
  std::uint32_t p29 = 0, p30 = 0;
  for (std::size_t i = 0; i < kLnavWords; ++i) {
    std::uint32_t d = get_bits(sf.bits, kLnavBits, 24 * i, 24);
    if (i == 1 || i == 9) {
      // Words 2 and 10 end in two non-information bits chosen so that D29 = D30 = 0
      // (IS-GPS-200 20.3.5.2), which makes word 1 of the next subframe start clean.
      for (std::uint32_t t = 0; t < 4; ++t) {
        const std::uint32_t cand = (d & ~3u) | t;
        if ((lnav_parity(cand, p29, p30) & 3u) == 0) {
          d = cand;
          break;
        }
      }
    }
    const std::uint32_t par = lnav_parity(d, p29, p30);
    words[i] = (p29 << 31) | (p30 << 30) | (d << 6) | par;
    p29 = (par >> 1) & 1u;
    p30 = par & 1u;
  }
}

bool lnav_has_preamble(const LnavSubframe& s) { return get(s, bits_u(0, 8)) == kLnavPreamble; }

int lnav_subframe_id(const LnavSubframe& s) {
  return lnav_has_preamble(s) ? static_cast<int>(get(s, sf::kSubframeId)) : 0;
}

double lnav_how_tow_s(const LnavSubframe& s) { return static_cast<double>(get(s, sf::kTowCount)) * 6.0; }

Status lnav_decode_ephemeris(const LnavSubframe& s1, const LnavSubframe& s2, const LnavSubframe& s3, SatId sat,
                             int reference_week, KeplerEphemeris* eph) {
  if (eph == nullptr) return Status::kInvalidArgument;
  if (lnav_subframe_id(s1) != 1 || lnav_subframe_id(s2) != 2 || lnav_subframe_id(s3) != 3) return Status::kMalformed;
  const int iodc = static_cast<int>((get(s1, sf::kIodcMsb) << 8) | get(s1, sf::kIodcLsb));
  const int iode2 = static_cast<int>(get(s2, sf::kIode2));
  const int iode3 = static_cast<int>(get(s3, sf::kIode3));
  // A set that mixes two uploads has differing issue numbers (IS-GPS-200 20.3.4.4).
  if (iode2 != iode3 || iode2 != (iodc & 0xFF)) return Status::kInvalidArgument;

  KeplerEphemeris e;
  e.sat = sat;
  e.iode = iode2;
  e.iodc = iodc;
  e.sva = static_cast<int>(get(s1, sf::kUra));
  e.svh = static_cast<int>(get(s1, sf::kHealth));
  e.code = static_cast<int>(get(s1, sf::kL2Code));
  e.flag = static_cast<int>(get(s1, sf::kL2PFlag));
  e.tgd_s[0] = getd(s1, sf::kTgd, p2(-31));
  e.af2_sps2 = getd(s1, sf::kAf2, p2(-55));
  e.af1_sps = getd(s1, sf::kAf1, p2(-43));
  e.af0_s = getd(s1, sf::kAf0, p2(-31));
  const double toc_s = getd(s1, sf::kToc, 16.0);

  e.crs_m = getd(s2, sf::kCrs, p2(-5));
  e.delta_n_radps = getd(s2, sf::kDeltaN, p2(-43)) * kSemicircle;
  e.m0_rad = getd(s2, sf::kM0, p2(-31)) * kSemicircle;
  e.cuc_rad = getd(s2, sf::kCuc, p2(-29));
  e.e = getd(s2, sf::kEcc, p2(-33));
  e.cus_rad = getd(s2, sf::kCus, p2(-29));
  e.sqrt_a = getd(s2, sf::kSqrtA, p2(-19));
  e.a_m = e.sqrt_a * e.sqrt_a;
  e.toes = getd(s2, sf::kToe, 16.0);
  // Fit flag 0: 4 h; 1: more than 4 h (IS-GPS-200 20.3.4.4, 6 h for a normal upload).
  e.fit_h = get(s2, sf::kFitFlag) ? 6.0 : 4.0;

  e.cic_rad = getd(s3, sf::kCic, p2(-29));
  e.omega0_rad = getd(s3, sf::kOmega0, p2(-31)) * kSemicircle;
  e.cis_rad = getd(s3, sf::kCis, p2(-29));
  e.i0_rad = getd(s3, sf::kI0, p2(-31)) * kSemicircle;
  e.crc_m = getd(s3, sf::kCrc, p2(-5));
  e.omega_rad = getd(s3, sf::kOmega, p2(-31)) * kSemicircle;
  e.omega_dot_radps = getd(s3, sf::kOmegaDot, p2(-43)) * kSemicircle;
  e.idot_radps = getd(s3, sf::kIdot, p2(-43)) * kSemicircle;

  // WN is the transmission week mod 1024 (IS-GPS-200 20.3.3.3.1.1).
  const int tx_week = resolve_week(static_cast<int>(get(s1, sf::kWeek)), 1024, reference_week);
  e.ttr = GnssTime::from_week_tow(tx_week, lnav_how_tow_s(s1));
  // toe may lie in the next (or previous) week relative to transmission.
  e.toe = nearest_week(GnssTime::from_week_tow(tx_week, e.toes), e.ttr);
  double toe_tow = 0.0;
  e.toe.to_week_tow(&e.week, &toe_tow);
  e.toc = nearest_week(GnssTime::from_week_tow(e.week, toc_s), e.toe);
  *eph = e;
  return Status::kOk;
}

Status lnav_decode_klobuchar(const LnavSubframe& s4, KlobucharParams* ion) {
  if (ion == nullptr) return Status::kInvalidArgument;
  if (lnav_subframe_id(s4) != 4 || get(s4, sf::kPageSvId) != kPage18SvId) return Status::kNotFound;
  // Scale factors: IS-GPS-200 Table 20-X.
  const int a_exp[4] = {-30, -27, -24, -24};
  const int b_exp[4] = {11, 14, 16, 16};
  for (int i = 0; i < 4; ++i) {
    ion->alpha[i] = getd(s4, sf::kAlpha[i], p2(a_exp[i]));
    ion->beta[i] = getd(s4, sf::kBeta[i], p2(b_exp[i]));
  }
  return Status::kOk;
}

void lnav_encode_ephemeris(const KeplerEphemeris& e, LnavSubframe* s1, LnavSubframe* s2, LnavSubframe* s3) {
  *s1 = LnavSubframe{};
  *s2 = LnavSubframe{};
  *s3 = LnavSubframe{};
  int ttr_week = 0;
  double ttr_tow = 0.0;
  e.ttr.to_week_tow(&ttr_week, &ttr_tow);
  put_tlm_how(s1, 1, ttr_tow);
  put_tlm_how(s2, 2, ttr_tow + 6.0);
  put_tlm_how(s3, 3, ttr_tow + 12.0);

  put(s1, sf::kWeek, ttr_week % 1024);
  put(s1, sf::kL2Code, e.code & 3);
  put(s1, sf::kUra, e.sva & 15);
  put(s1, sf::kHealth, e.svh & 63);
  put(s1, sf::kIodcMsb, (e.iodc >> 8) & 3);
  put(s1, sf::kL2PFlag, e.flag & 1);
  putd(s1, sf::kTgd, e.tgd_s[0], p2(-31));
  put(s1, sf::kIodcLsb, e.iodc & 0xFF);
  putd(s1, sf::kToc, e.toc.tow_s(), 16.0);
  putd(s1, sf::kAf2, e.af2_sps2, p2(-55));
  putd(s1, sf::kAf1, e.af1_sps, p2(-43));
  putd(s1, sf::kAf0, e.af0_s, p2(-31));

  put(s2, sf::kIode2, e.iode & 0xFF);
  putd(s2, sf::kCrs, e.crs_m, p2(-5));
  putd(s2, sf::kDeltaN, e.delta_n_radps / kSemicircle, p2(-43));
  putd(s2, sf::kM0, e.m0_rad / kSemicircle, p2(-31));
  putd(s2, sf::kCuc, e.cuc_rad, p2(-29));
  putd(s2, sf::kEcc, e.e, p2(-33));
  putd(s2, sf::kCus, e.cus_rad, p2(-29));
  putd(s2, sf::kSqrtA, e.sqrt_a, p2(-19));
  putd(s2, sf::kToe, e.toes, 16.0);
  put(s2, sf::kFitFlag, e.fit_h > 4.0 ? 1 : 0);

  putd(s3, sf::kCic, e.cic_rad, p2(-29));
  putd(s3, sf::kOmega0, e.omega0_rad / kSemicircle, p2(-31));
  putd(s3, sf::kCis, e.cis_rad, p2(-29));
  putd(s3, sf::kI0, e.i0_rad / kSemicircle, p2(-31));
  putd(s3, sf::kCrc, e.crc_m, p2(-5));
  putd(s3, sf::kOmega, e.omega_rad / kSemicircle, p2(-31));
  putd(s3, sf::kOmegaDot, e.omega_dot_radps / kSemicircle, p2(-43));
  put(s3, sf::kIode3, e.iode & 0xFF);
  putd(s3, sf::kIdot, e.idot_radps / kSemicircle, p2(-43));
}

void lnav_encode_klobuchar(const KlobucharParams& ion, double how_tow_s, LnavSubframe* s4) {
  *s4 = LnavSubframe{};
  put_tlm_how(s4, 4, how_tow_s);
  put(s4, sf::kDataId, 1);
  put(s4, sf::kPageSvId, kPage18SvId);
  const int a_exp[4] = {-30, -27, -24, -24};
  const int b_exp[4] = {11, 14, 16, 16};
  for (int i = 0; i < 4; ++i) {
    putd(s4, sf::kAlpha[i], ion.alpha[i], p2(a_exp[i]));
    putd(s4, sf::kBeta[i], ion.beta[i], p2(b_exp[i]));
  }
}

}  // namespace skyray::hal
