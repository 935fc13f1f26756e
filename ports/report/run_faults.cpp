#include "ports/report/run_faults.hpp"

namespace skyray::ports {

bool EpochsCsvWriter::open(const std::string& path) {
  f_ = std::fopen(path.c_str(), "w");
  if (f_ == nullptr) return false;
  std::fprintf(f_, "t,n_sat,n_usable,map_age_s,attitude_gap_s,pose_gap_s,flags\n");
  return true;
}

void EpochsCsvWriter::write(double t_s, const EpochOutput& out) {
  if (f_ == nullptr) return;
  std::fprintf(f_, "%.3f,%d,%d,", t_s, out.n, out.n_usable);
  if (out.map_age_s >= 0.0) std::fprintf(f_, "%.3f", out.map_age_s);
  std::fprintf(f_, ",%.3f,%.3f,", out.attitude_nearest_s, out.pose_nearest_s);
  const char* sep = "";
  auto flag = [&](bool on, const char* name) {
    if (!on) return;
    std::fprintf(f_, "%s%s", sep, name);
    sep = "|";
  };
  flag(out.faults.map_stale, "map_stale");
  flag(out.faults.track_gap, "track_gap");
  flag(out.faults.few_sats, "few_sats");
  flag(!out.have_approx, "no_approx");
  std::fprintf(f_, "\n");
}

EpochsCsvWriter::~EpochsCsvWriter() {
  if (f_ != nullptr) std::fclose(f_);
}

void count_faults(const EpochOutput& out, FaultCounts* c) {
  if (out.faults.map_stale) ++c->map_stale;
  if (out.faults.track_gap) ++c->track_gap;
  if (out.faults.few_sats) ++c->few_sats;
  for (int i = 0; i < out.n; ++i) {
    const auto sys = static_cast<std::size_t>(out.sats[i].sat.sys);
    if (sys >= 8) continue;
    ++c->seen[sys];
    if (out.sats[i].cls == SatClass::kNoEphemeris) ++c->no_ephemeris[sys];
  }
}

void no_ephemeris_warnings(const FaultCounts& c, std::vector<std::string>* warnings) {
  static const char* const kNames[8] = {"?", "GPS (G)", "GLONASS (R)", "Galileo (E)", "BeiDou (C)", "QZSS (J)",
                                        "SBAS (S)", "NavIC (I)"};
  for (std::size_t s = 1; s < 8; ++s)
    if (c.seen[s] > 0 && c.no_ephemeris[s] == c.seen[s])
      warnings->push_back(std::string("gnss: no ephemeris for any ") + kNames[s] + " satellite (" +
                          std::to_string(c.seen[s]) +
                          " satellite-epochs NO_EPHEMERIS, not used): is its navigation file missing?");
}

void stream_offset_warnings(const StreamSpan& gnss, const std::vector<StreamSpan>& others, double tolerance_s,
                            std::vector<std::string>* warnings) {
  if (!gnss.set) return;
  for (const StreamSpan& s : others) {
    if (!s.set) continue;
    const double start_s = s.first_s - gnss.first_s, end_s = s.last_s - gnss.last_s;
    const bool late = start_s > tolerance_s && end_s > tolerance_s;
    const bool early = start_s < -tolerance_s && end_s < -tolerance_s;
    if (!late && !early) continue;
    char line[320];
    std::snprintf(line, sizeof line,
                  "%s: starts %+.3f s and ends %+.3f s from the GNSS epochs (%s): a time offset between streams? "
                  "(a known one: --lidar-time-offset-s)",
                  s.name.c_str(), start_s, end_s, gnss.name.c_str());
    warnings->push_back(line);
  }
}

}  // namespace skyray::ports
