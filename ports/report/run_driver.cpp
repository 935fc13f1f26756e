#include "ports/report/run_driver.hpp"

#include <algorithm>
#include <cmath>
#include <sys/stat.h>

#include <chrono>
#include <cstdio>
#include <memory>

#include "core/pipeline/nlos_pipeline.hpp"
#include "ports/dataset/dataset_config.hpp"
#include "ports/io/kml_writer.hpp"
#include "ports/io/nmea_output.hpp"
#include "ports/io/solution_writer.hpp"
#include "ports/io/track_readers.hpp"
#include "ports/lidar_io/builtin_odometry.hpp"
#include "ports/lidar_io/sensor_track_readers.hpp"
#include "ports/report/run_faults.hpp"
#include "ports/report/run_inputs.hpp"
#include "ports/report/map_outputs.hpp"
#include "ports/report/run_outputs.hpp"

namespace skyray::ports {
namespace {

constexpr double kFrameEpochSlack_s = 0.5e-3;

struct MethodFiles {
  SolutionCsvWriter csv;
  NmeaFileWriter nmea;
  PosWriter pos;
  KmlWriter kml;
  TumWriter tum;
};

bool fail_with(std::string* err, const ParseError& e) {
  *err = e.to_string();
  return false;
}

/// Oracle labels of one epoch from sorted nlos.csv rows (time within 0.5 s).
/// correct_delays: a blocked row with a true delay removes it from every
/// pseudorange of the satellite, which then counts as clear (the delay oracle).
void oracle_labels(const std::vector<NlosTruthRow>& rows, std::size_t* cursor, bool correct_delays, ObsEpoch* ep,
                   OracleLabel* labels) {
  const double t = ep->time.to_seconds();
  while (*cursor < rows.size() && rows[*cursor].t_s < t - 0.5) ++*cursor;
  const NlosTruthRow* match[kMaxObsPerEpoch] = {};
  for (std::size_t k = *cursor; k < rows.size() && rows[k].t_s <= t + 0.5; ++k)
    for (int i = 0; i < ep->n; ++i)
      if (rows[k].sat == ep->sats[i].sat && rows[k].los >= 0) match[i] = &rows[k];  // the last row wins
  for (int i = 0; i < ep->n; ++i) {
    const NlosTruthRow* row = match[i];
    labels[i] = row == nullptr ? OracleLabel::kUnknown : row->los == 1 ? OracleLabel::kClear : OracleLabel::kBlocked;
    if (row != nullptr && correct_delays && row->los == 0 && row->has_delay && std::isfinite(row->delay_m) &&
        row->delay_m > 0.0) {
      for (SignalObs& s : ep->sats[i].sig)
        if (s.pr_m != 0.0) s.pr_m -= row->delay_m;
      labels[i] = OracleLabel::kClear;
    }
  }
}

/// --odometry builtin: every sweep through core/registration before the epoch
/// loop (each pose depends only on earlier sweeps, so this equals an online
/// run); the track is also written to <run-dir>/odometry_builtin.tum.
bool builtin_odometry_track(const DatasetConfig& cfg, const std::vector<TimedPose>& attitude, const std::string& out_dir,
                            RunSummary* summary, std::vector<TimedPose>* track, std::string* err) {
  const auto& q = cfg.extrinsics.lidar_to_body_quat_wxyz;
  std::vector<BuiltinOdometryFrame> recs;
  BuiltinOdometryStats st;
  ParseError pe;
  LidarInput sweeps;  // a second pass over the same LiDAR input (its warnings come from the main pass)
  std::vector<std::string> ignored;
  if (!sweeps.open(cfg, &ignored, &pe)) return fail_with(err, pe);
  const SweepSource next = [&sweeps](double* t_s, std::vector<LidarPoint>* points, std::vector<float>* times,
                                     ParseError* e) { return sweeps.next(t_s, points, e, times); };
  if (!compute_builtin_odometry(next, attitude, Eigen::Quaterniond(q[0], q[1], q[2], q[3]), RegistrationParams(), &recs,
                                &st, &pe))
    return fail_with(err, pe);
  *track = poses_of(recs);
  summary->builtin_odometry = true;
  summary->registration_degenerate = st.degenerate;
  summary->registration_too_few = st.too_few_points;
  summary->registration_no_ground = st.no_ground;
  summary->registration_cpu_s = st.registration_cpu_s;
  mkdir(out_dir.c_str(), 0755);
  if (std::FILE* f = std::fopen((out_dir + "/odometry_builtin.tum").c_str(), "w")) {
    for (const TimedPose& p : *track)
      std::fprintf(f, "%.3f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", p.t_s, p.t_m.x(), p.t_m.y(), p.t_m.z(), p.q.x(),
                   p.q.y(), p.q.z(), p.q.w());
    std::fclose(f);
  }
  return true;
}

}  // namespace

bool run_dataset(const RunOptions& opt, RunSummary* summary, std::string* err) {
  const auto t0 = std::chrono::steady_clock::now();
  *summary = RunSummary();
  ParseError pe;
  DatasetConfig cfg;
  if (!load_dataset_config(opt.dataset_dir, false, &cfg, &pe)) return fail_with(err, pe);
  if (cfg.lidar_frames.empty() && cfg.lidar_pcap.empty()) {
    *err = cfg.root + "/dataset.yaml: field 'lidar': skyray run needs LiDAR frames (lidar.frames or lidar.pcap)";
    return false;
  }
  if (cfg.attitude.empty() && cfg.xsens.empty()) {
    *err = cfg.root + "/dataset.yaml: field 'attitude': required (attitude or xsens)";
    return false;
  }
  const bool builtin = opt.odometry == OdometrySource::kBuiltin ||
                       (opt.odometry == OdometrySource::kAuto && cfg.odometry.empty());
  if (!builtin && cfg.odometry.empty()) {
    *err = cfg.root + "/dataset.yaml: field 'odometry': --odometry file needs it (or use --odometry builtin)";
    return false;
  }
  NavData nav;
  GnssInput gnss;
  LidarInput lidar;
  std::vector<TimedPose> attitude, odometry;
  if (!gnss.open(cfg, &nav, &summary->input_warnings, &pe) ||
      !lidar.open(cfg, &summary->input_warnings, &pe) ||
      !load_attitude(cfg, &attitude, &summary->input_warnings, &pe) ||
      (!builtin && !read_poses_tum(cfg.odometry, &odometry, &pe)))
    return fail_with(err, pe);
  if (builtin && !builtin_odometry_track(cfg, attitude, opt.out_dir, summary, &odometry, err)) return false;
  std::vector<NlosTruthRow> oracle;
  if (!opt.nlos_oracle.empty() && !read_nlos_csv(opt.nlos_oracle, &oracle, &pe)) return fail_with(err, pe);

  PipelineSensors sensors;
  sensors.odometry = Span<const TimedPose>(odometry.data(), odometry.size());
  sensors.attitude = Span<const TimedPose>(attitude.data(), attitude.size());
  const auto& ex = cfg.extrinsics;
  sensors.q_body_lidar = Eigen::Quaterniond(ex.lidar_to_body_quat_wxyz[0], ex.lidar_to_body_quat_wxyz[1],
                                            ex.lidar_to_body_quat_wxyz[2], ex.lidar_to_body_quat_wxyz[3]);
  sensors.lidar_in_body_m = Eigen::Vector3d(ex.lidar_in_body_m[0], ex.lidar_in_body_m[1], ex.lidar_in_body_m[2]);
  sensors.antenna_in_body_m =
      Eigen::Vector3d(ex.antenna_in_body_m[0], ex.antenna_in_body_m[1], ex.antenna_in_body_m[2]);

  MapArena arena(opt.capacity);
  summary->map_bytes = arena.bytes();
  auto pipeline = std::make_unique<NlosPipeline>();
  const Status st = pipeline->init(opt.params, arena.view(), sensors);
  if (st != Status::kOk) {
    const char* why = pipeline_params_problem(opt.params);
    *err = std::string("pipeline parameters rejected: ") + (why != nullptr ? why : to_string(st));
    return false;
  }
  summary->voxel_slots = pipeline->map().grid().capacity();
  summary->brick_slots = pipeline->map().grid().brick_capacity();

  mkdir(opt.out_dir.c_str(), 0755);
  // ENU origin of the .tum tracks: dataset.yaml, else the first truth point, else the first fix.
  bool have_origin = false;
  Geodetic origin;
  if (cfg.enu_origin) {
    origin = Geodetic{cfg.enu_origin->lat_deg * kDegToRad, cfg.enu_origin->lon_deg * kDegToRad,
                      cfg.enu_origin->height_m};
    have_origin = true;
  } else if (!cfg.truth.empty()) {
    std::vector<TrackPoint> truth;
    ParseError te;
    if (read_truth_csv(cfg.truth, 0, &truth, &te) && !truth.empty()) {
      origin = Geodetic{truth[0].lat_deg * kDegToRad, truth[0].lon_deg * kDegToRad, truth[0].height_m};
      have_origin = true;
    }
  }
  MethodFiles files[kNumMethods];
  for (int m = 0; m < kNumMethods; ++m) {
    if (!opt.methods[m]) continue;
    const std::string base = opt.out_dir + "/" + method_name(static_cast<Method>(m));
    if (!files[m].csv.open(base + ".csv") || !files[m].nmea.open(base + ".nmea") ||
        !files[m].pos.open(base + ".pos", gnss.file()) || !files[m].kml.open(base + ".kml", cfg.name)) {
      *err = base + ".*: cannot write";
      return false;
    }
  }
  SatsCsvWriter sats;
  EpochsCsvWriter epochs_csv;
  ReflectorsCsvWriter reflectors;
  MapTopWriter map_top;
  if (!sats.open(opt.out_dir + "/sats.csv") || !epochs_csv.open(opt.out_dir + "/epochs.csv") ||
      !reflectors.open(opt.out_dir + "/reflectors.csv") || !map_top.open(opt.out_dir + "/map_top.csv")) {
    *err = opt.out_dir + "/sats.csv, epochs.csv, reflectors.csv, map_top.csv: cannot write";
    return false;
  }
  FaultCounts faults;
  StreamSpan gnss_span{gnss.file(), false, 0.0, 0.0};
  std::vector<StreamSpan> spans(2);
  spans[0].name = cfg.lidar_pcap.empty() ? cfg.lidar_frames : cfg.lidar_pcap;
  spans[1].name = cfg.xsens.empty() ? cfg.attitude : cfg.xsens;
  if (!attitude.empty()) spans[1] = StreamSpan{spans[1].name, true, attitude.front().t_s, attitude.back().t_s};

  auto epoch = std::make_unique<ObsEpoch>();
  auto out = std::make_unique<EpochOutput>();
  std::vector<LidarPoint> points;
  std::vector<float> point_times;  // firing times, where the input has them (motion compensation)
  std::vector<OracleLabel> labels(kMaxObsPerEpoch);
  std::size_t oracle_cursor = 0;
  const NavView view = nav.view();
  bool tum_open = false;
  while (true) {
    pe = ParseError();
    if (!gnss.next(epoch.get(), &pe)) {
      if (pe.set) return fail_with(err, pe);
      break;
    }
    const double t = epoch->time.to_seconds();
    if (!gnss_span.set) gnss_span.first_s = t;
    gnss_span.set = true;
    gnss_span.last_s = t;
    // Step 1: every LiDAR frame up to the epoch enters the window. The slack
    // is half of frames.csv's 1 ms resolution: a frame whose first firing is
    // stamped from packets a few microseconds after the epoch (a sweep that
    // starts on the epoch) is the same frame a frames.csv row puts at the
    // epoch, and must join the same epoch in both forms of the dataset.
    double frame_t = 0.0;
    while (lidar.peek(&frame_t) && frame_t - opt.lidar_time_offset_s <= t + kFrameEpochSlack_s) {
      if (!lidar.next(&frame_t, &points, &pe, &point_times)) return fail_with(err, pe);
      if (!spans[0].set) spans[0].first_s = frame_t;
      spans[0].set = true;
      spans[0].last_s = frame_t;
      frame_t -= opt.lidar_time_offset_s;
      double extrap = 0.0;
      const InsertReport r =
          pipeline->insert_frame(frame_t, Span<const LidarPoint>(points.data(), points.size()), &extrap,
                                 Span<const float>(point_times.data(), point_times.size()));
      if (r.status == Status::kOk || r.status == Status::kCapacityExceeded) {
        ++summary->frames_inserted;
        if (r.motion_compensated) ++summary->frames_motion_compensated;
        summary->points_bad_time += r.bad_time;
      } else if (r.status == Status::kNotFound) {
        ++summary->frames_without_pose;
      } else {
        ++summary->frames_refused;
      }
      const VoxelGrid& grid = pipeline->map().grid();
      summary->peak_voxels = std::max(summary->peak_voxels, grid.stats().occupied_voxels);
      summary->peak_bricks = std::max(summary->peak_bricks, grid.occupied_bricks());
      if (extrap > opt.params.max_extrapolation_s) ++summary->extrapolation_warnings;
    }
    Span<const OracleLabel> lab;
    if (!oracle.empty()) {
      oracle_labels(oracle, &oracle_cursor, opt.oracle_corrects_delays, epoch.get(), labels.data());
      lab = Span<const OracleLabel>(labels.data(), static_cast<std::size_t>(epoch->n));
    }
    pipeline->process_epoch(*epoch, view, lab, out.get());
    ++summary->epochs;
    if (out->extrapolation_warning) ++summary->extrapolation_warnings;
    count_faults(*out, &faults);
    epochs_csv.write(t, *out);
    for (int i = 0; i < out->n; ++i) {
      const SatClass c = out->sats[i].cls;
      if (c == SatClass::kBelowMask || c == SatClass::kNoEphemeris) continue;
      ++summary->sats_classified;
      if (is_nlos(c)) ++summary->nlos;
      if (c == SatClass::kNlosCorrected) ++summary->corrected;
      if (c == SatClass::kLosDefault) ++summary->los_default;
    }
    sats.write(t, *out, Method::kCrWls);
    reflectors.write(t, *out);
    map_top.maybe_write(t, *out, pipeline->map());
    for (int m = 0; m < kNumMethods; ++m) {
      if (!opt.methods[m]) continue;
      const SppSolution& sol = out->sol[m];
      if (!have_origin && sol.status == Status::kOk) {
        origin = ecef_to_geodetic(sol.pos_ecef_m);
        have_origin = true;
      }
      if (have_origin && !tum_open) {
        for (int k = 0; k < kNumMethods; ++k)
          if (opt.methods[k] &&
              !files[k].tum.open(opt.out_dir + "/" + method_name(static_cast<Method>(k)) + ".tum", origin)) {
            *err = opt.out_dir + ": cannot write .tum";
            return false;
          }
        tum_open = true;
      }
      files[m].csv.write(epoch->time, sol);
      files[m].nmea.write(sol);
      files[m].pos.write(sol);
      files[m].tum.write(sol);
      if (sol.status == Status::kOk) {
        ++summary->solved[m];
        const Geodetic g = ecef_to_geodetic(sol.pos_ecef_m);
        files[m].kml.add(g.lat_rad * kRadToDeg, g.lon_rad * kRadToDeg, g.height_m);
      }
    }
  }
  lidar.collect_warnings(&summary->input_warnings);
  // Frames after the last epoch were never needed; their times still tell
  // whether the LiDAR span is shifted against the GNSS span.
  double frame_t = 0.0;
  while (lidar.peek(&frame_t)) {
    if (!spans[0].set) spans[0].first_s = frame_t;
    spans[0].set = true;
    spans[0].last_s = frame_t;
    if (!lidar.skip()) break;
  }
  // The spans compare raw stream times; a configured offset is taken off the LiDAR's.
  if (spans[0].set) {
    spans[0].first_s -= opt.lidar_time_offset_s;
    spans[0].last_s -= opt.lidar_time_offset_s;
  }
  stream_offset_warnings(gnss_span, spans, opt.stream_offset_tolerance_s, &summary->input_warnings);
  no_ephemeris_warnings(faults, &summary->input_warnings);
  summary->epochs_map_stale = faults.map_stale;
  summary->epochs_track_gap = faults.track_gap;
  summary->epochs_few_sats = faults.few_sats;
  for (long long n : faults.no_ephemeris) summary->no_ephemeris += n;
  if (summary->epochs == 0) {
    *err = gnss.file() + ": no observation epochs";
    return false;
  }
  summary->points_truncated = pipeline->map().stats().points_truncated;
  summary->points_refused = pipeline->map().stats().points_refused;
  summary->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return true;
}

}  // namespace skyray::ports
