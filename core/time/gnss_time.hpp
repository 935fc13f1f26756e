// GNSS time scales. Internally everything is GPS time (GPST) held as whole
// seconds since 1980-01-06T00:00:00 plus a fraction, so that differences of
// nearby epochs keep sub-nanosecond precision (a lone double at 1.2e9 s only
// resolves 0.24 us). Other scales are conversions at the edges:
//   BDT = GPST - 14 s (BDS-SIS-ICD), GST = GPST (Galileo OS-SIS-ICD; week 1024 offset),
//   UTC = GPST - leap seconds, GLONASS time = UTC + 3 h.
#pragma once
#include <cstdint>

namespace skyray {

/// Times are held within +-kTimeLimitS of the GPS epoch (about 317 000 years):
/// the constructors and add_s() saturate there, and a NaN or infinite input
/// gives the limit, so hostile input (a corrupted week or TOW) can never make
/// the integer arithmetic overflow; any age check against a real epoch then fails.
constexpr double kTimeLimitS = 1e13;

struct GnssTime {
  std::int64_t sec = 0;  ///< whole seconds since 1980-01-06 00:00:00 GPST
  double frac = 0.0;     ///< fraction of a second, [0, 1)

  static GnssTime from_seconds(double gpst_s);
  static GnssTime from_week_tow(int week, double tow_s);
  double to_seconds() const { return static_cast<double>(sec) + frac; }
  /// GPS week and time of week [s].
  void to_week_tow(int* week, double* tow_s) const;
  double tow_s() const;
};

/// a - b in seconds.
double diff_s(const GnssTime& a, const GnssTime& b);
/// t + dt_s.
GnssTime add_s(const GnssTime& t, double dt_s);

/// Calendar date/time (in whatever scale the caller means) to a GnssTime on the
/// same scale: seconds since 1980-01-06 00:00:00 of that scale.
GnssTime from_calendar(int year, int month, int day, int hour, int minute, double second);
/// Inverse of from_calendar. sec_out in [0, 60).
void to_calendar(const GnssTime& t, int* year, int* month, int* day, int* hour, int* minute,
                 double* second);

/// GPST - UTC in whole seconds at a given GPST (table up to the 2017-01-01 leap second).
int leap_seconds_at_gpst(const GnssTime& gpst);
GnssTime utc_to_gpst(const GnssTime& utc);
GnssTime gpst_to_utc(const GnssTime& gpst);

constexpr double kBdtMinusGpst_s = -14.0;
GnssTime bdt_to_gpst(const GnssTime& bdt);
GnssTime gpst_to_bdt(const GnssTime& gpst);
/// BDT week 0 starts 2006-01-01 00:00:00 BDT, which is GPS week 1356.
constexpr int kBdtWeekOffset = 1356;
/// Galileo week 0 starts 1999-08-22, which is GPS week 1024.
constexpr int kGstWeekOffset = 1024;

/// Resolve a truncated week number (10 bits for GPS LNAV, 8/13 bits elsewhere)
/// to the full week nearest to a reference full week (rollover handling).
int resolve_week(int truncated_week, int modulus, int reference_week);

/// t shifted by whole weeks so that it lies within half a week of ref
/// (RTKLIB adjweek: ephemeris times given as week-less seconds).
GnssTime nearest_week(const GnssTime& t, const GnssTime& ref);
/// t shifted by whole days so that it lies within half a day of ref.
GnssTime nearest_day(const GnssTime& t, const GnssTime& ref);

}  // namespace skyray
