// Broadcast ephemerides as stored after decoding (RINEX or SFRBX).
// All epochs are GPST (BDS toe/toc converted from BDT, GLONASS from UTC); the
// BDS/GAL week-second `toes` stays in its own system, because the Omega formula
// uses it (docs/algorithms.md section 0, "Time handling").
#pragma once
#include <cstdint>

#include "core/common/span.hpp"
#include "core/gnss/sat_id.hpp"
#include "core/time/gnss_time.hpp"

namespace skyray {

/// GPS LNAV, QZSS, Galileo I/NAV or F/NAV, BeiDou D1/D2: Keplerian elements.
struct KeplerEphemeris {
  SatId sat;
  int iode = 0;   ///< IODE (GPS/QZS), IODnav (GAL), AODE (BDS)
  int iodc = 0;   ///< IODC (GPS/QZS), AODC (BDS)
  int sva = 0;    ///< URA index (GPS/BDS/QZS) or SISA index (GAL)
  int svh = 0;    ///< health word; non-zero excludes the satellite
  int week = 0;   ///< full week of its own system (GPS week for GPS/QZS/GAL, BDT week for BDS)
  int code = 0;   ///< GPS: codes on L2; GAL: data sources (bit 0 I/NAV E1-B, 1 F/NAV, 9 E5b/E1 clock)
  int flag = 0;
  GnssTime toe;   ///< GPST
  GnssTime toc;   ///< GPST
  GnssTime ttr;   ///< transmission time, GPST
  double toes = 0.0;  ///< toe in seconds of its own system's week
  double sqrt_a = 0.0, a_m = 0.0, e = 0.0, i0_rad = 0.0, omega0_rad = 0.0, omega_rad = 0.0, m0_rad = 0.0;
  double delta_n_radps = 0.0, omega_dot_radps = 0.0, idot_radps = 0.0;
  double crc_m = 0.0, crs_m = 0.0, cuc_rad = 0.0, cus_rad = 0.0, cic_rad = 0.0, cis_rad = 0.0;
  double af0_s = 0.0, af1_sps = 0.0, af2_sps2 = 0.0;
  double tgd_s[6] = {0, 0, 0, 0, 0, 0};  ///< GPS TGD; GAL BGD E5a/E1, E5b/E1; BDS TGD1, TGD2 (B-CNAV: 2 B1Cp, 4 ISC B1Cd)
  double fit_h = 0.0;
};

/// GLONASS FDMA broadcast state vector (PZ-90 ECEF).
struct GlonassEphemeris {
  SatId sat;
  int iode = 0;  ///< tb index (15-min slot of the day, Moscow time)
  int frq = 0;   ///< frequency channel number k
  int svh = 0;
  int sva = 0;
  int age = 0;
  GnssTime toe;  ///< GPST
  GnssTime tof;  ///< GPST
  double pos_m[3] = {0, 0, 0};
  double vel_mps[3] = {0, 0, 0};
  double acc_mps2[3] = {0, 0, 0};  ///< lunisolar acceleration, held constant
  double taun_s = 0.0;             ///< tau_n (clock bias, sign as in the ICD)
  double gamn = 0.0;               ///< gamma_n (relative frequency offset)
  double dtaun_s = 0.0;            ///< delta tau_n (G1-G2 group delay)
};

/// Klobuchar coefficients alpha[4] [s, s/sc, s/sc^2, s/sc^3], beta[4] [s, ...].
struct KlobucharParams {
  double alpha[4] = {0, 0, 0, 0};
  double beta[4] = {0, 0, 0, 0};
  bool valid() const {
    for (int i = 0; i < 4; ++i)
      if (alpha[i] != 0.0 || beta[i] != 0.0) return true;
    return false;
  }
};

/// Read-only view of the navigation data that the caller owns (host: vectors
/// filled by the RINEX reader; ECU: a fixed table filled by the SFRBX decoder).
/// Order matters as in RTKLIB: sorted by transmission time, then toe, then satellite.
struct NavView {
  Span<const KeplerEphemeris> eph;
  Span<const GlonassEphemeris> geph;
  KlobucharParams ion_gps;
  KlobucharParams ion_bds;
};

}  // namespace skyray
