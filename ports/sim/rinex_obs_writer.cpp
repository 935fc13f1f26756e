#include "ports/sim/rinex_obs_writer.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <string>

namespace skyray::sim {
namespace {

void header(std::FILE* f, const std::string& content, const char* label) {
  std::string c = content;
  c.resize(60, ' ');
  std::fprintf(f, "%s%-20s\n", c.c_str(), label);
}

std::string fmt(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string fmt(const char* format, ...) {
  char buf[256];
  va_list ap;
  va_start(ap, format);
  std::vsnprintf(buf, sizeof buf, format, ap);
  va_end(ap);
  return buf;
}

// SSI from C/N0 (RINEX 3.04 section 5.7: 1 <12 dB-Hz ... 9 >= 54 dB-Hz).
int ssi(double cn0) {
  const int s = static_cast<int>(std::floor(cn0 / 6.0));
  return s < 1 ? 1 : (s > 9 ? 9 : s);
}

}  // namespace

bool write_rinex_obs(const std::string& path, const std::vector<GnssEpoch>& epochs, SystemMask systems,
                     const Eigen::Vector3d& approx_ecef_m, double interval_s) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr || epochs.empty()) {
    if (f != nullptr) std::fclose(f);
    return false;
  }
  header(f, "     3.04           OBSERVATION DATA    M", "RINEX VERSION / TYPE");
  header(f, "skyray sim          skyray              20260101 000000 UTC", "PGM / RUN BY / DATE");
  header(f, "SIMULATED", "MARKER NAME");
  header(f, "NON_GEODETIC", "MARKER TYPE");
  header(f, "skyray              skyray", "OBSERVER / AGENCY");
  header(f, "0                   SIMULATED           1.0", "REC # / TYPE / VERS");
  header(f, "0                   SIMULATED       NONE", "ANT # / TYPE");
  header(f, fmt("%14.4f%14.4f%14.4f", approx_ecef_m.x(), approx_ecef_m.y(), approx_ecef_m.z()), "APPROX POSITION XYZ");
  header(f, fmt("%14.4f%14.4f%14.4f", 0.0, 0.0, 0.0), "ANTENNA: DELTA H/E/N");
  if (systems & system_bit(GnssSystem::kGps)) header(f, "G    4 C1C L1C D1C S1C", "SYS / # / OBS TYPES");
  if (systems & system_bit(GnssSystem::kGalileo)) header(f, "E    4 C1C L1C D1C S1C", "SYS / # / OBS TYPES");
  if (systems & system_bit(GnssSystem::kBeidou)) header(f, "C    4 C2I L2I D2I S2I", "SYS / # / OBS TYPES");
  header(f, "DBHZ", "SIGNAL STRENGTH UNIT");
  header(f, fmt("%10.3f", interval_s), "INTERVAL");
  int y, mo, d, h, mi;
  double s;
  to_calendar(epochs.front().rx_time, &y, &mo, &d, &h, &mi, &s);
  header(f, fmt("%6d%6d%6d%6d%6d%13.7f     GPS", y, mo, d, h, mi, s), "TIME OF FIRST OBS");
  if (systems & system_bit(GnssSystem::kGps)) header(f, "G L1C", "SYS / PHASE SHIFT");
  if (systems & system_bit(GnssSystem::kGalileo)) header(f, "E L1C", "SYS / PHASE SHIFT");
  if (systems & system_bit(GnssSystem::kBeidou)) header(f, "C L2I", "SYS / PHASE SHIFT");
  header(f, "", "END OF HEADER");
  for (const GnssEpoch& ep : epochs) {
    int n = 0;
    for (const SatEpoch& se : ep.sats) n += se.tracked ? 1 : 0;
    to_calendar(ep.rx_time, &y, &mo, &d, &h, &mi, &s);
    std::fprintf(f, "> %4d %02d %02d %02d %02d%11.7f  0%3d\n", y, mo, d, h, mi, s, n);
    for (const SatEpoch& se : ep.sats) {
      if (!se.tracked) continue;
      char name[4];
      se.sat.to_rinex(name);
      const int q = ssi(se.cn0_dbhz);
      std::fprintf(f, "%s%14.3f %d%14.3f%c%d%14.3f %d%14.3f %d\n", name, se.pr_m, q, se.cp_cyc, se.lli ? '1' : ' ', q,
                   se.dop_hz, q, se.cn0_dbhz, q);
    }
  }
  return std::fclose(f) == 0;
}

}  // namespace skyray::sim
