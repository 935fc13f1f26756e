// RINEX 2.10/2.11 and 3.02-3.05 navigation files: GPS, GLONASS, Galileo,
// BeiDou, QZSS (mixed or one system per file). Decoding follows the RINEX
// field order and RTKLIB 2.4.3 b34 conventions (docs/algorithms.md section 0):
// every epoch is stored in GPST, BDS toes stays in BDT seconds of week.
#pragma once
#include <string>
#include <vector>

#include "core/gnss/ephemeris.hpp"
#include "ports/common/parse_error.hpp"

namespace skyray::ports {

struct NavData {
  std::vector<KeplerEphemeris> eph;
  std::vector<GlonassEphemeris> geph;
  KlobucharParams ion_gps;
  KlobucharParams ion_bds;
  int leap_seconds = 0;

  /// Sort as RTKLIB uniqnav does (transmission time, toe, satellite) and drop
  /// consecutive duplicates; call once after reading every file.
  void finalize();
  NavView view() const;
};

/// Append the records of one file. Returns false with err set on malformed input.
bool read_rinex_nav(const std::string& path, NavData* nav, ParseError* err);
/// Same, from text already in memory (`name` is used in error messages).
bool parse_rinex_nav(const std::string& text, const std::string& name, NavData* nav, ParseError* err);

}  // namespace skyray::ports
