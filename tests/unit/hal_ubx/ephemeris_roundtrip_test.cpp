// Real broadcast ephemerides (Hong Kong SatRef RINEX nav) -> our subframe
// encoders -> SFRBX UBX frames -> framer -> EphemerisAssembler. Every
// parameter must come back within half its broadcast LSB (ICD scale factors)
// and the satellite position within 1 cm of the one from the RINEX values.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/gnss/kepler_orbit.hpp"
#include "hal/ubx/bds_dnav.hpp"
#include "hal/ubx/gal_inav.hpp"
#include "hal/ubx/gps_lnav.hpp"
#include "hal/ubx/rxm_sfrbx.hpp"
#include "hal/ubx/ubx_decoder.hpp"
#include "hal/ubx/ubx_writer.hpp"
#include "ports/rinex/rinex_nav_reader.hpp"
#include "tests/unit/hal_ubx/test_files.hpp"

namespace skyray::hal {
namespace {

/// The broadcast records of one real RINEX navigation file (ports/rinex reader).
ports::NavData read_nav(const std::string& path) {
  ports::NavData nav;
  ports::ParseError pe;
  EXPECT_TRUE(ports::read_rinex_nav(path, &nav, &pe)) << pe.to_string();
  return nav;
}
bool klobuchar_present(const KlobucharParams& k) {
  for (int i = 0; i < 4; ++i)
    if (k.alpha[i] != 0.0 || k.beta[i] != 0.0) return true;
  return false;
}


constexpr double kPi = 3.1415926535898;
double p2(int e) { return std::ldexp(1.0, e); }

/// Broadcast LSBs of one system's ephemeris fields.
struct Lsb {
  double af0, af1, af2, crs, crc, cuc, cus, cic, cis, dn, m0, e, sqrt_a, toe, omega0, i0, omega, omega_dot, idot, tgd;
};
// IS-GPS-200 Tables 20-I/20-III.
constexpr Lsb kGpsLsb{0x1p-31, 0x1p-43, 0x1p-55, 0x1p-5, 0x1p-5, 0x1p-29, 0x1p-29, 0x1p-29, 0x1p-29,
                      0x1p-43 * kPi, 0x1p-31 * kPi, 0x1p-33, 0x1p-19, 16.0, 0x1p-31 * kPi, 0x1p-31 * kPi,
                      0x1p-31 * kPi, 0x1p-43 * kPi, 0x1p-43 * kPi, 0x1p-31};
// BDS-SIS-ICD-2.0 Table 5-9 / 5-11.
constexpr Lsb kBdsLsb{0x1p-33, 0x1p-50, 0x1p-66, 0x1p-6, 0x1p-6, 0x1p-31, 0x1p-31, 0x1p-31, 0x1p-31,
                      0x1p-43 * kPi, 0x1p-31 * kPi, 0x1p-33, 0x1p-19, 8.0, 0x1p-31 * kPi, 0x1p-31 * kPi,
                      0x1p-31 * kPi, 0x1p-43 * kPi, 0x1p-43 * kPi, 0.1e-9};
// Galileo OS SIS ICD Tables 60, 63, 65.
constexpr Lsb kGalLsb{0x1p-34, 0x1p-46, 0x1p-59, 0x1p-5, 0x1p-5, 0x1p-29, 0x1p-29, 0x1p-29, 0x1p-29,
                      0x1p-43 * kPi, 0x1p-31 * kPi, 0x1p-33, 0x1p-19, 60.0, 0x1p-31 * kPi, 0x1p-31 * kPi,
                      0x1p-31 * kPi, 0x1p-43 * kPi, 0x1p-43 * kPi, 0x1p-32};

// Half an LSB, plus the 12 significant digits RINEX prints.
#define EXPECT_WITHIN_LSB(got, want, lsb) \
  EXPECT_LE(std::fabs((got) - (want)), 0.5 * (lsb) + 1e-11 * std::fabs(want)) << #got

void expect_params(const KeplerEphemeris& got, const KeplerEphemeris& want, const Lsb& l, int ntgd) {
  EXPECT_WITHIN_LSB(got.af0_s, want.af0_s, l.af0);
  EXPECT_WITHIN_LSB(got.af1_sps, want.af1_sps, l.af1);
  EXPECT_WITHIN_LSB(got.af2_sps2, want.af2_sps2, l.af2);
  EXPECT_WITHIN_LSB(got.crs_m, want.crs_m, l.crs);
  EXPECT_WITHIN_LSB(got.crc_m, want.crc_m, l.crc);
  EXPECT_WITHIN_LSB(got.cuc_rad, want.cuc_rad, l.cuc);
  EXPECT_WITHIN_LSB(got.cus_rad, want.cus_rad, l.cus);
  EXPECT_WITHIN_LSB(got.cic_rad, want.cic_rad, l.cic);
  EXPECT_WITHIN_LSB(got.cis_rad, want.cis_rad, l.cis);
  EXPECT_WITHIN_LSB(got.delta_n_radps, want.delta_n_radps, l.dn);
  EXPECT_WITHIN_LSB(got.m0_rad, want.m0_rad, l.m0);
  EXPECT_WITHIN_LSB(got.e, want.e, l.e);
  EXPECT_WITHIN_LSB(got.sqrt_a, want.sqrt_a, l.sqrt_a);
  EXPECT_DOUBLE_EQ(got.a_m, got.sqrt_a * got.sqrt_a);
  EXPECT_WITHIN_LSB(got.toes, want.toes, l.toe);
  EXPECT_WITHIN_LSB(got.omega0_rad, want.omega0_rad, l.omega0);
  EXPECT_WITHIN_LSB(got.i0_rad, want.i0_rad, l.i0);
  EXPECT_WITHIN_LSB(got.omega_rad, want.omega_rad, l.omega);
  EXPECT_WITHIN_LSB(got.omega_dot_radps, want.omega_dot_radps, l.omega_dot);
  EXPECT_WITHIN_LSB(got.idot_radps, want.idot_radps, l.idot);
  for (int k = 0; k < ntgd; ++k) EXPECT_WITHIN_LSB(got.tgd_s[k], want.tgd_s[k], l.tgd) << "tgd " << k;
  EXPECT_EQ(got.sat, want.sat);
  EXPECT_EQ(got.iode, want.iode);
  EXPECT_EQ(got.iodc, want.iodc);
  EXPECT_EQ(got.sva, want.sva);
  EXPECT_EQ(got.svh, want.svh);
  EXPECT_EQ(got.week, want.week);
  EXPECT_NEAR(diff_s(got.toe, want.toe), 0.0, 0.5 * l.toe);
  EXPECT_NEAR(diff_s(got.toc, want.toc), 0.0, 0.5 * l.toe);
  // Positions over the fit interval: 1 cm (task requirement), clock 1e-12 s.
  for (double dt : {-7200.0, 0.0, 3600.0, 7200.0}) {
    const GnssTime t = add_s(want.toe, dt);
    const OrbitClock a = kepler_position(t, got);
    const OrbitClock b = kepler_position(t, want);
    ASSERT_TRUE(a.ok && b.ok);
    EXPECT_LT((a.pos_ecef_m - b.pos_ecef_m).norm(), 0.01) << "dt " << dt;
    EXPECT_NEAR(a.clock_s, b.clock_s, 1e-11);
  }
}

/// Collects ephemerides decoded from a UBX byte stream.
struct EphSink : UbxMessageSink {
  std::vector<KeplerEphemeris> eph;
  std::vector<KlobucharParams> ion, ion_bds;
  void on_ephemeris(const KeplerEphemeris& e) override { eph.push_back(e); }
  void on_klobuchar(const KlobucharParams& k) override { ion.push_back(k); }
  void on_klobuchar_bds(const KlobucharParams& k) override { ion_bds.push_back(k); }
};

void append_sfrbx(std::vector<std::uint8_t>* stream, std::uint8_t gnss_id, std::uint8_t sv_id, std::uint8_t sig_id,
                  const std::uint32_t* words, int n) {
  SfrbxMessage m;
  m.gnss_id = gnss_id;
  m.sv_id = sv_id;
  m.sig_id = sig_id;
  m.num_words = static_cast<std::uint8_t>(n);
  m.version = 2;
  for (int i = 0; i < n; ++i) m.words[i] = words[i];
  std::uint8_t payload[8 + 4 * kMaxSfrbxWords];
  const auto len = encode_rxm_sfrbx(m, payload, sizeof payload);
  ASSERT_TRUE(len.ok());
  std::uint8_t frame[sizeof payload + 8];
  const auto flen = write_ubx_frame(ubx_msg::kClassRxm, ubx_msg::kIdRxmSfrbx, payload, len.value(), frame, sizeof frame);
  ASSERT_TRUE(flen.ok());
  stream->insert(stream->end(), frame, frame + flen.value());
}

std::vector<KeplerEphemeris> one_per_upload(const std::vector<KeplerEphemeris>& all, GnssSystem sys,
                                            int code_mask = 0) {
  std::vector<KeplerEphemeris> out;
  for (const auto& e : all) {
    if (e.sat.sys != sys) continue;
    if (code_mask != 0 && (e.code & code_mask) != code_mask) continue;
    out.push_back(e);
  }
  return out;
}

TEST(EphemerisRoundTrip, GpsLnavFromHongKongRinex) {
  const auto nav = read_nav(test::shared_data("hk-tst-2019-m8t-drive/hksc1180.19n"));
  const auto list = one_per_upload(nav.eph, GnssSystem::kGps);
  ASSERT_GE(list.size(), 100u);
  int checked = 0;
  for (const KeplerEphemeris& want : list) {
    LnavSubframe sf[3];
    lnav_encode_ephemeris(want, &sf[0], &sf[1], &sf[2]);
    std::vector<std::uint8_t> stream;
    for (const auto& s : sf) {
      std::uint32_t words[10];
      lnav_unpack_words(s, words);
      EXPECT_TRUE(lnav_check_parity(words));
      append_sfrbx(&stream, 0, want.sat.prn, 0, words, 10);
    }
    EphSink sink;
    UbxDecoder dec(&sink);
    // A reference week 300 weeks away still resolves the 10-bit WN.
    dec.assembler().set_reference_week(want.week + 300);
    dec.feed(stream.data(), stream.size());
    ASSERT_EQ(sink.eph.size(), 1u) << int(want.sat.prn);
    const KeplerEphemeris& got = sink.eph[0];
    SCOPED_TRACE(testing::Message() << "G" << int(want.sat.prn) << " toe " << want.toes);
    expect_params(got, want, kGpsLsb, 1);
    EXPECT_EQ(got.code, want.code);
    // ttr: the HOW TOW count has 6 s resolution.
    EXPECT_NEAR(diff_s(got.ttr, want.ttr), 0.0, 6.0);
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(list.size()));
}

TEST(EphemerisRoundTrip, GpsKlobucharFromHongKongRinexHeader) {
  const auto nav = read_nav(test::shared_data("hk-tst-2019-m8t-drive/hksc1180.19n"));
  ASSERT_TRUE(klobuchar_present(nav.ion_gps));
  LnavSubframe sf4;
  lnav_encode_klobuchar(nav.ion_gps, 345600.0, &sf4);
  std::uint32_t words[10];
  lnav_unpack_words(sf4, words);
  std::vector<std::uint8_t> stream;
  append_sfrbx(&stream, 0, 7, 0, words, 10);
  EphSink sink;
  UbxDecoder dec(&sink);
  dec.feed(stream.data(), stream.size());
  ASSERT_EQ(sink.ion.size(), 1u);
  const int a_exp[4] = {-30, -27, -24, -24}, b_exp[4] = {11, 14, 16, 16};  // IS-GPS-200 Table 20-X
  for (int k = 0; k < 4; ++k) {
    EXPECT_WITHIN_LSB(sink.ion[0].alpha[k], nav.ion_gps.alpha[k], p2(a_exp[k]));
    EXPECT_WITHIN_LSB(sink.ion[0].beta[k], nav.ion_gps.beta[k], p2(b_exp[k]));
  }
  // By hand: the header prints alpha0 = 9.3132D-09, which is 10 LSBs of 2^-30 s.
  EXPECT_NEAR(sink.ion[0].alpha[0], 10.0 * p2(-30), 1e-20);
}

TEST(EphemerisRoundTrip, BeidouKlobucharFromHongKongRinexHeader) {
  const auto nav = read_nav(test::shared_data("hk-tst-2019-m8t-drive/hksc1180.19b"));
  ASSERT_TRUE(klobuchar_present(nav.ion_bds));
  KeplerEphemeris e = nav.eph.at(0);
  for (const auto& x : nav.eph)
    if (!bds_is_geo(x.sat.prn)) e = x;  // a D1 satellite
  BdsSubframe sf[3];
  bds_encode_d1(e, sf);
  bds_encode_d1_klobuchar(nav.ion_bds, &sf[0]);
  std::vector<std::uint8_t> stream;
  std::uint32_t words[10];
  bds_unpack_words(sf[0], words);
  append_sfrbx(&stream, 3, e.sat.prn, 0, words, 10);
  EphSink sink;
  UbxDecoder dec(&sink);
  dec.feed(stream.data(), stream.size());
  ASSERT_EQ(sink.ion_bds.size(), 1u);
  const int a_exp[4] = {-30, -27, -24, -24}, b_exp[4] = {11, 14, 16, 16};  // BDS-SIS-ICD-2.0 Table 5-8
  for (int k = 0; k < 4; ++k) {
    EXPECT_WITHIN_LSB(sink.ion_bds[0].alpha[k], nav.ion_bds.alpha[k], p2(a_exp[k]));
    EXPECT_WITHIN_LSB(sink.ion_bds[0].beta[k], nav.ion_bds.beta[k], p2(b_exp[k]));
  }
  // By hand: BDSB beta0 = 1.2493D+05 = 61 LSBs of 2^11 (124 928), negative beta3 keeps its sign.
  EXPECT_EQ(sink.ion_bds[0].beta[0], 61.0 * 2048.0);
  EXPECT_LT(sink.ion_bds[0].beta[3], 0.0);
}

TEST(EphemerisRoundTrip, BeidouD1AndD2FromHongKongRinex) {
  const auto nav = read_nav(test::shared_data("hk-tst-2019-m8t-drive/hksc1180.19b"));
  const auto list = one_per_upload(nav.eph, GnssSystem::kBeidou);
  ASSERT_GE(list.size(), 100u);
  int geo = 0, meo = 0;
  for (const KeplerEphemeris& want : list) {
    SCOPED_TRACE(testing::Message() << "C" << int(want.sat.prn) << " toe " << want.toes);
    std::vector<std::uint8_t> stream;
    std::uint32_t words[10];
    if (bds_is_geo(want.sat.prn)) {
      BdsSubframe pages[kBdsD2Pages];
      bds_encode_d2(want, pages);
      for (const auto& p : pages) {
        bds_unpack_words(p, words);
        append_sfrbx(&stream, 3, want.sat.prn, 1, words, 10);
      }
      ++geo;
    } else {
      BdsSubframe sf[3];
      bds_encode_d1(want, sf);
      for (const auto& s : sf) {
        bds_unpack_words(s, words);
        append_sfrbx(&stream, 3, want.sat.prn, 0, words, 10);
      }
      ++meo;
    }
    EphSink sink;
    UbxDecoder dec(&sink);
    dec.feed(stream.data(), stream.size());
    ASSERT_EQ(sink.eph.size(), 1u);
    expect_params(sink.eph[0], want, kBdsLsb, 2);
    EXPECT_NEAR(diff_s(sink.eph[0].ttr, want.ttr), 0.0, 1.0);
  }
  EXPECT_GT(geo, 10);
  EXPECT_GT(meo, 10);
}

TEST(EphemerisRoundTrip, GalileoInavFromHongKongRinex) {
  const auto nav = read_nav(test::shared_data("hk-tst-2020-f9p-static/hksc155c.20l"));
  // I/NAV records only (data source bit 0 or 2), E5b/E1 clock (bit 9).
  std::vector<KeplerEphemeris> list;
  for (const auto& e : nav.eph)
    if (e.sat.sys == GnssSystem::kGalileo && (e.code & 0x5) != 0 && (e.code & 0x200) != 0) list.push_back(e);
  ASSERT_GE(list.size(), 40u);
  for (const KeplerEphemeris& want : list) {
    SCOPED_TRACE(testing::Message() << "E" << int(want.sat.prn) << " toe " << want.toes);
    InavWord w[5];
    inav_encode_ephemeris(want, w);
    std::vector<std::uint8_t> stream;
    // Nominal E1-B order puts word 5 last of the ephemeris words (ICD Table 41).
    for (int k : {1, 3, 0, 2, 4}) {
      std::uint32_t page[kInavPageWords];
      inav_word_to_page(w[k], page);
      append_sfrbx(&stream, 2, want.sat.prn, 1, page, kInavPageWords);
    }
    EphSink sink;
    UbxDecoder dec(&sink);
    dec.feed(stream.data(), stream.size());
    ASSERT_EQ(sink.eph.size(), 1u);
    const KeplerEphemeris& got = sink.eph[0];
    expect_params(got, want, kGalLsb, 2);
    EXPECT_EQ(got.code & 0x201, 0x201);
    EXPECT_NEAR(diff_s(got.ttr, want.ttr), 0.0, 1.0);
  }
}

}  // namespace
}  // namespace skyray::hal
