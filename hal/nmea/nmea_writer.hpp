// NMEA 0183 GGA and RMC sentence writers (NMEA 0183 v2.3 field order) into a
// caller buffer: no allocation, snprintf only on fixed-size buffers.
// Used to feed the Velodyne PPS/NMEA input and for logging fixes.
#pragma once
#include <cstddef>
#include <cstdint>

#include "core/common/result.hpp"

namespace skyray::hal {

/// Longest sentence NMEA 0183 allows: 82 characters including "$" and CR LF.
constexpr std::size_t kNmeaMaxSentence = 82;

struct NmeaFormat {
  char talker[3] = {'G', 'P', 0};  ///< "GP", "GN", ...
  int time_decimals = 2;           ///< digits after the seconds (0..3)
  int minute_decimals = 5;         ///< digits after the minutes of lat/lon (1..7)
};

struct NmeaUtcTime {
  int year = 0, month = 0, day = 0;  ///< year with century
  int hour = 0, minute = 0;
  double second = 0.0;
};

struct GgaFields {
  NmeaUtcTime utc;
  double lat_deg = 0.0, lon_deg = 0.0;
  int quality = 0;             ///< 0 invalid, 1 GPS, 2 DGPS, 4 RTK fixed, 5 RTK float, 6 DR
  int num_sats = 0;
  double hdop = 0.0;
  double alt_msl_m = 0.0;
  double geoid_sep_m = 0.0;
  double dgps_age_s = -1.0;    ///< < 0: field left empty
  int dgps_station = -1;       ///< < 0: field left empty
};

struct RmcFields {
  NmeaUtcTime utc;
  bool valid = false;          ///< status A / V
  double lat_deg = 0.0, lon_deg = 0.0;
  double speed_knots = 0.0;
  double course_deg = 0.0;
  bool has_mag_var = false;
  double mag_var_deg = 0.0;    ///< east positive
  char mode = 0;               ///< NMEA 2.3 mode indicator ('A','D','E','N'); 0 = omit (pre-2.3)
};

/// XOR of the characters between '$' and '*' (or the end of the string).
std::uint8_t nmea_checksum(const char* sentence);
/// Write "$..*HH\r\n" plus a terminating NUL; returns the length without NUL.
Result<std::size_t> write_gga(const GgaFields& f, const NmeaFormat& fmt, char* out, std::size_t capacity);
Result<std::size_t> write_rmc(const RmcFields& f, const NmeaFormat& fmt, char* out, std::size_t capacity);

}  // namespace skyray::hal
