#include "core/gnss/kepler_orbit.hpp"

#include <cmath>

#include "core/gnss/constants.hpp"

namespace skyray {
namespace {

constexpr double kKeplerTolerance = 1e-13;
constexpr int kKeplerMaxIter = 30;
constexpr double kSin5 = -0.0871557427476582;  // sin(-5 deg): BDS GEO frame tilt
constexpr double kCos5 = 0.9961946980917456;
constexpr double kUraNominal_m[] = {2.4,   3.4,   4.85,  6.85,   9.65,   13.65,  24.0,  48.0,
                                    96.0,  192.0, 384.0, 768.0, 1536.0, 3072.0, 6144.0};

bool is_bds_geo(const SatId& s) {
  return s.sys == GnssSystem::kBeidou && (s.prn <= 5 || s.prn >= 59);
}

}  // namespace

int ura_index(double ura_m) {
  int i = 0;
  for (; i < 15; ++i) {
    if (kUraNominal_m[i] >= ura_m) break;
  }
  return i;
}

int sisa_index(double s) {
  if (s < 0.0 || s > 6.0) return 255;
  if (s <= 0.5) return static_cast<int>(s / 0.01);
  if (s <= 1.0) return static_cast<int>((s - 0.5) / 0.02) + 50;
  if (s <= 2.0) return static_cast<int>((s - 1.0) / 0.04) + 75;
  // Above 2 m RTKLIB b34 truncates (s - 2) to whole metres before dividing by
  // the 0.16 m step (so 3.12 m -> index 106, 2.96 m, not 107). Kept on purpose:
  // the index only feeds the ephemeris variance, and `--weighting rtklib` must
  // reproduce rnx2rtkp's weights.
  return static_cast<int>(static_cast<double>(static_cast<int>(s - 2.0)) / 0.16) + 100;
}

double ura_variance_m2(GnssSystem sys, int i) {
  if (sys == GnssSystem::kGalileo) {
    double s = 500.0;
    if (i <= 49) s = i * 0.01;
    else if (i <= 74) s = 0.5 + (i - 50) * 0.02;
    else if (i <= 99) s = 1.0 + (i - 75) * 0.04;
    else if (i <= 125) s = 2.0 + (i - 100) * 0.16;
    return s * s;
  }
  if (i < 0 || i > 14) return 6144.0 * 6144.0;
  return kUraNominal_m[i] * kUraNominal_m[i];
}

OrbitClock kepler_position(const GnssTime& t, const KeplerEphemeris& eph) {
  OrbitClock out;
  if (!(eph.a_m > 0.0)) return out;
  double mu = kMuGps_m3ps2, omge = kOmegaEarthGps_radps;
  if (eph.sat.sys == GnssSystem::kGalileo) {
    mu = kMuGal_m3ps2;
    omge = kOmegaEarthGps_radps;
  } else if (eph.sat.sys == GnssSystem::kBeidou) {
    mu = kMuBds_m3ps2;
    omge = kOmegaEarthBds_radps;
  }
  const double a = eph.a_m;
  const double tk = diff_s(t, eph.toe);
  const double m = eph.m0_rad + (std::sqrt(mu / (a * a * a)) + eph.delta_n_radps) * tk;
  // Kepler's equation E - e sin E = M by Newton's method.
  double ecc_anom = m, prev = 0.0;
  int n = 0;
  for (; std::fabs(ecc_anom - prev) > kKeplerTolerance && n < kKeplerMaxIter; ++n) {
    prev = ecc_anom;
    ecc_anom -= (ecc_anom - eph.e * std::sin(ecc_anom) - m) / (1.0 - eph.e * std::cos(ecc_anom));
  }
  if (n >= kKeplerMaxIter) return out;
  const double sin_e = std::sin(ecc_anom), cos_e = std::cos(ecc_anom);
  double u = std::atan2(std::sqrt(1.0 - eph.e * eph.e) * sin_e, cos_e - eph.e) + eph.omega_rad;
  double r = a * (1.0 - eph.e * cos_e);
  double inc = eph.i0_rad + eph.idot_radps * tk;
  const double sin2u = std::sin(2.0 * u), cos2u = std::cos(2.0 * u);
  u += eph.cus_rad * sin2u + eph.cuc_rad * cos2u;
  r += eph.crs_m * sin2u + eph.crc_m * cos2u;
  inc += eph.cis_rad * sin2u + eph.cic_rad * cos2u;
  const double x = r * std::cos(u), y = r * std::sin(u), cosi = std::cos(inc);
  if (is_bds_geo(eph.sat)) {
    // GEO: elements are in an inertial-like frame tilted by -5 deg (BDS ICD table 5-11).
    const double om = eph.omega0_rad + eph.omega_dot_radps * tk - omge * eph.toes;
    const double so = std::sin(om), co = std::cos(om);
    const double xg = x * co - y * cosi * so;
    const double yg = x * so + y * cosi * co;
    const double zg = y * std::sin(inc);
    const double sino = std::sin(omge * tk), coso = std::cos(omge * tk);
    out.pos_ecef_m = {xg * coso + yg * sino * kCos5 + zg * sino * kSin5,
                      -xg * sino + yg * coso * kCos5 + zg * coso * kSin5, -yg * kSin5 + zg * kCos5};
  } else {
    const double om = eph.omega0_rad + (eph.omega_dot_radps - omge) * tk - omge * eph.toes;
    const double so = std::sin(om), co = std::cos(om);
    out.pos_ecef_m = {x * co - y * cosi * so, x * so + y * cosi * co, y * std::sin(inc)};
  }
  const double tc = diff_s(t, eph.toc);
  out.clock_s = eph.af0_s + eph.af1_sps * tc + eph.af2_sps2 * tc * tc;
  // Relativistic correction -2 sqrt(mu a) e sin E / c^2 (IS-GPS-200 20.3.3.3.3.1).
  out.clock_s -= 2.0 * std::sqrt(mu * a) * eph.e * sin_e / (kSpeedOfLight_mps * kSpeedOfLight_mps);
  out.variance_m2 = ura_variance_m2(eph.sat.sys, eph.sva);
  out.ok = true;
  return out;
}

double kepler_clock(const GnssTime& t, const KeplerEphemeris& eph) {
  const double ts = diff_s(t, eph.toc);
  double tc = ts;
  for (int i = 0; i < 2; ++i) tc = ts - (eph.af0_s + eph.af1_sps * tc + eph.af2_sps2 * tc * tc);
  return eph.af0_s + eph.af1_sps * tc + eph.af2_sps2 * tc * tc;
}

}  // namespace skyray
