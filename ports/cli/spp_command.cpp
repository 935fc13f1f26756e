// skyray spp: single point positioning over a RINEX observation file.
#include "ports/cli/command_registry.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "core/geo/wgs84.hpp"
#include "core/solver/spp_solver.hpp"
#include "ports/cli/progress.hpp"
#include "ports/common/fixed_fields.hpp"
#include "ports/io/error_stats.hpp"
#include "ports/io/kml_writer.hpp"
#include "ports/io/nmea_output.hpp"
#include "ports/io/solution_writer.hpp"
#include "ports/io/track_readers.hpp"
#include "ports/rinex/rinex_nav_reader.hpp"
#include "ports/rinex/rinex_obs_reader.hpp"

namespace skyray::cli {
namespace {

int usage(const char* msg) {
  if (msg != nullptr) std::fprintf(stderr, "skyray spp: %s\n", msg);
  std::fprintf(stderr,
               "usage: skyray spp <obs.rnx> <nav>... [--systems G,C,E,R,J] [--mask-deg 15]\n"
               "                  [--weighting rtklib|gogps] [--gate rtklib|none] [--fde N]\n"
               "                  [--bds-klobuchar] [--pos out.pos] [--kml out.kml] [--nmea out.nmea] [--ecef out.csv]\n"
               "                  [--truth truth.csv | --truth-ecef x,y,z]\n"
               "                  [--reference-pos rtklib.pos] [--sats sats.csv] --out solution.csv\n");
  return 2;
}

struct Accuracy {
  std::vector<double> ours, ref;
  int truth_epochs = 0, ours_solved = 0, ref_solved = 0;
};

void print_stats_row(const char* name, const ports::ErrorStats& s, int solved, int total) {
  std::printf("| %-22s | %5d | %8.2f | %7.2f | %7.2f | %7.2f | %6.1f %% |\n", name, s.n, s.mean, s.std, s.p95, s.max,
              total > 0 ? 100.0 * solved / static_cast<double>(total) : 0.0);
}

}  // namespace

int run_spp(int argc, char** argv) {
  std::vector<std::string> positional;
  std::string out_path, pos_path, kml_path, nmea_path, ecef_path, truth_path, ref_pos_path, truth_ecef, sats_path;
  SppOptions opt;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "skyray spp: %s needs a value\n", name);
        return nullptr;
      }
      return argv[++i];
    };
    if (a == "--out") {
      const char* v = value("--out");
      if (!v) return usage(nullptr);
      out_path = v;
    } else if (a == "--pos") {
      const char* v = value("--pos");
      if (!v) return usage(nullptr);
      pos_path = v;
    } else if (a == "--sats") {
      const char* v = value("--sats");
      if (!v) return usage(nullptr);
      sats_path = v;
    } else if (a == "--ecef") {
      const char* v = value("--ecef");
      if (!v) return usage(nullptr);
      ecef_path = v;
    } else if (a == "--nmea") {
      const char* v = value("--nmea");
      if (!v) return usage(nullptr);
      nmea_path = v;
    } else if (a == "--kml") {
      const char* v = value("--kml");
      if (!v) return usage(nullptr);
      kml_path = v;
    } else if (a == "--truth") {
      const char* v = value("--truth");
      if (!v) return usage(nullptr);
      truth_path = v;
    } else if (a == "--truth-ecef") {
      const char* v = value("--truth-ecef");
      if (!v) return usage(nullptr);
      truth_ecef = v;
    } else if (a == "--reference-pos") {
      const char* v = value("--reference-pos");
      if (!v) return usage(nullptr);
      ref_pos_path = v;
    } else if (a == "--systems") {
      const char* v = value("--systems");
      if (!v || !parse_system_letters(v, &opt.systems)) return usage("--systems takes letters from G,R,E,C,J (e.g. G,C)");
    } else if (a == "--mask-deg") {
      const char* v = value("--mask-deg");
      double d = 0.0;
      if (!v || !ports::parse_real(v, &d) || d < 0.0 || d > 90.0) return usage("--mask-deg takes degrees in [0, 90]");
      opt.elevation_mask_rad = d * kDegToRad;
    } else if (a == "--weighting") {
      const char* v = value("--weighting");
      if (!v) return usage(nullptr);
      if (std::strcmp(v, "rtklib") == 0) opt.weighting = WeightingMode::kRtklib;
      else if (std::strcmp(v, "gogps") == 0) opt.weighting = WeightingMode::kGoGps;
      else return usage("--weighting is rtklib or gogps");
    } else if (a == "--gate") {
      const char* v = value("--gate");
      if (!v) return usage(nullptr);
      if (std::strcmp(v, "rtklib") == 0) opt.gate = GateMode::kRtklib;
      else if (std::strcmp(v, "none") == 0) opt.gate = GateMode::kNone;
      else return usage("--gate is rtklib or none");
    } else if (a == "--fde") {
      const char* v = value("--fde");
      long n = 0;
      if (!v || !ports::parse_int(v, &n) || n < 0 || n > 20) return usage("--fde takes a count in [0, 20]");
      opt.fde_max_exclusions = static_cast<int>(n);
    } else if (a == "--bds-klobuchar") {
      opt.bds_klobuchar = true;
    } else if (!a.empty() && a[0] == '-') {
      return usage(("unknown option " + a).c_str());
    } else {
      positional.push_back(a);
    }
  }
  if (positional.size() < 2) return usage("needs an observation file and at least one navigation file");
  if (out_path.empty()) return usage("--out is required");

  ports::ParseError err;
  ports::NavData nav;
  for (std::size_t k = 1; k < positional.size(); ++k) {
    if (!ports::read_rinex_nav(positional[k], &nav, &err)) {
      std::fprintf(stderr, "skyray spp: %s\n", err.to_string().c_str());
      return 2;
    }
  }
  nav.finalize();
  if (nav.eph.empty() && nav.geph.empty()) {
    std::fprintf(stderr, "skyray spp: %s: no ephemerides in the navigation files\n", positional[1].c_str());
    return 2;
  }
  ports::RinexObsReader reader;
  if (!reader.open(positional[0], &err)) {
    std::fprintf(stderr, "skyray spp: %s\n", err.to_string().c_str());
    return 2;
  }
  ports::SolutionCsvWriter csv;
  if (!csv.open(out_path)) {
    std::fprintf(stderr, "skyray spp: %s: cannot write\n", out_path.c_str());
    return 2;
  }
  ports::PosWriter pos;
  if (!pos_path.empty() && !pos.open(pos_path, positional[0])) {
    std::fprintf(stderr, "skyray spp: %s: cannot write\n", pos_path.c_str());
    return 2;
  }

  ports::NmeaFileWriter nmea;
  if (!nmea_path.empty() && !nmea.open(nmea_path)) {
    std::fprintf(stderr, "skyray spp: %s: cannot write\n", nmea_path.c_str());
    return 2;
  }
  ports::KmlWriter kml;
  if (!kml_path.empty() && !kml.open(kml_path, positional[0])) {
    std::fprintf(stderr, "skyray spp: %s: cannot write\n", kml_path.c_str());
    return 2;
  }
  // Full-precision ECEF (%.17g round-trips a double): cross-target bit-identity checks.
  std::FILE* ecef = nullptr;
  if (!ecef_path.empty()) {
    ecef = std::fopen(ecef_path.c_str(), "w");
    if (ecef == nullptr) {
      std::fprintf(stderr, "skyray spp: %s: cannot write\n", ecef_path.c_str());
      return 2;
    }
    std::fprintf(ecef, "t,x_m,y_m,z_m,status\n");
  }
  // Per-satellite rows at each converged fix (RTKLIB's solution-status residuals):
  // what an NLOS or C/N0 analysis of a real drive needs next to a truth track.
  std::FILE* sats = nullptr;
  if (!sats_path.empty()) {
    sats = std::fopen(sats_path.c_str(), "w");
    if (sats == nullptr) {
      std::fprintf(stderr, "skyray spp: %s: cannot write\n", sats_path.c_str());
      if (ecef != nullptr) std::fclose(ecef);
      return 2;
    }
    std::fprintf(sats, "t,sat,az_deg,el_deg,cn0_dbhz,residual_m,leverage,x_m,y_m,z_m\n");
  }
  const NavView view = nav.view();
  SppSolver solver(opt);
  auto epoch = std::make_unique<ObsEpoch>();
  auto sol = std::make_unique<SppSolution>();
  std::vector<ports::TrackPoint> ours;  // solved epochs (for the accuracy table)
  std::vector<double> ours_epoch_t;
  int epochs = 0, solved = 0;
  Progress progress("spp");
  while (true) {
    err = ports::ParseError{};
    if (!reader.next(epoch.get(), &err)) {
      if (err.set) {
        std::fprintf(stderr, "skyray spp: %s\n", err.to_string().c_str());
        return 2;
      }
      break;
    }
    ++epochs;
    // Only the selected systems take part (RTKLIB procpos filters by navsys first).
    int m = 0;
    for (int i = 0; i < epoch->n; ++i)
      if (system_bit(epoch->sats[i].sat.sys) & opt.systems) epoch->sats[m++] = epoch->sats[i];
    epoch->n = m;
    solver.solve(*epoch, view, Span<const MeasurementAdjust>(), sol.get());
    csv.write(epoch->time, *sol);
    if (ecef != nullptr && sol->converged)
      std::fprintf(ecef, "%.17g,%.17g,%.17g,%.17g,%s\n", sol->time.to_seconds(), sol->pos_ecef_m.x(), sol->pos_ecef_m.y(),
                   sol->pos_ecef_m.z(), ports::solution_status_name(sol->status));
    if (sats != nullptr && sol->converged) {
      for (int i = 0; i < epoch->n; ++i) {
        const SppSatInfo& si = sol->sats[i];
        if (si.use != SatUse::kUsed) continue;
        char name[4];
        si.sat.to_rinex(name);
        std::fprintf(sats, "%.3f,%s,%.3f,%.3f,%.1f,%.4f,%.4f,%.4f,%.4f,%.4f\n", sol->time.to_seconds(), name,
                     si.azel.az_rad * kRadToDeg, si.azel.el_rad * kRadToDeg, si.cn0_dbhz, si.residual_m, si.leverage,
                     sol->pos_ecef_m.x(), sol->pos_ecef_m.y(), sol->pos_ecef_m.z());
      }
    }
    pos.write(*sol);
    nmea.write(*sol);
    if (sol->status == Status::kOk) {
      ++solved;
      const Geodetic g = ecef_to_geodetic(sol->pos_ecef_m);
      ours.push_back({sol->time.to_seconds(), g.lat_rad * kRadToDeg, g.lon_rad * kRadToDeg, g.height_m});
      kml.add(g.lat_rad * kRadToDeg, g.lon_rad * kRadToDeg, g.height_m);
      ours_epoch_t.push_back(epoch->time.to_seconds());
    }
    progress.update(epochs);
  }
  progress.finish(epochs);
  csv.close();
  pos.close();
  kml.close();
  nmea.close();
  if (ecef != nullptr) std::fclose(ecef);
  if (sats != nullptr) std::fclose(sats);
  std::fprintf(stderr, "skyray spp: %d epochs, %d solved -> %s\n", epochs, solved, out_path.c_str());
  if (epochs == 0) {
    std::fprintf(stderr, "skyray spp: %s: no observation epochs\n", positional[0].c_str());
    return 2;
  }

  // Accuracy table against truth (and RTKLIB on the same epochs when given).
  std::vector<ports::TrackPoint> truth;
  if (!truth_ecef.empty()) {
    double xyz[3];
    std::size_t p0 = 0;
    for (int k = 0; k < 3; ++k) {
      const std::size_t p1 = truth_ecef.find(',', p0);
      if (!ports::parse_real(truth_ecef.substr(p0, p1 == std::string::npos ? std::string::npos : p1 - p0), &xyz[k]))
        return usage("--truth-ecef takes x,y,z in metres");
      p0 = p1 == std::string::npos ? truth_ecef.size() : p1 + 1;
    }
    const Geodetic g = ecef_to_geodetic(Eigen::Vector3d(xyz[0], xyz[1], xyz[2]));
    for (const auto& o : ours) truth.push_back({o.t_s, g.lat_rad * kRadToDeg, g.lon_rad * kRadToDeg, g.height_m});
  } else if (!truth_path.empty()) {
    int week = 0;
    double tow = 0.0;
    epoch->time.to_week_tow(&week, &tow);
    if (!ports::read_truth_csv(truth_path, week, &truth, &err)) {
      std::fprintf(stderr, "skyray spp: %s\n", err.to_string().c_str());
      return 2;
    }
  }
  if (!truth.empty()) {
    std::vector<ports::TrackPoint> ref;
    if (!ref_pos_path.empty() && !ports::read_rtklib_pos(ref_pos_path, &ref, nullptr, &err)) {
      std::fprintf(stderr, "skyray spp: %s\n", err.to_string().c_str());
      return 2;
    }
    const bool static_truth = !truth_ecef.empty();
    std::vector<double> e_ours, e_ref, e_ours_common, e_ref_common;
    int truth_epochs = 0;
    if (static_truth) truth_epochs = epochs;
    else {
      // epochs of the observation span that have a truth point
      truth_epochs = 0;
      ports::RinexObsReader r2;
      ports::ParseError e2;
      if (r2.open(positional[0], &e2)) {
        auto ep = std::make_unique<ObsEpoch>();
        while (r2.next(ep.get(), &e2))
          if (ports::nearest(truth, ep->time.to_seconds(), 0.5) != nullptr) ++truth_epochs;
      }
    }
    int ours_in_truth = 0, ref_in_truth = 0;
    for (const auto& o : ours) {
      const ports::TrackPoint* t = static_truth ? &truth.front() : ports::nearest(truth, o.t_s, 0.5);
      if (t == nullptr) continue;
      ++ours_in_truth;
      const double e = ports::horizontal_error_m(t->lat_deg, t->lon_deg, t->height_m, o.lat_deg, o.lon_deg, o.height_m);
      e_ours.push_back(e);
      if (!ref.empty()) {
        const ports::TrackPoint* r = ports::nearest(ref, o.t_s, 0.5);
        if (r != nullptr) {
          e_ours_common.push_back(e);
          e_ref_common.push_back(ports::horizontal_error_m(t->lat_deg, t->lon_deg, t->height_m, r->lat_deg, r->lon_deg, r->height_m));
        }
      }
    }
    for (const auto& r : ref) {
      const ports::TrackPoint* t = static_truth ? &truth.front() : ports::nearest(truth, r.t_s, 0.5);
      if (t == nullptr) continue;
      ++ref_in_truth;
      e_ref.push_back(ports::horizontal_error_m(t->lat_deg, t->lon_deg, t->height_m, r.lat_deg, r.lon_deg, r.height_m));
    }
    std::printf("| solution               | epochs | 2D mean | 2D std | 2D p95 | 2D max | avail.  |\n");
    std::printf("|------------------------|-------:|--------:|-------:|-------:|-------:|--------:|\n");
    print_stats_row("skyray (all solved)", ports::summarize(e_ours), ours_in_truth, truth_epochs);
    if (!ref.empty()) {
      print_stats_row("reference (all solved)", ports::summarize(e_ref), ref_in_truth, truth_epochs);
      print_stats_row("skyray (common epochs)", ports::summarize(e_ours_common), static_cast<int>(e_ours_common.size()), truth_epochs);
      print_stats_row("reference (common)", ports::summarize(e_ref_common), static_cast<int>(e_ref_common.size()), truth_epochs);
    }
  }
  return 0;
}

SKYRAY_REGISTER_COMMAND("spp", "spp <obs.rnx> <nav>... [--systems G,C,E,R,J] [--mask-deg 15] [--weighting rtklib|gogps] [--gate rtklib|none] --out solution.csv", run_spp);

}  // namespace skyray::cli
