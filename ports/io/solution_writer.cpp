#include "ports/io/solution_writer.hpp"

#include <cmath>

#include "core/geo/wgs84.hpp"

namespace skyray::ports {

const char* solution_status_name(Status s) {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kTooFewSatellites: return "few-sats";
    case Status::kNotFound: return "no-data";
    default: return "invalid";
  }
}

bool SolutionCsvWriter::open(const std::string& path) {
  f_ = std::fopen(path.c_str(), "w");
  if (f_ == nullptr) return false;
  std::fprintf(f_, "t,lat_deg,lon_deg,height_m,n_sat,hdop,status\n");
  return true;
}

void SolutionCsvWriter::write(const GnssTime& epoch_time, const SppSolution& sol) {
  if (f_ == nullptr) return;
  if (sol.converged) {
    const Geodetic g = ecef_to_geodetic(sol.pos_ecef_m);
    std::fprintf(f_, "%.3f,%.9f,%.9f,%.4f,%d,%.2f,%s\n", sol.time.to_seconds(), g.lat_rad * kRadToDeg,
                 g.lon_rad * kRadToDeg, g.height_m, sol.n_used, sol.dops.hdop, solution_status_name(sol.status));
  } else {
    std::fprintf(f_, "%.3f,,,,%d,,%s\n", epoch_time.to_seconds(), sol.n_used, solution_status_name(sol.status));
  }
}

void SolutionCsvWriter::close() {
  if (f_ != nullptr) std::fclose(f_);
  f_ = nullptr;
}

bool PosWriter::open(const std::string& path, const std::string& note) {
  f_ = std::fopen(path.c_str(), "w");
  if (f_ == nullptr) return false;
  std::fprintf(f_, "%% program   : skyray (%s)\n", note.c_str());
  std::fprintf(f_, "%% (lat/lon/height=WGS84/ellipsoidal,Q=5:single,ns=# of satellites)\n");
  std::fprintf(f_, "%%  GPST          latitude(deg) longitude(deg)  height(m)   Q  ns   sdn(m)   sde(m)   sdu(m)\n");
  return true;
}

void PosWriter::write(const SppSolution& sol) {
  if (f_ == nullptr || sol.status != Status::kOk) return;
  int week = 0;
  double tow = 0.0;
  sol.time.to_week_tow(&week, &tow);
  const Geodetic g = ecef_to_geodetic(sol.pos_ecef_m);
  const Eigen::Matrix3d r = ecef_to_enu_rotation(g);
  const Eigen::Matrix3d c = r * sol.pos_cov_m2 * r.transpose();
  std::fprintf(f_, "%4d %10.3f %14.9f %14.9f %10.4f %3d %3d %8.4f %8.4f %8.4f\n", week, tow, g.lat_rad * kRadToDeg,
               g.lon_rad * kRadToDeg, g.height_m, 5, sol.n_used, std::sqrt(std::fmax(c(1, 1), 0.0)),
               std::sqrt(std::fmax(c(0, 0), 0.0)), std::sqrt(std::fmax(c(2, 2), 0.0)));
}

void PosWriter::close() {
  if (f_ != nullptr) std::fclose(f_);
  f_ = nullptr;
}

}  // namespace skyray::ports
