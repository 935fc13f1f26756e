#include "core/time/gnss_time.hpp"

#include <cmath>

namespace skyray {
namespace {

constexpr std::int64_t kSecondsPerDay = 86400;
constexpr std::int64_t kSecondsPerWeek = 604800;

// Days from 1970-01-01 for a proleptic Gregorian date (H. Hinnant's algorithm).
std::int64_t days_from_civil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2 ? 1 : 0;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const auto yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? static_cast<unsigned>(-3) : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

void civil_from_days(std::int64_t z, int* y, int* m, int* d) {
  z += 719468;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const auto doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  const unsigned dd = doy - (153 * mp + 2) / 5 + 1;
  const unsigned mm = mp < 10 ? mp + 3 : mp - 9;
  *y = static_cast<int>(static_cast<std::int64_t>(yoe) + era * 400 + (mm <= 2 ? 1 : 0));
  *m = static_cast<int>(mm);
  *d = static_cast<int>(dd);
}

const std::int64_t kGpsEpochDays = days_from_civil(1980, 1, 6);

constexpr auto kTimeLimitWhole = static_cast<std::int64_t>(kTimeLimitS);

/// Whole seconds of a double, saturated at +-kTimeLimitS (NaN: the upper limit).
std::int64_t saturate_whole(double whole_s) {
  if (whole_s >= -kTimeLimitS && whole_s <= kTimeLimitS) return static_cast<std::int64_t>(whole_s);
  return whole_s < 0.0 ? -kTimeLimitWhole : kTimeLimitWhole;
}
std::int64_t saturate_sec(std::int64_t s) {
  return s < -kTimeLimitWhole ? -kTimeLimitWhole : (s > kTimeLimitWhole ? kTimeLimitWhole : s);
}

/// sec + frac as a GnssTime with frac in [0, 1). Callers pass |sec| <= ~1e15
/// (two saturated terms), so neither the sum nor the cast can overflow.
GnssTime normalise(std::int64_t sec, double frac) {
  if (!std::isfinite(frac)) frac = 0.0;
  const double whole = std::floor(frac);
  GnssTime t;
  t.sec = saturate_sec(sec + saturate_whole(whole));
  t.frac = frac - whole;
  if (t.sec == kTimeLimitWhole || t.sec == -kTimeLimitWhole) t.frac = 0.0;
  return t;
}

// GPST - UTC steps: UTC date of the step and the new offset (IERS Bulletin C).
struct LeapStep {
  int year, month, day, gpst_minus_utc_s;
};
constexpr LeapStep kLeapSteps[] = {
    {2017, 1, 1, 18}, {2015, 7, 1, 17}, {2012, 7, 1, 16}, {2009, 1, 1, 15}, {2006, 1, 1, 14},
    {1999, 1, 1, 13}, {1997, 7, 1, 12}, {1996, 1, 1, 11}, {1994, 7, 1, 10}, {1993, 7, 1, 9},
    {1992, 7, 1, 8},  {1991, 1, 1, 7},  {1990, 1, 1, 6},  {1988, 1, 1, 5},  {1985, 7, 1, 4},
    {1983, 7, 1, 3},  {1982, 7, 1, 2},  {1981, 7, 1, 1},
};

}  // namespace

GnssTime GnssTime::from_seconds(double gpst_s) {
  if (!std::isfinite(gpst_s)) return normalise(saturate_whole(gpst_s), 0.0);
  const double whole = std::floor(gpst_s);
  return normalise(saturate_whole(whole), gpst_s - whole);
}

GnssTime GnssTime::from_week_tow(int week, double tow_s) {
  // |week| * 604800 <= 1.3e15: no overflow before the saturation.
  const std::int64_t week_s = static_cast<std::int64_t>(week) * kSecondsPerWeek;
  if (!std::isfinite(tow_s)) return normalise(week_s + saturate_whole(tow_s), 0.0);
  const double whole = std::floor(tow_s);
  return normalise(week_s + saturate_whole(whole), tow_s - whole);
}

void GnssTime::to_week_tow(int* week, double* tow) const {
  std::int64_t w = sec / kSecondsPerWeek;
  std::int64_t rem = sec - w * kSecondsPerWeek;
  if (rem < 0) {
    rem += kSecondsPerWeek;
    --w;
  }
  *week = static_cast<int>(w);
  *tow = static_cast<double>(rem) + frac;
}

double GnssTime::tow_s() const {
  int w = 0;
  double tow = 0.0;
  to_week_tow(&w, &tow);
  return tow;
}

double diff_s(const GnssTime& a, const GnssTime& b) {
  // In double: exact for |sec| < 2^53 (any time a constructor makes), and no
  // integer overflow for a GnssTime whose sec a caller set out of range.
  return (static_cast<double>(a.sec) - static_cast<double>(b.sec)) + (a.frac - b.frac);
}

GnssTime add_s(const GnssTime& t, double dt_s) {
  if (!std::isfinite(dt_s)) return normalise(saturate_whole(dt_s), 0.0);
  const double whole = std::floor(dt_s);
  return normalise(saturate_sec(t.sec) + saturate_whole(whole), t.frac + (dt_s - whole));
}

GnssTime from_calendar(int year, int month, int day, int hour, int minute, double second) {
  const std::int64_t days = days_from_civil(year, static_cast<unsigned>(month), static_cast<unsigned>(day)) - kGpsEpochDays;
  const double whole = std::floor(second);
  return normalise(days * kSecondsPerDay + hour * 3600 + minute * 60 + static_cast<std::int64_t>(whole),
                   second - whole);
}

void to_calendar(const GnssTime& t, int* year, int* month, int* day, int* hour, int* minute,
                 double* second) {
  std::int64_t days = t.sec / kSecondsPerDay;
  std::int64_t sod = t.sec - days * kSecondsPerDay;
  if (sod < 0) {
    sod += kSecondsPerDay;
    --days;
  }
  civil_from_days(days + kGpsEpochDays, year, month, day);
  *hour = static_cast<int>(sod / 3600);
  *minute = static_cast<int>((sod % 3600) / 60);
  *second = static_cast<double>(sod % 60) + t.frac;
}

int leap_seconds_at_gpst(const GnssTime& gpst) {
  for (const LeapStep& step : kLeapSteps) {
    // The step happens at 00:00 UTC, i.e. at that calendar instant + offset in GPST.
    const GnssTime utc_step = from_calendar(step.year, step.month, step.day, 0, 0, 0.0);
    if (diff_s(gpst, utc_step) >= step.gpst_minus_utc_s) return step.gpst_minus_utc_s;
  }
  return 0;
}

GnssTime utc_to_gpst(const GnssTime& utc) {
  for (const LeapStep& step : kLeapSteps) {
    const GnssTime utc_step = from_calendar(step.year, step.month, step.day, 0, 0, 0.0);
    if (diff_s(utc, utc_step) >= 0.0) return add_s(utc, step.gpst_minus_utc_s);
  }
  return utc;
}

GnssTime gpst_to_utc(const GnssTime& gpst) { return add_s(gpst, -leap_seconds_at_gpst(gpst)); }

GnssTime bdt_to_gpst(const GnssTime& bdt) { return add_s(bdt, -kBdtMinusGpst_s); }
GnssTime gpst_to_bdt(const GnssTime& gpst) { return add_s(gpst, kBdtMinusGpst_s); }

int resolve_week(int truncated_week, int modulus, int reference_week) {
  if (modulus <= 0) return truncated_week;
  int w = truncated_week % modulus;
  if (w < 0) w += modulus;
  const int base = reference_week - (reference_week % modulus);
  int best = base + w;
  if (best - reference_week > modulus / 2) best -= modulus;
  if (reference_week - best > modulus / 2) best += modulus;
  return best;
}

GnssTime nearest_week(const GnssTime& t, const GnssTime& ref) {
  const double dt = diff_s(t, ref);
  if (dt < -302400.0) return add_s(t, 604800.0);
  if (dt > 302400.0) return add_s(t, -604800.0);
  return t;
}

GnssTime nearest_day(const GnssTime& t, const GnssTime& ref) {
  const double dt = diff_s(t, ref);
  if (dt < -43200.0) return add_s(t, 86400.0);
  if (dt > 43200.0) return add_s(t, -86400.0);
  return t;
}

}  // namespace skyray
