#include "ports/rinex/rinex_obs_reader.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "core/gnss/signals.hpp"
#include "ports/common/fixed_fields.hpp"

namespace skyray::ports {
namespace {

constexpr char kSystemLetters[] = "GRECJSI";

// RINEX 2 observation type -> RINEX 3 type (RTKLIB b34 convcode for 2.10/2.11).
std::string convert_v2_type(double ver, GnssSystem sys, const std::string& t) {
  if (t.size() != 2) return "";
  const char kind = t[0] == 'P' ? 'C' : t[0];
  const char band = t[1];
  if (kind != 'C' && kind != 'L' && kind != 'D' && kind != 'S') return "";
  std::string out(1, kind);
  out += band;
  char attr = 0;
  if (t == "P1") attr = sys == GnssSystem::kGps ? 'W' : sys == GnssSystem::kGlonass ? 'P' : 0;
  else if (t == "P2") attr = sys == GnssSystem::kGps ? 'W' : sys == GnssSystem::kGlonass ? 'P' : 0;
  else if (t == "C2") {
    if (sys == GnssSystem::kGps) attr = ver >= 2.12 ? 'W' : 'X';
    else if (sys == GnssSystem::kGlonass) attr = 'C';
    else attr = 'X';
  } else if (band == '1') {
    attr = (sys == GnssSystem::kGalileo) ? 'X' : 'C';
  } else if (band == '2') {
    attr = sys == GnssSystem::kGps ? 'W' : sys == GnssSystem::kGlonass ? 'P' : 'X';
  } else if (band >= '5' && band <= '8') {
    attr = 'X';
  }
  if (attr == 0) return "";
  out += attr;
  return out;
}

}  // namespace

int system_slot_index(GnssSystem sys) {
  const char c = system_letter(sys);
  for (int i = 0; kSystemLetters[i] != '\0'; ++i)
    if (kSystemLetters[i] == c) return i;
  return -1;
}

bool RinexObsReader::fail_here(ParseError* err, const std::string& field, const std::string& msg) {
  return fail(err, name_, line_no_, field, msg);
}

bool RinexObsReader::read_line(std::string* line) {
  if (!in_ || !std::getline(*in_, *line)) return false;
  ++line_no_;
  if (!line->empty() && line->back() == '\r') line->pop_back();
  return true;
}

bool RinexObsReader::open(const std::string& path, ParseError* err) {
  auto f = std::make_unique<std::ifstream>(path, std::ios::binary);
  if (!*f) return fail(err, path, 0, "", "cannot open file");
  in_ = std::move(f);
  name_ = path;
  line_no_ = 0;
  return parse_header(err);
}

bool RinexObsReader::open_text(const std::string& text, const std::string& name, ParseError* err) {
  in_ = std::make_unique<std::istringstream>(text);
  name_ = name;
  line_no_ = 0;
  return parse_header(err);
}

bool RinexObsReader::parse_header(ParseError* err) {
  std::string l;
  bool have_version = false;
  char v3_sys = 0;
  int v3_expected = 0;
  long v2_expected = -1;
  while (read_line(&l)) {
    const std::string label = trim(column(l, 60, 20));
    if (label == "RINEX VERSION / TYPE") {
      if (!parse_real(column(l, 0, 9), &header_.version) || header_.version < 2.0 || header_.version >= 4.1)
        return fail_here(err, "RINEX VERSION", "unsupported or unreadable version '" + trim(column(l, 0, 9)) + "'");
      if (column(l, 20, 1)[0] != 'O') return fail_here(err, "FILE TYPE", "not an observation file");
      const char s = column(l, 40, 1)[0];
      header_.file_system = s == ' ' ? 'G' : s;
      if (header_.file_system != 'M' && system_from_letter(header_.file_system) == GnssSystem::kNone)
        return fail_here(err, "SATELLITE SYSTEM", std::string("unknown system '") + s + "'");
      have_version = true;
    } else if (!have_version) {
      return fail_here(err, "RINEX VERSION / TYPE", "must be the first header line");
    } else if (label == "MARKER NAME") {
      header_.marker = trim(column(l, 0, 60));
    } else if (label == "APPROX POSITION XYZ") {
      for (int k = 0; k < 3; ++k)
        if (!parse_real(column(l, 14 * static_cast<std::size_t>(k), 14), &header_.approx_pos_ecef_m[k]))
          return fail_here(err, label, "unreadable coordinate");
    } else if (label == "# / TYPES OF OBSERV") {
      long n = 0;
      bool blank = false;
      if (!parse_int(column(l, 0, 6), &n, &blank)) return fail_here(err, label, "unreadable count");
      if (!blank) {
        if (n < 0 || n > 99) return fail_here(err, label, "count out of range");
        v2_expected = n;
        v2_types_.clear();
      }
      for (int k = 0; k < 9 && static_cast<long>(v2_types_.size()) < v2_expected; ++k) {
        const std::string t = trim(column(l, 6 + 6 * static_cast<std::size_t>(k), 6));
        if (t.empty()) break;
        v2_types_.push_back(t);
      }
    } else if (label == "SYS / # / OBS TYPES") {
      const char s = column(l, 0, 1)[0];
      if (s != ' ') {
        const GnssSystem sys = system_from_letter(s);
        const int idx = system_slot_index(sys);
        if (idx < 0) return fail_here(err, label, std::string("unknown system '") + s + "'");
        long n = 0;
        if (!parse_int(column(l, 3, 3), &n) || n < 0 || n > 99) return fail_here(err, label, "unreadable count");
        v3_sys = s;
        v3_expected = static_cast<int>(n);
        types_[static_cast<std::size_t>(idx)].clear();
      } else if (v3_sys == 0) {
        return fail_here(err, label, "continuation line without a system");
      }
      const int idx = system_slot_index(system_from_letter(v3_sys));
      auto& list = types_[static_cast<std::size_t>(idx)];
      for (int k = 0; k < 13 && static_cast<int>(list.size()) < v3_expected; ++k) {
        std::string t = trim(column(l, 7 + 4 * static_cast<std::size_t>(k), 3));
        if (t.size() != 3) return fail_here(err, label, "truncated observation type list");
        TypeSlot ts;
        ts.kind = t[0];
        ts.code.band = t[1];
        ts.code.attr = t[2];
        // RINEX <= 3.02 labels BeiDou B1I as band 1; 3.03+ (and RTKLIB) call it band 2.
        if (v3_sys == 'C' && header_.version <= 3.02 + 1e-9 && ts.code.band == '1') ts.code.band = '2';
        list.push_back(ts);
      }
    } else if (label == "TIME OF FIRST OBS") {
      const std::string ts = trim(column(l, 48, 3));
      if (!ts.empty()) {
        if (ts != "GPS" && ts != "GAL" && ts != "BDT" && ts != "GLO" && ts != "QZS" && ts != "UTC")
          return fail_here(err, "TIME SYSTEM", "unknown time system '" + ts + "'");
        std::snprintf(header_.time_system, sizeof header_.time_system, "%s", ts.c_str());
      }
    } else if (label == "END OF HEADER") {
      if (header_.version < 3.0) {
        if (v2_expected <= 0 || static_cast<long>(v2_types_.size()) != v2_expected)
          return fail_here(err, "# / TYPES OF OBSERV", "missing or incomplete observation type list");
        for (int s = 0; kSystemLetters[s] != '\0'; ++s) {
          auto& list = types_[static_cast<std::size_t>(s)];
          list.clear();
          const GnssSystem sys = system_from_letter(kSystemLetters[s]);
          for (const std::string& t : v2_types_) {
            const std::string c = convert_v2_type(header_.version, sys, t);
            TypeSlot ts;
            if (c.size() == 3) {
              ts.kind = c[0];
              ts.code.band = c[1];
              ts.code.attr = c[2];
            }
            list.push_back(ts);  // unknown types keep their column but are not used
          }
        }
      } else {
        bool any = false;
        for (const auto& list : types_) any = any || !list.empty();
        if (!any) return fail_here(err, "SYS / # / OBS TYPES", "no observation types in header");
      }
      assign_slots();
      return true;
    }
  }
  if (!have_version) return fail(err, name_, line_no_, "", line_no_ == 0 ? "empty file" : "not a RINEX file");
  return fail(err, name_, line_no_, "END OF HEADER", "header is not terminated");
}

void RinexObsReader::assign_slots() {
  for (int s = 0; kSystemLetters[s] != '\0'; ++s) {
    const GnssSystem sys = system_from_letter(kSystemLetters[s]);
    auto& list = types_[static_cast<std::size_t>(s)];
    for (TypeSlot& t : list) t.slot = -1;
    for (int slot = 0; slot < kNumFreqSlots; ++slot) {
      int best = -1, best_pri = 0;
      for (std::size_t k = 0; k < list.size(); ++k) {
        const TypeSlot& t = list[k];
        if (t.code.empty() || frequency_slot(sys, t.code.band) != slot) continue;
        const int pri = code_priority(sys, t.code);
        if (pri > best_pri) {
          best_pri = pri;
          best = static_cast<int>(k);
        }
      }
      if (best < 0) continue;
      const SignalCode win = list[static_cast<std::size_t>(best)].code;
      for (TypeSlot& t : list)
        if (t.code.band == win.band && t.code.attr == win.attr) t.slot = slot;
    }
  }
}

GnssTime RinexObsReader::to_gpst(const GnssTime& t) const {
  const std::string ts = header_.time_system;
  if (ts == "BDT") return bdt_to_gpst(t);
  if (ts == "GLO" || ts == "UTC") return utc_to_gpst(t);
  return t;
}

bool RinexObsReader::parse_sat_values(const std::string& data, int sys_index, SatObs* so, ParseError* err) {
  const auto& list = types_[static_cast<std::size_t>(sys_index)];
  for (std::size_t k = 0; k < list.size(); ++k) {
    const TypeSlot& t = list[k];
    const std::string f = column(data, 16 * k, 14);
    double v = 0.0;
    if (!parse_real(f, &v)) {
      char nm[4];
      so->sat.to_rinex(nm);
      return fail_here(err, std::string(nm) + " " + (t.kind ? std::string(1, t.kind) + t.code.band + t.code.attr : "obs"),
                       "unreadable value '" + trim(f) + "'");
    }
    if (t.slot < 0) continue;
    SignalObs& s = so->sig[t.slot];
    s.code = t.code;
    const char lli = column(data, 16 * k + 14, 1)[0];
    if (t.kind == 'C') s.pr_m = v;
    else if (t.kind == 'L') {
      s.cp_cyc = v;
      if (lli >= '0' && lli <= '9') s.lli = static_cast<std::uint8_t>(lli - '0');
    } else if (t.kind == 'D') s.dop_hz = v;
    else if (t.kind == 'S') s.cn0_dbhz = v;
  }
  return true;
}

bool RinexObsReader::parse_epoch_v3(const std::string& l, ObsEpoch* epoch, ParseError* err) {
  long y = 0, mo = 0, d = 0, h = 0, mi = 0, flag = 0, n = 0;
  double sec = 0.0;
  if (!parse_int(column(l, 2, 4), &y) || !parse_int(column(l, 7, 2), &mo) || !parse_int(column(l, 10, 2), &d) ||
      !parse_int(column(l, 13, 2), &h) || !parse_int(column(l, 16, 2), &mi) || !parse_real(column(l, 18, 11), &sec) ||
      !parse_int(column(l, 31, 1), &flag) || !parse_int(column(l, 32, 3), &n))
    return fail_here(err, "EPOCH", "unreadable epoch record");
  if (flag < 0 || flag > 6) return fail_here(err, "EPOCH FLAG", "flag out of range");
  if (n < 0 || n > 999) return fail_here(err, "NUM SATS", "satellite count out of range");
  if (flag >= 2 && flag <= 5) {  // event: n header-type lines follow
    std::string skip;
    for (long k = 0; k < n; ++k)
      if (!read_line(&skip)) return fail_here(err, "EVENT", "file ends inside an event record");
    return true;
  }
  if (mo < 1 || mo > 12 || d < 1 || d > 31 || h < 0 || h > 23 || mi < 0 || mi > 59 || sec < 0.0 || sec >= 61.0 || y < 1980 ||
      y > 2100)
    return fail_here(err, "EPOCH", "date/time out of range");
  if (n > kMaxObsPerEpoch)
    return fail_here(err, "NUM SATS", "epoch has " + std::to_string(n) + " satellites, capacity is " + std::to_string(kMaxObsPerEpoch));
  epoch->time = to_gpst(from_calendar(static_cast<int>(y), static_cast<int>(mo), static_cast<int>(d), static_cast<int>(h),
                                      static_cast<int>(mi), sec));
  epoch->flag = static_cast<int>(flag);
  epoch->n = 0;
  std::string sl;
  for (long k = 0; k < n; ++k) {
    if (!read_line(&sl)) return fail_here(err, "OBSERVATION", "file ends inside an epoch");
    if (flag == 6) continue;
    SatId sat;
    const std::string id = column(sl, 0, 3);
    if (!parse_sat_id(id.c_str(), 3, &sat)) return fail_here(err, "SAT", "bad satellite id '" + id + "'");
    const int si = system_slot_index(sat.sys);
    SatObs so;
    so.sat = sat;
    const std::string data = sl.size() > 3 ? sl.substr(3) : std::string();
    if (!parse_sat_values(data, si, &so, err)) return false;
    if (types_[static_cast<std::size_t>(si)].empty()) continue;  // system not declared in the header
    epoch->sats[epoch->n++] = so;
  }
  return true;
}

bool RinexObsReader::parse_epoch_v2(const std::string& l, ObsEpoch* epoch, ParseError* err) {
  long y = 0, mo = 0, d = 0, h = 0, mi = 0, flag = 0, n = 0;
  double sec = 0.0;
  if (!parse_int(column(l, 1, 2), &y) || !parse_int(column(l, 4, 2), &mo) || !parse_int(column(l, 7, 2), &d) ||
      !parse_int(column(l, 10, 2), &h) || !parse_int(column(l, 13, 2), &mi) || !parse_real(column(l, 15, 11), &sec) ||
      !parse_int(column(l, 28, 1), &flag) || !parse_int(column(l, 29, 3), &n))
    return fail_here(err, "EPOCH", "unreadable epoch record");
  if (flag < 0 || flag > 6) return fail_here(err, "EPOCH FLAG", "flag out of range");
  if (n < 0 || n > 999) return fail_here(err, "NUM SATS", "satellite count out of range");
  if (flag >= 2 && flag <= 5) {
    std::string skip;
    for (long k = 0; k < n; ++k)
      if (!read_line(&skip)) return fail_here(err, "EVENT", "file ends inside an event record");
    return true;
  }
  if (mo < 1 || mo > 12 || d < 1 || d > 31 || h > 23 || mi > 59 || sec < 0.0 || sec >= 61.0)
    return fail_here(err, "EPOCH", "date/time out of range");
  if (n > kMaxObsPerEpoch)
    return fail_here(err, "NUM SATS", "epoch has " + std::to_string(n) + " satellites, capacity is " + std::to_string(kMaxObsPerEpoch));
  const int year = static_cast<int>(y) + (y < 80 ? 2000 : 1900);
  epoch->time = to_gpst(from_calendar(year, static_cast<int>(mo), static_cast<int>(d), static_cast<int>(h), static_cast<int>(mi), sec));
  epoch->flag = static_cast<int>(flag);
  epoch->n = 0;
  // Satellite list: 12 per line from column 32, continuation lines likewise.
  SatId sats[kMaxObsPerEpoch];
  std::string cur = l;
  for (long k = 0; k < n; ++k) {
    if (k > 0 && k % 12 == 0) {
      if (!read_line(&cur)) return fail_here(err, "SAT LIST", "file ends inside the satellite list");
    }
    std::string id = column(cur, 32 + 3 * static_cast<std::size_t>(k % 12), 3);
    if (id[0] == ' ') id[0] = header_.file_system == 'M' ? 'G' : header_.file_system;
    if (!parse_sat_id(id.c_str(), 3, &sats[k])) return fail_here(err, "SAT LIST", "bad satellite id '" + id + "'");
  }
  const std::size_t ntypes = v2_types_.size();
  const std::size_t lines_per_sat = (ntypes + 4) / 5;
  for (long k = 0; k < n; ++k) {
    std::string data;
    for (std::size_t j = 0; j < lines_per_sat; ++j) {
      std::string ol;
      if (!read_line(&ol)) return fail_here(err, "OBSERVATION", "file ends inside an epoch");
      data += column(ol, 0, 80);
    }
    if (flag == 6) continue;
    SatObs so;
    so.sat = sats[k];
    const int si = system_slot_index(so.sat.sys);
    if (si < 0) continue;
    if (!parse_sat_values(data, si, &so, err)) return false;
    epoch->sats[epoch->n++] = so;
  }
  return true;
}

bool RinexObsReader::next(ObsEpoch* epoch, ParseError* err) {
  std::string l;
  while (read_line(&l)) {
    if (is_blank(l)) continue;
    const bool v3 = header_.version >= 3.0;
    if (v3 && l[0] != '>') return fail_here(err, "EPOCH", "expected an epoch record starting with '>'");
    epoch->n = -1;
    if (!(v3 ? parse_epoch_v3(l, epoch, err) : parse_epoch_v2(l, epoch, err))) return false;
    if (epoch->n < 0) continue;  // event record
    if (epoch->flag == 6) continue;
    // RTKLIB sorts each epoch by satellite; duplicates then sit side by side.
    std::stable_sort(epoch->sats, epoch->sats + epoch->n,
                     [](const SatObs& a, const SatObs& b) { return a.sat.index() < b.sat.index(); });
    return true;
  }
  return false;
}

}  // namespace skyray::ports
