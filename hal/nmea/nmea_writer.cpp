#include "hal/nmea/nmea_writer.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace skyray::hal {
namespace {

constexpr long long kPow10[] = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000};

/// Append with snprintf semantics; remembers overflow.
struct Appender {
  char* out;
  std::size_t cap;
  std::size_t len = 0;
  bool ok = true;
  void add(const char* fmt, ...) __attribute__((format(printf, 2, 3)));
};

void Appender::add(const char* fmt, ...) {
  if (!ok) return;
  std::va_list ap;
  va_start(ap, fmt);
  const int n = std::vsnprintf(out + len, cap - len, fmt, ap);
  va_end(ap);
  if (n < 0 || static_cast<std::size_t>(n) >= cap - len) {
    ok = false;
    return;
  }
  len += static_cast<std::size_t>(n);
}

int clamp_int(int v, int lo, int hi) { return v < lo ? lo : (v > hi ? hi : v); }

/// hhmmss[.ss]: rounded in integer units so 59.999 never prints as 60.
void add_time(Appender* a, const NmeaUtcTime& t, int decimals) {
  const int d = clamp_int(decimals, 0, 3);
  const long long units = std::llround((t.hour * 3600.0 + t.minute * 60.0 + t.second) * static_cast<double>(kPow10[d]));
  const long long day_units = 86400LL * kPow10[d];
  const long long u = ((units % day_units) + day_units) % day_units;
  const long long s_whole = u / kPow10[d];
  a->add("%02lld%02lld%02lld", s_whole / 3600, (s_whole / 60) % 60, s_whole % 60);
  if (d > 0) a->add(".%0*lld", d, u % kPow10[d]);
}

/// ddmm.mmmm,N or dddmm.mmmm,E (NMEA 0183 field "llll.ll").
void add_angle(Appender* a, double deg, int deg_digits, char pos, char neg, int decimals) {
  const int d = clamp_int(decimals, 1, 7);
  const long long units = std::llround(std::fabs(deg) * 60.0 * static_cast<double>(kPow10[d]));
  const long long per_deg = 60LL * kPow10[d];
  const long long whole_deg = units / per_deg;
  const long long rem = units % per_deg;
  a->add("%0*lld%02lld.%0*lld,%c", deg_digits, whole_deg, rem / kPow10[d], d, rem % kPow10[d], deg < 0 ? neg : pos);
}

Result<std::size_t> finish(Appender* a) {
  if (!a->ok) return Status::kCapacityExceeded;
  const std::uint8_t ck = nmea_checksum(a->out);
  a->add("*%02X\r\n", static_cast<unsigned>(ck));
  if (!a->ok) return Status::kCapacityExceeded;
  return a->len;
}

}  // namespace

std::uint8_t nmea_checksum(const char* s) {
  std::uint8_t ck = 0;
  if (s == nullptr) return 0;
  if (*s == '$' || *s == '!') ++s;
  for (; *s != '\0' && *s != '*'; ++s) ck = static_cast<std::uint8_t>(ck ^ static_cast<std::uint8_t>(*s));
  return ck;
}

Result<std::size_t> write_gga(const GgaFields& f, const NmeaFormat& fmt, char* out, std::size_t capacity) {
  if (out == nullptr || capacity == 0) return Status::kInvalidArgument;
  Appender a{out, capacity};
  a.add("$%.2sGGA,", fmt.talker);
  add_time(&a, f.utc, fmt.time_decimals);
  a.add(",");
  add_angle(&a, f.lat_deg, 2, 'N', 'S', fmt.minute_decimals);
  a.add(",");
  add_angle(&a, f.lon_deg, 3, 'E', 'W', fmt.minute_decimals);
  a.add(",%d,%02d,%.1f,%.1f,M,%.1f,M,", clamp_int(f.quality, 0, 9), clamp_int(f.num_sats, 0, 99), f.hdop,
        f.alt_msl_m, f.geoid_sep_m);
  if (f.dgps_age_s >= 0.0) a.add("%.1f", f.dgps_age_s);
  a.add(",");
  if (f.dgps_station >= 0) a.add("%04d", clamp_int(f.dgps_station, 0, 1023));
  return finish(&a);
}

Result<std::size_t> write_rmc(const RmcFields& f, const NmeaFormat& fmt, char* out, std::size_t capacity) {
  if (out == nullptr || capacity == 0) return Status::kInvalidArgument;
  Appender a{out, capacity};
  a.add("$%.2sRMC,", fmt.talker);
  add_time(&a, f.utc, fmt.time_decimals);
  a.add(",%c,", f.valid ? 'A' : 'V');
  add_angle(&a, f.lat_deg, 2, 'N', 'S', fmt.minute_decimals);
  a.add(",");
  add_angle(&a, f.lon_deg, 3, 'E', 'W', fmt.minute_decimals);
  a.add(",%05.1f,%05.1f,%02d%02d%02d,", f.speed_knots, f.course_deg, clamp_int(f.utc.day, 0, 31),
        clamp_int(f.utc.month, 0, 12), ((f.utc.year % 100) + 100) % 100);
  if (f.has_mag_var) {
    a.add("%05.1f,%c", std::fabs(f.mag_var_deg), f.mag_var_deg < 0 ? 'W' : 'E');
  } else {
    a.add(",");
  }
  if (f.mode != 0) a.add(",%c", f.mode);
  return finish(&a);
}

}  // namespace skyray::hal
