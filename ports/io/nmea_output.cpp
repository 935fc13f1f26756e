#include "ports/io/nmea_output.hpp"

#include <cmath>

#include "core/geo/wgs84.hpp"
#include "hal/nmea/nmea_writer.hpp"

namespace skyray::ports {

bool format_nmea(const SppSolution& sol, std::string* out) {
  out->clear();
  if (!sol.converged) return false;
  const GnssTime utc = gpst_to_utc(sol.time);
  hal::NmeaUtcTime t;
  to_calendar(utc, &t.year, &t.month, &t.day, &t.hour, &t.minute, &t.second);
  const Geodetic g = ecef_to_geodetic(sol.pos_ecef_m);
  hal::GgaFields gga;
  gga.utc = t;
  gga.lat_deg = g.lat_rad * kRadToDeg;
  gga.lon_deg = g.lon_rad * kRadToDeg;
  gga.quality = sol.status == Status::kOk ? 1 : 0;
  gga.num_sats = sol.n_used;
  gga.hdop = sol.dops.hdop;
  gga.alt_msl_m = g.height_m;
  hal::RmcFields rmc;
  rmc.utc = t;
  rmc.valid = sol.status == Status::kOk;
  rmc.lat_deg = gga.lat_deg;
  rmc.lon_deg = gga.lon_deg;
  rmc.mode = rmc.valid ? 'A' : 'N';
  if (sol.velocity_ok) {
    const Eigen::Vector3d v = ecef_to_enu_rotation(g) * sol.vel_ecef_mps;
    rmc.speed_knots = std::hypot(v.x(), v.y()) * 3600.0 / 1852.0;
    double course = std::atan2(v.x(), v.y()) * kRadToDeg;
    if (course < 0.0) course += 360.0;
    rmc.course_deg = course;
  }
  hal::NmeaFormat fmt;
  fmt.talker[0] = 'G';
  fmt.talker[1] = 'N';  // multi-constellation solution
  char buf[hal::kNmeaMaxSentence + 8];
  const auto a = hal::write_gga(gga, fmt, buf, sizeof buf);
  if (!a.ok()) return false;
  out->append(buf, a.value());
  const auto b = hal::write_rmc(rmc, fmt, buf, sizeof buf);
  if (!b.ok()) return false;
  out->append(buf, b.value());
  return true;
}

bool NmeaFileWriter::open(const std::string& path) {
  f_ = std::fopen(path.c_str(), "w");
  return f_ != nullptr;
}

void NmeaFileWriter::write(const SppSolution& sol) {
  std::string s;
  if (f_ != nullptr && format_nmea(sol, &s)) std::fwrite(s.data(), 1, s.size(), f_);
}

void NmeaFileWriter::close() {
  if (f_ != nullptr) std::fclose(f_);
  f_ = nullptr;
}

}  // namespace skyray::ports
