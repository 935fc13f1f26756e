#include "hal/app/velodyne_frame_source.hpp"

namespace skyray::hal {
namespace {
constexpr std::int64_t kUnixToGpsEpoch_s = 315964800;  // 1970-01-01 -> 1980-01-06, no leap seconds
constexpr std::int64_t kHour_s = 3600;
}  // namespace

GnssTime velodyne_packet_gpst(std::uint32_t us_of_hour, std::int64_t clock_unix_ns) {
  // Whole seconds kept as integers: a double of Unix time resolves only 0.24 us.
  const std::int64_t clock_s = clock_unix_ns / 1000000000;
  const std::int64_t hour_s = clock_s - clock_s % kHour_s;
  const std::int64_t in_hour_us = static_cast<std::int64_t>(us_of_hour);
  std::int64_t t_s = hour_s + in_hour_us / 1000000;
  // +-30 min snap against the receive clock (both in whole seconds is enough).
  if (t_s - clock_s > kHour_s / 2) t_s -= kHour_s;
  if (clock_s - t_s > kHour_s / 2) t_s += kHour_s;
  GnssTime utc;
  utc.sec = t_s - kUnixToGpsEpoch_s;
  utc.frac = static_cast<double>(in_hour_us % 1000000) * 1e-6;
  return utc_to_gpst(utc);
}

GnssTime unix_utc_ns_to_gpst(std::int64_t unix_ns) {
  GnssTime utc;
  utc.sec = unix_ns / 1000000000 - kUnixToGpsEpoch_s;
  utc.frac = static_cast<double>(unix_ns % 1000000000) * 1e-9;
  return utc_to_gpst(utc);
}

}  // namespace skyray::hal
