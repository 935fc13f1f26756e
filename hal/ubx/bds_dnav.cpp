#include "hal/ubx/bds_dnav.hpp"

#include <cmath>

#include "hal/ubx/nav_bits.hpp"

namespace skyray::hal {
namespace {

constexpr double kSemicircle = 3.1415926535898;  // BDS-SIS-ICD 5.2.4.12 uses the same pi
constexpr std::size_t kStride = 8 * kBdsBytes;   // bits per stored subframe (304)

double p2(int e) { return std::ldexp(1.0, e); }

// Offsets inside one 300-bit subframe (BDS-SIS-ICD-2.0 Figures 5-4..5-6 for D1,
// 5-11..5-13 for D2 subframe 1 pages), written as (word start + bit).
constexpr BitField kFraId = bits_u(15, 3);
constexpr BitField kSow = bits2(false, 18, 8, 30, 12);
constexpr BitField kD2Page = bits_u(42, 4);

// Field descriptors over S subframes stored kStride bits apart: a piece at
// (subframe k, offset o) lives at bit k*kStride + o.
constexpr std::uint16_t at(int k, int o) { return static_cast<std::uint16_t>(k * static_cast<int>(kStride) + o); }

namespace d1 {
constexpr BitField kSatH1 = bits_u(at(0, 42), 1);
constexpr BitField kAodc = bits_u(at(0, 43), 5);
constexpr BitField kUrai = bits_u(at(0, 48), 4);
constexpr BitField kWeek = bits_u(at(0, 60), 13);
constexpr BitField kToc = bits2(false, at(0, 73), 9, at(0, 90), 8);
constexpr BitField kTgd1 = bits_s(at(0, 98), 10);
constexpr BitField kTgd2 = bits2(true, at(0, 108), 4, at(0, 120), 6);
constexpr BitField kA2 = bits_s(at(0, 214), 11);
constexpr BitField kA0 = bits2(true, at(0, 225), 7, at(0, 240), 17);
constexpr BitField kA1 = bits2(true, at(0, 257), 5, at(0, 270), 17);
constexpr BitField kAode = bits_u(at(0, 287), 5);
constexpr BitField kDeltaN = bits2(true, at(1, 42), 10, at(1, 60), 6);
constexpr BitField kCuc = bits2(true, at(1, 66), 16, at(1, 90), 2);
constexpr BitField kM0 = bits2(true, at(1, 92), 20, at(1, 120), 12);
constexpr BitField kEcc = bits2(false, at(1, 132), 10, at(1, 150), 22);
constexpr BitField kCus = bits_s(at(1, 180), 18);
constexpr BitField kCrc = bits2(true, at(1, 198), 4, at(1, 210), 14);
constexpr BitField kCrs = bits2(true, at(1, 224), 8, at(1, 240), 10);
constexpr BitField kSqrtA = bits2(false, at(1, 250), 12, at(1, 270), 20);
constexpr BitField kToe = bits3(false, at(1, 290), 2, at(2, 42), 10, at(2, 60), 5);
constexpr BitField kI0 = bits2(true, at(2, 65), 17, at(2, 90), 15);
constexpr BitField kCic = bits2(true, at(2, 105), 7, at(2, 120), 11);
constexpr BitField kOmegaDot = bits2(true, at(2, 131), 11, at(2, 150), 13);
constexpr BitField kCis = bits2(true, at(2, 163), 9, at(2, 180), 9);
constexpr BitField kIdot = bits2(true, at(2, 189), 13, at(2, 210), 1);
constexpr BitField kOmega0 = bits2(true, at(2, 211), 21, at(2, 240), 11);
constexpr BitField kOmega = bits2(true, at(2, 251), 11, at(2, 270), 21);
// Ionosphere, subframe 1 words 5-8 (BDS-SIS-ICD-2.0 Figure 5-4).
constexpr BitField kAlpha[4] = {bits_s(at(0, 126), 8), bits_s(at(0, 134), 8), bits_s(at(0, 150), 8),
                                bits_s(at(0, 158), 8)};
constexpr BitField kBeta[4] = {bits2(true, at(0, 166), 6, at(0, 180), 2), bits_s(at(0, 182), 8),
                               bits_s(at(0, 190), 8), bits2(true, at(0, 198), 4, at(0, 210), 4)};
constexpr int kAlphaExp[4] = {-30, -27, -24, -24};
constexpr int kBetaExp[4] = {11, 14, 16, 16};
}  // namespace d1

// D2 pages: page p is stored at index p-1.
namespace d2 {
constexpr BitField kSatH1 = bits_u(at(0, 46), 1);
constexpr BitField kAodc = bits_u(at(0, 47), 5);
constexpr BitField kUrai = bits_u(at(0, 60), 4);
constexpr BitField kWeek = bits_u(at(0, 64), 13);
constexpr BitField kToc = bits2(false, at(0, 77), 5, at(0, 90), 12);
constexpr BitField kTgd1 = bits_s(at(0, 102), 10);
constexpr BitField kTgd2 = bits_s(at(0, 120), 10);
constexpr BitField kA0 = bits2(true, at(2, 100), 12, at(2, 120), 12);
constexpr BitField kA1 = bits3(true, at(2, 132), 4, at(3, 46), 6, at(3, 60), 12);
constexpr BitField kA2 = bits2(true, at(3, 72), 10, at(3, 90), 1);
constexpr BitField kAode = bits_u(at(3, 91), 5);
constexpr BitField kDeltaN = bits_s(at(3, 96), 16);
constexpr BitField kCuc = bits2(true, at(3, 120), 14, at(4, 46), 4);
constexpr BitField kM0 = bits3(true, at(4, 50), 2, at(4, 60), 22, at(4, 90), 8);
constexpr BitField kCus = bits2(true, at(4, 98), 14, at(4, 120), 4);
constexpr BitField kEcc = bits3(false, at(4, 124), 10, at(5, 46), 6, at(5, 60), 16);
constexpr BitField kSqrtA = bits3(false, at(5, 76), 6, at(5, 90), 22, at(5, 120), 4);
constexpr BitField kCic = bits3(true, at(5, 124), 10, at(6, 46), 6, at(6, 60), 2);
constexpr BitField kCis = bits_s(at(6, 62), 18);
constexpr BitField kToe = bits2(false, at(6, 80), 2, at(6, 90), 15);
constexpr BitField kI0 = bits4(true, at(6, 105), 7, at(6, 120), 14, at(7, 46), 6, at(7, 60), 5);
constexpr BitField kCrc = bits2(true, at(7, 65), 17, at(7, 90), 1);
constexpr BitField kCrs = bits_s(at(7, 91), 18);
constexpr BitField kOmegaDot = bits3(true, at(7, 109), 3, at(7, 120), 16, at(8, 46), 5);
constexpr BitField kOmega0 = bits3(true, at(8, 51), 1, at(8, 60), 22, at(8, 90), 9);
constexpr BitField kOmega = bits3(true, at(8, 99), 13, at(8, 120), 14, at(9, 46), 5);
constexpr BitField kIdot = bits2(true, at(9, 51), 1, at(9, 60), 13);
}  // namespace d2

/// The subframes of one decode laid out kStride bits apart.
template <int N>
struct Frames {
  std::uint8_t bits[N * kBdsBytes] = {};
  static constexpr std::size_t kBits = N * kStride;
  std::int64_t get(const BitField& f) const { return get_field(bits, kBits, f); }
  double getd(const BitField& f, double scale) const { return get_scaled(bits, kBits, f, scale); }
  void put(const BitField& f, std::int64_t raw) { set_field(bits, kBits, f, raw); }
  void putd(const BitField& f, double v, double scale) { set_scaled(bits, kBits, f, v, scale); }
};

template <int N>
Frames<N> join(const BdsSubframe* sf) {
  Frames<N> f;
  for (int k = 0; k < N; ++k)
    for (std::size_t b = 0; b < kBdsBytes; ++b) f.bits[static_cast<std::size_t>(k) * kBdsBytes + b] = sf[k].bits[b];
  return f;
}

template <int N>
void split(const Frames<N>& f, BdsSubframe* sf) {
  for (int k = 0; k < N; ++k)
    for (std::size_t b = 0; b < kBdsBytes; ++b) sf[k].bits[b] = f.bits[static_cast<std::size_t>(k) * kBdsBytes + b];
}

void put_header(BdsSubframe* s, int fra_id, std::uint32_t sow) {
  set_field(s->bits, kBdsBits, bits_u(0, 11), kBdsPreamble);
  set_field(s->bits, kBdsBits, kFraId, fra_id);
  set_field(s->bits, kBdsBits, kSow, sow);
}

/// Shared tail of D1/D2: times from BDT week/SOW to GPST (RTKLIB decode_bds_d1).
void set_times(KeplerEphemeris* e, int bdt_week, double sow1_s, double toc_s) {
  const int gps_week = bdt_week + kBdtWeekOffset;
  const GnssTime ttr_bdt = GnssTime::from_week_tow(gps_week, sow1_s);
  GnssTime toe_bdt = nearest_week(GnssTime::from_week_tow(gps_week, e->toes), ttr_bdt);
  int w = 0;
  double tow = 0.0;
  toe_bdt.to_week_tow(&w, &tow);
  e->week = w - kBdtWeekOffset;
  e->ttr = bdt_to_gpst(ttr_bdt);
  e->toe = bdt_to_gpst(toe_bdt);
  e->toc = bdt_to_gpst(nearest_week(GnssTime::from_week_tow(w, toc_s), toe_bdt));
}

void bdt_week_sow(const GnssTime& gpst, int* bdt_week, double* sow) {
  int w = 0;
  gpst_to_bdt(gpst).to_week_tow(&w, sow);
  *bdt_week = w - kBdtWeekOffset;
}

}  // namespace

bool bds_is_geo(int prn) { return prn <= 5 || prn >= 59; }

BdsSubframe bds_pack_words(const std::uint32_t* words) {
  BdsSubframe s;
  for (std::size_t i = 0; i < kBdsWords; ++i) set_bits(s.bits, kBdsBits, 30 * i, 30, words[i] & 0x3FFFFFFFu);
  return s;
}

void bds_unpack_words(const BdsSubframe& sf, std::uint32_t* words) {
  for (std::size_t i = 0; i < kBdsWords; ++i) words[i] = get_bits(sf.bits, kBdsBits, 30 * i, 30);
}

bool bds_has_preamble(const BdsSubframe& s) { return get_bits(s.bits, kBdsBits, 0, 11) == kBdsPreamble; }
int bds_subframe_id(const BdsSubframe& s) {
  return bds_has_preamble(s) ? static_cast<int>(get_field(s.bits, kBdsBits, kFraId)) : 0;
}
std::uint32_t bds_sow(const BdsSubframe& s) { return static_cast<std::uint32_t>(get_field(s.bits, kBdsBits, kSow)); }
int bds_d2_page(const BdsSubframe& s) { return static_cast<int>(get_field(s.bits, kBdsBits, kD2Page)); }

Status bds_decode_d1(const BdsSubframe sf[3], SatId sat, KeplerEphemeris* eph) {
  if (eph == nullptr) return Status::kInvalidArgument;
  for (int k = 0; k < 3; ++k)
    if (bds_subframe_id(sf[k]) != k + 1) return Status::kMalformed;
  const std::uint32_t sow1 = bds_sow(sf[0]);
  if (bds_sow(sf[1]) != sow1 + 6 || bds_sow(sf[2]) != sow1 + 12) return Status::kInvalidArgument;
  const Frames<3> f = join<3>(sf);
  KeplerEphemeris e;
  e.sat = sat;
  e.svh = static_cast<int>(f.get(d1::kSatH1));
  e.iodc = static_cast<int>(f.get(d1::kAodc));
  e.sva = static_cast<int>(f.get(d1::kUrai));
  const double toc_s = f.getd(d1::kToc, 8.0);
  e.tgd_s[0] = f.getd(d1::kTgd1, 0.1e-9);
  e.tgd_s[1] = f.getd(d1::kTgd2, 0.1e-9);
  e.af2_sps2 = f.getd(d1::kA2, p2(-66));
  e.af0_s = f.getd(d1::kA0, p2(-33));
  e.af1_sps = f.getd(d1::kA1, p2(-50));
  e.iode = static_cast<int>(f.get(d1::kAode));
  e.delta_n_radps = f.getd(d1::kDeltaN, p2(-43)) * kSemicircle;
  e.cuc_rad = f.getd(d1::kCuc, p2(-31));
  e.m0_rad = f.getd(d1::kM0, p2(-31)) * kSemicircle;
  e.e = f.getd(d1::kEcc, p2(-33));
  e.cus_rad = f.getd(d1::kCus, p2(-31));
  e.crc_m = f.getd(d1::kCrc, p2(-6));
  e.crs_m = f.getd(d1::kCrs, p2(-6));
  e.sqrt_a = f.getd(d1::kSqrtA, p2(-19));
  e.a_m = e.sqrt_a * e.sqrt_a;
  e.toes = f.getd(d1::kToe, 8.0);
  e.i0_rad = f.getd(d1::kI0, p2(-31)) * kSemicircle;
  e.cic_rad = f.getd(d1::kCic, p2(-31));
  e.omega_dot_radps = f.getd(d1::kOmegaDot, p2(-43)) * kSemicircle;
  e.cis_rad = f.getd(d1::kCis, p2(-31));
  e.idot_radps = f.getd(d1::kIdot, p2(-43)) * kSemicircle;
  e.omega0_rad = f.getd(d1::kOmega0, p2(-31)) * kSemicircle;
  e.omega_rad = f.getd(d1::kOmega, p2(-31)) * kSemicircle;
  // toc and toe are broadcast separately but must be equal (RTKLIB check).
  if (toc_s != e.toes) return Status::kInvalidArgument;
  set_times(&e, static_cast<int>(f.get(d1::kWeek)), static_cast<double>(sow1), toc_s);
  *eph = e;
  return Status::kOk;
}

Status bds_decode_d2(const BdsSubframe pages[kBdsD2Pages], SatId sat, KeplerEphemeris* eph) {
  if (eph == nullptr) return Status::kInvalidArgument;
  const std::uint32_t sow1 = bds_sow(pages[0]);
  for (int k = 0; k < kBdsD2Pages; ++k) {
    if (k == 1) continue;  // page 2 carries no ephemeris
    if (bds_subframe_id(pages[k]) != 1 || bds_d2_page(pages[k]) != k + 1) return Status::kMalformed;
    // Subframe 1 repeats every 3 s, so page p starts 3 (p-1) s after page 1.
    if (bds_sow(pages[k]) != sow1 + 3u * static_cast<std::uint32_t>(k)) return Status::kInvalidArgument;
  }
  const Frames<kBdsD2Pages> f = join<kBdsD2Pages>(pages);
  KeplerEphemeris e;
  e.sat = sat;
  e.svh = static_cast<int>(f.get(d2::kSatH1));
  e.iodc = static_cast<int>(f.get(d2::kAodc));
  e.sva = static_cast<int>(f.get(d2::kUrai));
  const double toc_s = f.getd(d2::kToc, 8.0);
  e.tgd_s[0] = f.getd(d2::kTgd1, 0.1e-9);
  e.tgd_s[1] = f.getd(d2::kTgd2, 0.1e-9);
  e.af0_s = f.getd(d2::kA0, p2(-33));
  e.af1_sps = f.getd(d2::kA1, p2(-50));
  e.af2_sps2 = f.getd(d2::kA2, p2(-66));
  e.iode = static_cast<int>(f.get(d2::kAode));
  e.delta_n_radps = f.getd(d2::kDeltaN, p2(-43)) * kSemicircle;
  e.cuc_rad = f.getd(d2::kCuc, p2(-31));
  e.m0_rad = f.getd(d2::kM0, p2(-31)) * kSemicircle;
  e.cus_rad = f.getd(d2::kCus, p2(-31));
  e.e = f.getd(d2::kEcc, p2(-33));
  e.sqrt_a = f.getd(d2::kSqrtA, p2(-19));
  e.a_m = e.sqrt_a * e.sqrt_a;
  e.cic_rad = f.getd(d2::kCic, p2(-31));
  e.cis_rad = f.getd(d2::kCis, p2(-31));
  e.toes = f.getd(d2::kToe, 8.0);
  e.i0_rad = f.getd(d2::kI0, p2(-31)) * kSemicircle;
  e.crc_m = f.getd(d2::kCrc, p2(-6));
  e.crs_m = f.getd(d2::kCrs, p2(-6));
  e.omega_dot_radps = f.getd(d2::kOmegaDot, p2(-43)) * kSemicircle;
  e.omega0_rad = f.getd(d2::kOmega0, p2(-31)) * kSemicircle;
  e.omega_rad = f.getd(d2::kOmega, p2(-31)) * kSemicircle;
  e.idot_radps = f.getd(d2::kIdot, p2(-43)) * kSemicircle;
  if (toc_s != e.toes) return Status::kInvalidArgument;
  set_times(&e, static_cast<int>(f.get(d2::kWeek)), static_cast<double>(sow1), toc_s);
  *eph = e;
  return Status::kOk;
}

Status bds_decode_d1_klobuchar(const BdsSubframe& sf1, KlobucharParams* ion) {
  if (ion == nullptr) return Status::kInvalidArgument;
  if (bds_subframe_id(sf1) != 1) return Status::kMalformed;
  for (int k = 0; k < 4; ++k) {
    ion->alpha[k] = get_scaled(sf1.bits, kBdsBits, d1::kAlpha[k], p2(d1::kAlphaExp[k]));
    ion->beta[k] = get_scaled(sf1.bits, kBdsBits, d1::kBeta[k], p2(d1::kBetaExp[k]));
  }
  return Status::kOk;
}

void bds_encode_d1_klobuchar(const KlobucharParams& ion, BdsSubframe* sf1) {
  for (int k = 0; k < 4; ++k) {
    set_scaled(sf1->bits, kBdsBits, d1::kAlpha[k], ion.alpha[k], p2(d1::kAlphaExp[k]));
    set_scaled(sf1->bits, kBdsBits, d1::kBeta[k], ion.beta[k], p2(d1::kBetaExp[k]));
  }
}

void bds_encode_d1(const KeplerEphemeris& e, BdsSubframe sf[3]) {
  int week = 0;
  double sow = 0.0;
  bdt_week_sow(e.ttr, &week, &sow);
  const auto sow1 = static_cast<std::uint32_t>(std::lround(sow));
  Frames<3> f;
  f.put(d1::kSatH1, e.svh & 1);
  f.put(d1::kAodc, e.iodc & 31);
  f.put(d1::kUrai, e.sva & 15);
  f.put(d1::kWeek, week & 8191);
  f.putd(d1::kToc, e.toes, 8.0);  // D1 broadcasts toc == toe
  f.putd(d1::kTgd1, e.tgd_s[0], 0.1e-9);
  f.putd(d1::kTgd2, e.tgd_s[1], 0.1e-9);
  f.putd(d1::kA2, e.af2_sps2, p2(-66));
  f.putd(d1::kA0, e.af0_s, p2(-33));
  f.putd(d1::kA1, e.af1_sps, p2(-50));
  f.put(d1::kAode, e.iode & 31);
  f.putd(d1::kDeltaN, e.delta_n_radps / kSemicircle, p2(-43));
  f.putd(d1::kCuc, e.cuc_rad, p2(-31));
  f.putd(d1::kM0, e.m0_rad / kSemicircle, p2(-31));
  f.putd(d1::kEcc, e.e, p2(-33));
  f.putd(d1::kCus, e.cus_rad, p2(-31));
  f.putd(d1::kCrc, e.crc_m, p2(-6));
  f.putd(d1::kCrs, e.crs_m, p2(-6));
  f.putd(d1::kSqrtA, e.sqrt_a, p2(-19));
  f.putd(d1::kToe, e.toes, 8.0);
  f.putd(d1::kI0, e.i0_rad / kSemicircle, p2(-31));
  f.putd(d1::kCic, e.cic_rad, p2(-31));
  f.putd(d1::kOmegaDot, e.omega_dot_radps / kSemicircle, p2(-43));
  f.putd(d1::kCis, e.cis_rad, p2(-31));
  f.putd(d1::kIdot, e.idot_radps / kSemicircle, p2(-43));
  f.putd(d1::kOmega0, e.omega0_rad / kSemicircle, p2(-31));
  f.putd(d1::kOmega, e.omega_rad / kSemicircle, p2(-31));
  split<3>(f, sf);
  for (int k = 0; k < 3; ++k) put_header(&sf[k], k + 1, sow1 + 6u * static_cast<std::uint32_t>(k));
}

void bds_encode_d2(const KeplerEphemeris& e, BdsSubframe pages[kBdsD2Pages]) {
  int week = 0;
  double sow = 0.0;
  bdt_week_sow(e.ttr, &week, &sow);
  const auto sow1 = static_cast<std::uint32_t>(std::lround(sow));
  Frames<kBdsD2Pages> f;
  f.put(d2::kSatH1, e.svh & 1);
  f.put(d2::kAodc, e.iodc & 31);
  f.put(d2::kUrai, e.sva & 15);
  f.put(d2::kWeek, week & 8191);
  f.putd(d2::kToc, e.toes, 8.0);
  f.putd(d2::kTgd1, e.tgd_s[0], 0.1e-9);
  f.putd(d2::kTgd2, e.tgd_s[1], 0.1e-9);
  f.putd(d2::kA0, e.af0_s, p2(-33));
  f.putd(d2::kA1, e.af1_sps, p2(-50));
  f.putd(d2::kA2, e.af2_sps2, p2(-66));
  f.put(d2::kAode, e.iode & 31);
  f.putd(d2::kDeltaN, e.delta_n_radps / kSemicircle, p2(-43));
  f.putd(d2::kCuc, e.cuc_rad, p2(-31));
  f.putd(d2::kM0, e.m0_rad / kSemicircle, p2(-31));
  f.putd(d2::kCus, e.cus_rad, p2(-31));
  f.putd(d2::kEcc, e.e, p2(-33));
  f.putd(d2::kSqrtA, e.sqrt_a, p2(-19));
  f.putd(d2::kCic, e.cic_rad, p2(-31));
  f.putd(d2::kCis, e.cis_rad, p2(-31));
  f.putd(d2::kToe, e.toes, 8.0);
  f.putd(d2::kI0, e.i0_rad / kSemicircle, p2(-31));
  f.putd(d2::kCrc, e.crc_m, p2(-6));
  f.putd(d2::kCrs, e.crs_m, p2(-6));
  f.putd(d2::kOmegaDot, e.omega_dot_radps / kSemicircle, p2(-43));
  f.putd(d2::kOmega0, e.omega0_rad / kSemicircle, p2(-31));
  f.putd(d2::kOmega, e.omega_rad / kSemicircle, p2(-31));
  f.putd(d2::kIdot, e.idot_radps / kSemicircle, p2(-43));
  split<kBdsD2Pages>(f, pages);
  for (int k = 0; k < kBdsD2Pages; ++k) {
    put_header(&pages[k], 1, sow1 + 3u * static_cast<std::uint32_t>(k));
    set_field(pages[k].bits, kBdsBits, kD2Page, k + 1);
  }
}

}  // namespace skyray::hal
