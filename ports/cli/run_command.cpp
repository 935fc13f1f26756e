// skyray run: a dataset folder through the 3D-LiDAR-aided pipeline, four methods
// from one pass (docs/cli.md; library: ports/report/run_driver.hpp).
#ifdef SKYRAY_HAVE_PIPELINE  // host builds with yaml-cpp (ports/lidar_io, ports/report)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "core/pipeline/method_adjust.hpp"
#include "ports/cli/command_registry.hpp"
#include "ports/lidar_io/pipeline_config.hpp"
#include "ports/report/run_driver.hpp"

namespace skyray::cli {
namespace {

int run_usage(const char* msg) {
  if (msg != nullptr) std::fprintf(stderr, "skyray run: %s\n", msg);
  std::fprintf(stderr,
               "usage: skyray run <dataset-dir> [--methods all|wls,wls-ne,r-wls,cr-wls] [--odometry file|builtin]\n"
               "                  [--mode skyray|paper] [--nlos-oracle nlos.csv [--nlos-oracle-delays]] [--config params.yaml] --out <run-dir>\n"
               "                  [--lidar-time-offset-s S] [--prior-offset-m E,N,U]   (faults, experiments)\n");
  return 2;
}

bool parse_methods(const std::string& s, bool methods[4]) {
  if (s == "all") {
    for (int m = 0; m < 4; ++m) methods[m] = true;
    return true;
  }
  for (int m = 0; m < 4; ++m) methods[m] = false;
  std::size_t p = 0;
  while (p <= s.size()) {
    const std::size_t q = s.find(',', p);
    const std::string w = s.substr(p, q == std::string::npos ? std::string::npos : q - p);
    bool known = false;
    for (int m = 0; m < 4; ++m)
      if (w == method_name(static_cast<Method>(m))) methods[m] = known = true;
    if (!known) return false;
    if (q == std::string::npos) break;
    p = q + 1;
  }
  return true;
}

bool parse_number(const char* s, double* v) {
  char* end = nullptr;
  *v = std::strtod(s, &end);
  return end != s && *end == '\0' && std::isfinite(*v);
}

/// "E,N,U" (metres) for --prior-offset-m.
bool parse_enu(const std::string& s, double enu[3]) {
  std::size_t p = 0;
  for (int k = 0; k < 3; ++k) {
    const std::size_t q = s.find(',', p);
    if ((k < 2) != (q != std::string::npos)) return false;
    if (!parse_number(s.substr(p, q == std::string::npos ? std::string::npos : q - p).c_str(), &enu[k])) return false;
    p = q + 1;
  }
  return true;
}

}  // namespace

int run_run(int argc, char** argv) {
  ports::RunOptions opt;
  std::string mode = "skyray", config, methods = "all", prior_offset;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--out" && has_value) opt.out_dir = argv[++i];
    else if (a == "--mode" && has_value) mode = argv[++i];
    else if (a == "--methods" && has_value) methods = argv[++i];
    else if (a == "--nlos-oracle" && has_value) opt.nlos_oracle = argv[++i];
    else if (a == "--nlos-oracle-delays") opt.oracle_corrects_delays = true;
    else if (a == "--config" && has_value) config = argv[++i];
    else if (a == "--lidar-time-offset-s" && has_value) {
      if (!parse_number(argv[++i], &opt.lidar_time_offset_s)) return run_usage("--lidar-time-offset-s takes seconds");
    } else if (a == "--prior-offset-m" && has_value) prior_offset = argv[++i];
    else if (a == "--odometry" && has_value) {
      const char* v = argv[++i];
      if (std::strcmp(v, "file") == 0) opt.odometry = ports::OdometrySource::kFile;
      else if (std::strcmp(v, "builtin") == 0) opt.odometry = ports::OdometrySource::kBuiltin;
      else return run_usage("--odometry is file or builtin");
    } else if (!a.empty() && a[0] == '-') return run_usage(("unknown option or missing value: " + a).c_str());
    else if (opt.dataset_dir.empty()) opt.dataset_dir = a;
    else return run_usage("one dataset folder only");
  }
  if (opt.dataset_dir.empty()) return run_usage("needs a dataset folder");
  if (opt.oracle_corrects_delays && opt.nlos_oracle.empty()) return run_usage("--nlos-oracle-delays needs --nlos-oracle");
  if (opt.out_dir.empty()) return run_usage("--out is required");
  if (mode == "paper") opt.params = PipelineParams::paper_mode();
  else if (mode == "skyray") opt.params = PipelineParams::skyray_mode();
  else return run_usage("--mode is skyray or paper");
  if (!parse_methods(methods, opt.methods)) return run_usage("--methods is all or a list of wls,wls-ne,r-wls,cr-wls");
  if (!config.empty()) {
    ports::ParseError pe;
    if (!ports::load_pipeline_config(config, &opt.params, &opt.capacity, &pe)) {
      std::fprintf(stderr, "skyray run: %s\n", pe.to_string().c_str());
      return 2;
    }
  }
  if (!prior_offset.empty() && !parse_enu(prior_offset, opt.params.approx_offset_enu_m))
    return run_usage("--prior-offset-m takes E,N,U in metres");
  ports::RunSummary s;
  std::string err;
  const bool ok = ports::run_dataset(opt, &s, &err);
  for (const std::string& w : s.input_warnings) std::fprintf(stderr, "skyray run: warning: %s\n", w.c_str());
  if (!ok) {
    std::fprintf(stderr, "skyray run: %s\n", err.c_str());
    return 2;
  }
  std::fprintf(stderr, "skyray run: %d epochs, %d frames, %lld sats classified (%lld NLOS, %lld corrected, %lld LOS by default), "
               "map %.1f MB, %.1f s -> %s\n",
               s.epochs, s.frames_inserted, s.sats_classified, s.nlos, s.corrected, s.los_default,
               static_cast<double>(s.map_bytes) / 1e6, s.seconds, opt.out_dir.c_str());
  for (int m = 0; m < 4; ++m)
    if (opt.methods[m]) std::fprintf(stderr, "  %-7s solved %d/%d\n", method_name(static_cast<Method>(m)), s.solved[m], s.epochs);
  std::fprintf(stderr, "skyray run: map tables at peak: %u/%u voxel slots, %u/%u brick slots\n", s.peak_voxels,
               s.voxel_slots, s.peak_bricks, s.brick_slots);
  if (s.points_truncated + s.points_refused > 0)
    std::fprintf(stderr, "skyray run: warning: map capacity: %llu points did not fit their frame slot, %llu were refused "
                 "by the full grid (raise capacity: in params.yaml)\n",
                 static_cast<unsigned long long>(s.points_truncated), static_cast<unsigned long long>(s.points_refused));
  if (s.builtin_odometry)
    std::fprintf(stderr, "skyray run: built-in odometry: %d frames, %.1f ms CPU per frame, %d degenerate, %d too few points, %d without ground\n",
                 s.frames_inserted, s.frames_inserted > 0 ? 1e3 * s.registration_cpu_s / s.frames_inserted : 0.0,
                 s.registration_degenerate, s.registration_too_few, s.registration_no_ground);
  if (s.epochs_map_stale > 0)
    std::fprintf(stderr, "skyray run: warning: %d epochs not classified: map stale (no LiDAR frame for more than %.2f s)\n",
                 s.epochs_map_stale, opt.params.max_map_age_s);
  if (s.epochs_track_gap > 0)
    std::fprintf(stderr, "skyray run: warning: %d epochs not classified: attitude or pose more than %.2f s from any sample\n",
                 s.epochs_track_gap, opt.params.max_extrapolation_s);
  std::fprintf(stderr, "skyray run: %d of %d frames motion-compensated with their firing times%s\n",
               s.frames_motion_compensated, s.frames_inserted,
               s.frames_motion_compensated < s.frames_inserted ? " (the rest rigid: no times in the input, or no odometry motion)" : "");
  if (s.frames_refused > 0)
    std::fprintf(stderr, "skyray run: warning: %d LiDAR frames refused by the map (pose or firing times unusable)\n",
                 s.frames_refused);
  if (s.points_bad_time > 0)
    std::fprintf(stderr, "skyray run: warning: %lld LiDAR returns dropped: firing time NaN or beyond %.2f s\n",
                 s.points_bad_time, opt.params.map.max_point_time_s);
  if (s.frames_without_pose > 0)
    std::fprintf(stderr, "skyray run: warning: %d LiDAR frames not inserted: more than %.2f s from any odometry pose\n",
                 s.frames_without_pose, opt.params.max_extrapolation_s);
  if (s.epochs_few_sats > 0)
    std::fprintf(stderr, "skyray run: warning: %d epochs with fewer than %d usable satellites (no redundancy)\n",
                 s.epochs_few_sats, opt.params.min_redundant_sats);
  if (s.extrapolation_warnings > 0)
    std::fprintf(stderr, "skyray run: warning: %d times attitude/pose were extrapolated more than %.2f s\n",
                 s.extrapolation_warnings, opt.params.max_extrapolation_s);
  return 0;
}

SKYRAY_REGISTER_COMMAND("run", "run <dataset-dir> [--methods all|wls,wls-ne,r-wls,cr-wls] [--odometry file|builtin] [--mode skyray|paper] [--nlos-oracle nlos.csv [--nlos-oracle-delays]] [--config params.yaml] [--lidar-time-offset-s S] [--prior-offset-m E,N,U] --out <run-dir>", run_run);

}  // namespace skyray::cli
#endif
