#include "ports/rinex/rinex_nav_reader.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/gnss/kepler_orbit.hpp"
#include "ports/common/fixed_fields.hpp"

namespace skyray::ports {
namespace {

struct Header {
  double version = 0.0;
  GnssSystem file_system = GnssSystem::kGps;  // for RINEX 2 files without system letters
  bool mixed = false;
};

bool split_lines(const std::string& text, std::vector<std::string>* lines) {
  std::istringstream in(text);
  std::string l;
  while (std::getline(in, l)) {
    if (!l.empty() && l.back() == '\r') l.pop_back();
    lines->push_back(l);
  }
  return true;
}

bool parse_header(const std::vector<std::string>& lines, std::size_t* pos, const std::string& name, Header* h,
                  NavData* nav, ParseError* err) {
  if (lines.empty()) return fail(err, name, 0, "", "empty file");
  bool have_version = false;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    const std::string label = trim(column(l, 60, 20));
    const long ln = static_cast<long>(i + 1);
    if (label == "RINEX VERSION / TYPE") {
      if (!parse_real(column(l, 0, 9), &h->version) || h->version < 2.0 || h->version >= 5.0)
        return fail(err, name, ln, "RINEX VERSION", "unsupported or unreadable version '" + trim(column(l, 0, 9)) + "'");
      const char type = column(l, 20, 1)[0];
      const char sys = column(l, 40, 1)[0];
      if (h->version < 3.0) {
        if (type == 'N') h->file_system = GnssSystem::kGps;
        else if (type == 'G') h->file_system = GnssSystem::kGlonass;
        else if (type == 'E' || type == 'L') h->file_system = GnssSystem::kGalileo;
        else if (type == 'H') h->file_system = GnssSystem::kSbas;
        else if (type == 'C') h->file_system = GnssSystem::kBeidou;
        else if (type == 'J' || type == 'Q') h->file_system = GnssSystem::kQzss;
        else return fail(err, name, ln, "FILE TYPE", std::string("not a navigation file (type '") + type + "')");
      } else {
        if (type != 'N') return fail(err, name, ln, "FILE TYPE", std::string("not a navigation file (type '") + type + "')");
        h->mixed = sys == 'M';
        const GnssSystem s = system_from_letter(sys);
        h->file_system = s == GnssSystem::kNone ? GnssSystem::kGps : s;
      }
      have_version = true;
    } else if (label == "ION ALPHA" || label == "ION BETA") {
      double* dst = label == "ION ALPHA" ? nav->ion_gps.alpha : nav->ion_gps.beta;
      for (int k = 0; k < 4; ++k)
        if (!parse_real(column(l, 2 + 12 * static_cast<std::size_t>(k), 12), &dst[k]))
          return fail(err, name, ln, label, "unreadable coefficient");
    } else if (label == "IONOSPHERIC CORR") {
      const std::string key = column(l, 0, 4);
      double v[4];
      for (int k = 0; k < 4; ++k)
        if (!parse_real(column(l, 5 + 12 * static_cast<std::size_t>(k), 12), &v[k]))
          return fail(err, name, ln, label, "unreadable coefficient");
      double* dst = nullptr;
      if (key == "GPSA") dst = nav->ion_gps.alpha;
      else if (key == "GPSB") dst = nav->ion_gps.beta;
      else if (key == "BDSA") dst = nav->ion_bds.alpha;
      else if (key == "BDSB") dst = nav->ion_bds.beta;
      if (dst != nullptr) std::copy(v, v + 4, dst);
    } else if (label == "LEAP SECONDS") {
      long ls = 0;
      if (parse_int(column(l, 0, 6), &ls)) nav->leap_seconds = static_cast<int>(ls);
    } else if (label == "END OF HEADER") {
      if (!have_version) return fail(err, name, ln, "RINEX VERSION / TYPE", "missing before END OF HEADER");
      *pos = i + 1;
      return true;
    }
  }
  return fail(err, name, static_cast<long>(lines.size()), "END OF HEADER", "header is not terminated");
}

// Number of "broadcast orbit" lines after the first line of a record.
int orbit_lines(GnssSystem sys, double version) {
  if (sys == GnssSystem::kGlonass) return version >= 3.05 ? 4 : 3;
  if (sys == GnssSystem::kSbas) return 3;
  return 7;
}

GnssTime adjust_week(const GnssTime& t, const GnssTime& ref) { return nearest_week(t, ref); }

/// RINEX writes integer fields (IODE, week, health, ...) as floats. A value that
/// is NaN or outside int range is a corrupted record: casting it would be
/// undefined behaviour (found by fuzz_rinex_nav with UBSan made fatal).
bool to_int(double v, int* out) {
  if (!(v >= -2147483648.0 && v <= 2147483647.0)) return false;
  *out = static_cast<int>(v);
  return true;
}
/// A week number that week offsets (BDT +1356) cannot overflow and that a real file can hold.
bool to_week(double v, int* out) { return v >= 0.0 && v <= 100000.0 && to_int(v, out); }

/// nullptr when decoded, else the name of the field that cannot be held.
const char* decode_kepler(const SatId& sat, const GnssTime& toc_sys, const double* d, KeplerEphemeris* e) {
  e->sat = sat;
  e->af0_s = d[0];
  e->af1_sps = d[1];
  e->af2_sps2 = d[2];
  e->crs_m = d[4];
  e->delta_n_radps = d[5];
  e->m0_rad = d[6];
  e->cuc_rad = d[7];
  e->e = d[8];
  e->cus_rad = d[9];
  e->sqrt_a = d[10];
  e->a_m = d[10] * d[10];
  e->toes = d[11];
  e->cic_rad = d[12];
  e->omega0_rad = d[13];
  e->cis_rad = d[14];
  e->i0_rad = d[15];
  e->crc_m = d[16];
  e->omega_rad = d[17];
  e->omega_dot_radps = d[18];
  e->idot_radps = d[19];
  if (!to_int(d[20], &e->code)) return "codes on L2 / data sources";
  if (!to_int(d[24], &e->svh)) return "SV health";
  if (sat.sys == GnssSystem::kBeidou) {
    // BDS: epochs are BDT; store GPST (bdt2gpst) but keep toes in BDT.
    const GnssTime toc = bdt_to_gpst(toc_sys);
    e->toc = toc;
    if (!to_int(d[3], &e->iode)) return "AODE";
    if (!to_int(d[28], &e->iodc)) return "AODC";
    if (!to_week(d[21], &e->week)) return "BDT week";
    e->toe = adjust_week(bdt_to_gpst(GnssTime::from_week_tow(e->week + kBdtWeekOffset, d[11])), toc);
    e->ttr = adjust_week(bdt_to_gpst(GnssTime::from_week_tow(e->week + kBdtWeekOffset, d[27])), toc);
    e->sva = ura_index(d[23]);
    e->tgd_s[0] = d[25];  // TGD1 B1/B3
    e->tgd_s[1] = d[26];  // TGD2 B2/B3
  } else if (sat.sys == GnssSystem::kGalileo) {
    e->toc = toc_sys;  // GST = GPST
    if (!to_int(d[3], &e->iode)) return "IODnav";
    e->iodc = e->iode;                 // one IODnav for orbit and clock (as the I/NAV assembler sets it)
    if (!to_week(d[21], &e->week)) return "GAL week";  // RINEX aligns it to GPS weeks
    e->toe = adjust_week(GnssTime::from_week_tow(e->week, d[11]), toc_sys);
    e->ttr = adjust_week(GnssTime::from_week_tow(e->week, d[27]), toc_sys);
    e->sva = sisa_index(d[23]);
    e->tgd_s[0] = d[25];  // BGD E5a/E1
    e->tgd_s[1] = d[26];  // BGD E5b/E1
  } else {  // GPS, QZSS, NavIC
    e->toc = toc_sys;
    if (!to_int(d[3], &e->iode)) return "IODE";
    if (!to_int(d[26], &e->iodc)) return "IODC";
    if (!to_week(d[21], &e->week)) return "GPS week";
    e->toe = adjust_week(GnssTime::from_week_tow(e->week, d[11]), toc_sys);
    e->ttr = adjust_week(GnssTime::from_week_tow(e->week, d[27]), toc_sys);
    if (!to_int(d[22], &e->flag)) return "L2 P data flag";
    e->sva = ura_index(d[23]);
    e->tgd_s[0] = d[25];
    e->fit_h = d[28];
  }
  return nullptr;
}

/// nullptr when decoded, else the name of the field that cannot be held.
const char* decode_glonass(const SatId& sat, const GnssTime& toc_utc, const double* d, double version, GlonassEphemeris* g) {
  g->sat = sat;
  int week = 0;
  double tow = 0.0;
  toc_utc.to_week_tow(&week, &tow);
  // toc rounded to the 15-minute frame grid in UTC (RTKLIB decode_geph).
  tow = std::floor((tow + 450.0) / 900.0) * 900.0;
  const double dow = std::floor(tow / 86400.0);
  const GnssTime toc = GnssTime::from_week_tow(week, tow);
  const double tod = version <= 2.99 ? d[2] : std::fmod(d[2], 86400.0);
  const GnssTime tof = nearest_day(GnssTime::from_week_tow(week, tod + dow * 86400.0), toc);
  g->toe = utc_to_gpst(toc);
  g->tof = utc_to_gpst(tof);
  g->iode = static_cast<int>(std::fmod(tow + 10800.0, 86400.0) / 900.0 + 0.5);
  g->taun_s = -d[0];  // RINEX stores -TauN
  g->gamn = d[1];
  g->pos_m[0] = d[3] * 1e3;
  g->vel_mps[0] = d[4] * 1e3;
  g->acc_mps2[0] = d[5] * 1e3;
  if (!to_int(d[6], &g->svh)) return "health";
  g->pos_m[1] = d[7] * 1e3;
  g->vel_mps[1] = d[8] * 1e3;
  g->acc_mps2[1] = d[9] * 1e3;
  if (!to_int(d[10], &g->frq)) return "frequency number";
  if (g->frq > 128) g->frq -= 256;  // some receivers write the channel as unsigned
  g->pos_m[2] = d[11] * 1e3;
  g->vel_mps[2] = d[12] * 1e3;
  g->acc_mps2[2] = d[13] * 1e3;
  if (!to_int(d[14], &g->age)) return "age of operation";
  return nullptr;
}

}  // namespace

bool parse_rinex_nav(const std::string& text, const std::string& name, NavData* nav, ParseError* err) {
  std::vector<std::string> lines;
  split_lines(text, &lines);
  Header h;
  std::size_t i = 0;
  if (!parse_header(lines, &i, name, &h, nav, err)) return false;
  const bool v3 = h.version >= 3.0;
  while (i < lines.size()) {
    const std::string& first = lines[i];
    const long ln = static_cast<long>(i + 1);
    if (is_blank(first)) {
      ++i;
      continue;
    }
    SatId sat;
    int year = 0, mon = 0, day = 0, hour = 0, min = 0;
    double sec = 0.0;
    std::size_t value_col = 0;
    if (v3) {
      const std::string id = column(first, 0, 3);
      if (!parse_sat_id(id.c_str(), 3, &sat)) return fail(err, name, ln, "SAT", "bad satellite id '" + id + "'");
      long f[6];
      const std::size_t cols[6] = {4, 9, 12, 15, 18, 21};
      const std::size_t widths[6] = {4, 2, 2, 2, 2, 2};
      for (int k = 0; k < 6; ++k)
        if (!parse_int(column(first, cols[k], widths[k]), &f[k])) return fail(err, name, ln, "EPOCH", "bad epoch field");
      year = static_cast<int>(f[0]); mon = static_cast<int>(f[1]); day = static_cast<int>(f[2]);
      hour = static_cast<int>(f[3]); min = static_cast<int>(f[4]); sec = static_cast<double>(f[5]);
      value_col = 23;
    } else {
      long prn = 0;
      if (!parse_int(column(first, 0, 2), &prn) || prn <= 0) return fail(err, name, ln, "PRN", "bad satellite number");
      sat.sys = h.file_system;
      sat.prn = static_cast<std::uint8_t>(h.file_system == GnssSystem::kSbas ? prn + 100 : prn);
      if (h.file_system == GnssSystem::kQzss && prn > 192) sat.prn = static_cast<std::uint8_t>(prn - 192);
      if (!sat.valid()) return fail(err, name, ln, "PRN", "satellite number out of range");
      long f[5];
      const std::size_t cols[5] = {3, 6, 9, 12, 15};
      for (int k = 0; k < 5; ++k)
        if (!parse_int(column(first, cols[k], 2), &f[k])) return fail(err, name, ln, "EPOCH", "bad epoch field");
      if (!parse_real(column(first, 17, 5), &sec)) return fail(err, name, ln, "EPOCH", "bad seconds");
      year = static_cast<int>(f[0]) + (f[0] < 80 ? 2000 : 1900);
      mon = static_cast<int>(f[1]); day = static_cast<int>(f[2]); hour = static_cast<int>(f[3]); min = static_cast<int>(f[4]);
      value_col = 22;
    }
    if (mon < 1 || mon > 12 || day < 1 || day > 31 || hour > 23 || min > 59 || sec < 0.0 || sec >= 61.0 || year < 1980 || year > 2100)
      return fail(err, name, ln, "EPOCH", "date/time out of range");
    const int nlines = orbit_lines(sat.sys, h.version);
    if (i + static_cast<std::size_t>(nlines) >= lines.size())
      return fail(err, name, ln, "BROADCAST ORBIT", "record truncated: expected " + std::to_string(nlines) + " more lines");
    double d[64] = {};
    int nd = 0;
    for (int k = 0; k < 3; ++k) {
      if (!parse_real(column(first, value_col + 19 * static_cast<std::size_t>(k), 19), &d[nd++]))
        return fail(err, name, ln, "SV CLOCK", "unreadable number '" + trim(column(first, value_col + 19 * static_cast<std::size_t>(k), 19)) + "'");
    }
    const std::size_t orbit_col = v3 ? 4 : 3;
    for (int j = 1; j <= nlines; ++j) {
      const std::string& l = lines[i + static_cast<std::size_t>(j)];
      for (int k = 0; k < 4; ++k) {
        const std::string f = column(l, orbit_col + 19 * static_cast<std::size_t>(k), 19);
        if (!parse_real(f, &d[nd++]))
          return fail(err, name, static_cast<long>(i + static_cast<std::size_t>(j) + 1), "BROADCAST ORBIT " + std::to_string(j),
                      "unreadable number '" + trim(f) + "'");
      }
    }
    const GnssTime toc = from_calendar(year, mon, day, hour, min, sec);
    if (sat.sys == GnssSystem::kGlonass) {
      GlonassEphemeris g;
      if (const char* bad = decode_glonass(sat, toc, d, h.version, &g))
        return fail(err, name, ln, bad, "value out of range");
      nav->geph.push_back(g);
    } else if (sat.sys == GnssSystem::kGps || sat.sys == GnssSystem::kGalileo || sat.sys == GnssSystem::kBeidou ||
               sat.sys == GnssSystem::kQzss || sat.sys == GnssSystem::kNavic) {
      KeplerEphemeris e;
      if (const char* bad = decode_kepler(sat, toc, d, &e)) return fail(err, name, ln, bad, "value out of range");
      if (!(e.sqrt_a > 1000.0) || e.e < 0.0 || e.e >= 1.0)
        return fail(err, name, ln + 2, "sqrt(A)/e", "orbit elements out of range");
      nav->eph.push_back(e);
    }  // SBAS records are read and ignored: SBAS is not used for ranging here.
    i += static_cast<std::size_t>(nlines) + 1;
  }
  return true;
}

bool read_rinex_nav(const std::string& path, NavData* nav, ParseError* err) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(err, path, 0, "", "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_rinex_nav(ss.str(), path, nav, err);
}

void NavData::finalize() {
  std::stable_sort(eph.begin(), eph.end(), [](const KeplerEphemeris& a, const KeplerEphemeris& b) {
    if (a.ttr.sec != b.ttr.sec) return a.ttr.sec < b.ttr.sec;
    if (a.toe.sec != b.toe.sec) return a.toe.sec < b.toe.sec;
    return a.sat.index() < b.sat.index();
  });
  std::vector<KeplerEphemeris> ue;
  for (const KeplerEphemeris& e : eph) {
    if (!ue.empty() && ue.back().sat == e.sat && ue.back().iode == e.iode) continue;
    ue.push_back(e);
  }
  eph.swap(ue);
  std::stable_sort(geph.begin(), geph.end(), [](const GlonassEphemeris& a, const GlonassEphemeris& b) {
    if (a.tof.sec != b.tof.sec) return a.tof.sec < b.tof.sec;
    if (a.toe.sec != b.toe.sec) return a.toe.sec < b.toe.sec;
    return a.sat.index() < b.sat.index();
  });
  std::vector<GlonassEphemeris> ug;
  for (const GlonassEphemeris& g : geph) {
    if (!ug.empty() && ug.back().sat == g.sat && ug.back().toe.sec == g.toe.sec && ug.back().svh == g.svh) continue;
    ug.push_back(g);
  }
  geph.swap(ug);
}

NavView NavData::view() const {
  NavView v;
  v.eph = Span<const KeplerEphemeris>(eph.data(), eph.size());
  v.geph = Span<const GlonassEphemeris>(geph.data(), geph.size());
  v.ion_gps = ion_gps;
  v.ion_bds = ion_bds;
  return v;
}

}  // namespace skyray::ports
