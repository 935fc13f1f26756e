#include "ports/report/run_outputs.hpp"

namespace skyray::ports {

bool SatsCsvWriter::open(const std::string& path) {
  f_ = std::fopen(path.c_str(), "w");
  if (f_ == nullptr) return false;
  std::fprintf(f_, "t,sat,az_deg,el_deg,cn0_dbhz,class,delay_m,weight\n");
  const std::size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
  src_ = std::fopen((dir + "sats_source.csv").c_str(), "w");
  if (src_ == nullptr) return false;
  std::fprintf(src_, "t,sat,source,reflector\n");
  return true;
}

void SatsCsvWriter::write(double t_s, const EpochOutput& out, Method m) {
  if (f_ == nullptr) return;
  for (int i = 0; i < out.n; ++i) {
    const SatVerdict& v = out.sats[i];
    char name[4];
    v.sat.to_rinex(name);
    std::fprintf(f_, "%.3f,%s,", t_s, name);
    if (v.cls == SatClass::kNoEphemeris) std::fprintf(f_, ",,");
    else std::fprintf(f_, "%.2f,%.2f,", v.azel.az_rad * kRadToDeg, v.azel.el_rad * kRadToDeg);
    std::fprintf(f_, "%.1f,%s,", v.cn0_dbhz, sat_class_name(v.cls));
    if (v.has_delay) std::fprintf(f_, "%.3f", v.delay_m);
    std::fprintf(f_, ",%.6g\n", v.weight[static_cast<int>(m)]);
    // Why a satellite is not plain LOS when the reason is not the class itself:
    // the residual tests (a flag or a clearing), a rejected correction, or the
    // unobserved-space rule (b).
    const char* src = v.residual_cleared          ? "cleared"
                      : v.residual_flagged        ? "residual"
                      : v.correction_rejected     ? "rejected_correction"
                      : v.outcome == RayOutcome::kLikelyBlocked ? "unobserved"
                                                  : nullptr;
    // A correction whose reflector is a wall extended into unobserved space (map (d)).
    const bool extended = v.cls == SatClass::kNlosCorrected && v.extended_wall;
    if (src_ != nullptr && (src != nullptr || extended))
      std::fprintf(src_, "%.3f,%s,%s,%s\n", t_s, name, src != nullptr ? src : "", extended ? "extended_wall" : "");
  }
}

void SatsCsvWriter::close() {
  if (f_ != nullptr) std::fclose(f_);
  f_ = nullptr;
  if (src_ != nullptr) std::fclose(src_);
  src_ = nullptr;
}

bool TumWriter::open(const std::string& path, const Geodetic& enu_origin) {
  origin_ = enu_origin;
  f_ = std::fopen(path.c_str(), "w");
  if (f_ == nullptr) return false;
  std::fprintf(f_, "# t east_m north_m up_m qx qy qz qw (ENU about lat %.9f lon %.9f h %.3f)\n",
               enu_origin.lat_rad * kRadToDeg, enu_origin.lon_rad * kRadToDeg, enu_origin.height_m);
  return true;
}

void TumWriter::write(const SppSolution& sol) {
  if (f_ == nullptr || sol.status != Status::kOk) return;
  const Eigen::Vector3d e = ecef_to_enu(sol.pos_ecef_m, origin_);
  std::fprintf(f_, "%.3f %.4f %.4f %.4f 0 0 0 1\n", sol.time.to_seconds(), e.x(), e.y(), e.z());
}

void TumWriter::close() {
  if (f_ != nullptr) std::fclose(f_);
  f_ = nullptr;
}

}  // namespace skyray::ports
