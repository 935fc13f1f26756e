// Test-only RINEX 3.0x navigation reader for GPS, BeiDou and Galileo records,
// just enough to get real broadcast ephemerides into the SFRBX round-trip
// tests. It fills KeplerEphemeris the way RTKLIB's decode_eph does (RINEX 3.04
// Tables A6/A8/A14): times converted to GPST, toes/week in the system's own
// week, sva as URA/SISA index. The real reader belongs to ports/rinex.
#pragma once
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/gnss/ephemeris.hpp"
#include "core/gnss/kepler_orbit.hpp"
#include "core/time/gnss_time.hpp"
#include "tests/unit/hal_ubx/test_files.hpp"

namespace skyray::test {

struct RinexNavMini {
  std::vector<KeplerEphemeris> eph;
  KlobucharParams ion_gps;
  bool ion_gps_found = false;
  KlobucharParams ion_bds;
  bool ion_bds_found = false;
};

inline double rinex_number(const std::string& line, std::size_t col, std::size_t width = 19) {
  if (col >= line.size()) return 0.0;
  std::string s = line.substr(col, width);
  for (char& c : s)
    if (c == 'D' || c == 'd') c = 'E';
  return std::strtod(s.c_str(), nullptr);
}

inline RinexNavMini read_rinex_nav_mini(const std::string& path) {
  RinexNavMini out;
  const std::vector<std::string> lines = read_lines(path);
  std::size_t i = 0;
  for (; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    if (l.find("END OF HEADER") != std::string::npos) {
      ++i;
      break;
    }
    if (l.rfind("GPSA", 0) == 0 || l.rfind("GPSB", 0) == 0) {
      double* dst = l[3] == 'A' ? out.ion_gps.alpha : out.ion_gps.beta;
      for (int k = 0; k < 4; ++k) dst[k] = rinex_number(l, 5 + 12 * static_cast<std::size_t>(k), 12);
      out.ion_gps_found = true;
    }
    if (l.rfind("BDSA", 0) == 0 || l.rfind("BDSB", 0) == 0) {
      double* dst = l[3] == 'A' ? out.ion_bds.alpha : out.ion_bds.beta;
      for (int k = 0; k < 4; ++k) dst[k] = rinex_number(l, 5 + 12 * static_cast<std::size_t>(k), 12);
      out.ion_bds_found = true;
    }
  }
  while (i + 7 < lines.size()) {
    const std::string& l0 = lines[i];
    const char sys = l0.empty() ? ' ' : l0[0];
    if (sys != 'G' && sys != 'C' && sys != 'E') {
      ++i;
      continue;
    }
    double v[32] = {};
    v[0] = rinex_number(l0, 23);
    v[1] = rinex_number(l0, 42);
    v[2] = rinex_number(l0, 61);
    for (int k = 1; k <= 7; ++k)
      for (int j = 0; j < 4; ++j) v[3 + 4 * (k - 1) + j] = rinex_number(lines[i + k], 4 + 19 * static_cast<std::size_t>(j));
    KeplerEphemeris e;
    e.sat.sys = sys == 'G' ? GnssSystem::kGps : sys == 'C' ? GnssSystem::kBeidou : GnssSystem::kGalileo;
    e.sat.prn = static_cast<std::uint8_t>(std::atoi(l0.substr(1, 2).c_str()));
    const GnssTime toc_sys = from_calendar(std::atoi(l0.substr(4, 4).c_str()), std::atoi(l0.substr(9, 2).c_str()),
                                           std::atoi(l0.substr(12, 2).c_str()), std::atoi(l0.substr(15, 2).c_str()),
                                           std::atoi(l0.substr(18, 2).c_str()), std::atof(l0.substr(21, 2).c_str()));
    e.af0_s = v[0];
    e.af1_sps = v[1];
    e.af2_sps2 = v[2];
    e.iode = static_cast<int>(v[3]);
    e.crs_m = v[4];
    e.delta_n_radps = v[5];
    e.m0_rad = v[6];
    e.cuc_rad = v[7];
    e.e = v[8];
    e.cus_rad = v[9];
    e.sqrt_a = v[10];
    e.a_m = e.sqrt_a * e.sqrt_a;
    e.toes = v[11];
    e.cic_rad = v[12];
    e.omega0_rad = v[13];
    e.cis_rad = v[14];
    e.i0_rad = v[15];
    e.crc_m = v[16];
    e.omega_rad = v[17];
    e.omega_dot_radps = v[18];
    e.idot_radps = v[19];
    e.code = static_cast<int>(v[20]);
    e.week = static_cast<int>(v[21]);
    e.flag = static_cast<int>(v[22]);
    e.svh = static_cast<int>(v[24]);
    const double ttr_sow = v[27];
    if (sys == 'G') {
      e.sva = ura_index(v[23]);
      e.tgd_s[0] = v[25];
      e.iodc = static_cast<int>(v[26]);
      e.fit_h = v[28];
      e.toe = GnssTime::from_week_tow(e.week, e.toes);
      e.toc = toc_sys;
      e.ttr = nearest_week(GnssTime::from_week_tow(e.week, ttr_sow), e.toe);
    } else if (sys == 'E') {
      e.sva = sisa_index(v[23]);
      e.tgd_s[0] = v[25];
      e.tgd_s[1] = v[26];
      e.iodc = e.iode;
      e.toe = GnssTime::from_week_tow(e.week, e.toes);  // GAL week in RINEX is continuous with GPS weeks
      e.toc = toc_sys;
      e.ttr = nearest_week(GnssTime::from_week_tow(e.week, ttr_sow), e.toe);
    } else {
      e.sva = ura_index(v[23]);
      e.tgd_s[0] = v[25];
      e.tgd_s[1] = v[26];
      e.iodc = static_cast<int>(v[28]);
      const int gps_week = e.week + kBdtWeekOffset;
      e.toe = bdt_to_gpst(GnssTime::from_week_tow(gps_week, e.toes));
      e.toc = bdt_to_gpst(toc_sys);
      e.ttr = nearest_week(bdt_to_gpst(GnssTime::from_week_tow(gps_week, ttr_sow)), e.toe);
    }
    out.eph.push_back(e);
    i += 8;
  }
  return out;
}

}  // namespace skyray::test
