#include "ports/sim/sim_runner.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <thread>
#include <vector>

#include "core/geo/wgs84.hpp"
#include "ports/rinex/rinex_nav_reader.hpp"
#include "ports/sim/city_builder.hpp"
#include "ports/sim/gnss_sim.hpp"
#include "ports/sim/lidar_coverage.hpp"
#include "ports/sim/lidar_sim.hpp"
#include "ports/sim/pose_sensors.hpp"
#include "ports/sim/rinex_obs_writer.hpp"
#include "ports/sim/velodyne_pcap_writer.hpp"
#include "ports/sim/xsens_stream_writer.hpp"
#include "ports/tools/rinex_ubx_stream.hpp"

#ifndef SKYRAY_SIM_DEFAULT_SHARED_DATA
#define SKYRAY_SIM_DEFAULT_SHARED_DATA "../shared/data"
#endif

namespace fs = std::filesystem;

namespace skyray::sim {
namespace {

struct GnssScenario {
  GnssTime t0;
  std::vector<std::string> nav_rel;  ///< relative to the shared data folder
  SystemMask systems = 0;
};

bool gnss_scenario(const std::string& name, GnssScenario* s) {
  if (name == "2020") {
    // UrbanNav TST 2020-06-03 F9P session start (obs TIME OF FIRST OBS 03:02:27 GPST).
    s->t0 = from_calendar(2020, 6, 3, 3, 3, 0.0);
    const std::string d = "hk-tst-2020-f9p-static/";
    s->nav_rel = {d + "hksc155c.20n", d + "hksc155d.20n", d + "hksc155c.20b",
                  d + "hksc155d.20b", d + "hksc155c.20l", d + "hksc155d.20l"};
    s->systems = system_bit(GnssSystem::kGps) | system_bit(GnssSystem::kBeidou) | system_bit(GnssSystem::kGalileo);
    return true;
  }
  if (name == "2019") {
    // UrbanNav TST 2019-04-28 M8T drive (obs from 12:44:34 GPST).
    s->t0 = from_calendar(2019, 4, 28, 12, 45, 0.0);
    const std::string d = "hk-tst-2019-m8t-drive/";
    s->nav_rel = {d + "hksc1180.19n", d + "hksc1180.19b"};
    s->systems = system_bit(GnssSystem::kGps) | system_bit(GnssSystem::kBeidou);
    return true;
  }
  return false;
}

std::string shared_dir(const SimOptions& opt) {
  if (!opt.shared_data_dir.empty()) return opt.shared_data_dir;
  if (const char* env = std::getenv("SKYRAY_SHARED_DATA"); env != nullptr && env[0] != '\0') return env;
  return SKYRAY_SIM_DEFAULT_SHARED_DATA;
}

// Tsim Sha Tsui, Hong Kong (UrbanNav TST ground truth area); road level.
Geodetic tst_origin() {
  Geodetic g;
  g.lat_rad = 22.2999154 * kDegToRad;
  g.lon_rad = 114.1777075 * kDegToRad;
  g.height_m = 3.0;
  return g;
}

bool write_nlos_csv(const std::string& path, const std::vector<GnssEpoch>& epochs) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return false;
  std::fprintf(f, "t,sat,los,delay_m,kind,block_height_m\n");
  for (const GnssEpoch& ep : epochs) {
    for (const SatEpoch& se : ep.sats) {
      if (!se.tracked) continue;
      char name[4];
      se.sat.to_rinex(name);
      const bool los = se.path.kind == PathKind::kLos;
      if (los)
        std::fprintf(f, "%.3f,%s,1,0.000,los,\n", ep.rx_time.to_seconds(), name);
      else
        std::fprintf(f, "%.3f,%s,0,%.4f,%s,%.3f\n", ep.rx_time.to_seconds(), name, se.path.delay_m,
                     path_kind_name(se.path.kind), se.path.block_height_m);
    }
  }
  return std::fclose(f) == 0;
}

/// sim/nlos_observed.csv: for every tracked NLOS signal, whether the point where
/// its direct ray is first blocked was inside the space the LiDAR observed
/// (lidar_coverage.hpp). Not part of the dataset format: an evaluation aid that
/// `skyray eval` reads when present.
bool write_nlos_observed_csv(const std::string& path, const std::vector<GnssEpoch>& epochs, const Scene& scene,
                             const VehicleRig& rig, const LidarModel& model) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return false;
  std::fprintf(f, "t,sat,observed,blocker,distance_m,height_m\n");
  QueryScratch scratch;
  scene.make_scratch(&scratch);
  const CoverageOptions opt;
  for (const GnssEpoch& ep : epochs) {
    for (const SatEpoch& se : ep.sats) {
      if (!se.tracked || se.path.kind == PathKind::kLos) continue;
      char name[4];
      se.sat.to_rinex(name);
      const bool obs = point_observed_by_lidar(scene, rig, model, ep.t_s, se.path.block_point_enu,
                                               se.path.blocker_moving, opt, &scratch);
      // blocker: the object kind; distance/height of the blocking point from the antenna (horizontal / up).
      const Eigen::Vector3d rel = se.path.block_point_enu - se.antenna_enu;
      std::fprintf(f, "%.3f,%s,%d,%s,%.2f,%.2f\n", ep.rx_time.to_seconds(), name, obs ? 1 : 0,
                   object_kind_name(se.path.blocker_kind), rel.head<2>().norm(), rel.z());
    }
  }
  return std::fclose(f) == 0;
}

/// sim/reflections.csv: for every tracked reflected signal, the true reflection
/// point minus the antenna in ENU and what reflected it (a static object's kind
/// or `bus`). Not part of the dataset format: it lets a reflector that skyray
/// found (the run's reflectors.csv) be compared with the one the signal used.
bool write_reflections_csv(const std::string& path, const std::vector<GnssEpoch>& epochs, const Scene& scene) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return false;
  std::fprintf(f, "t,sat,east_m,north_m,up_m,delay_m,reflector,reflector_id\n");
  for (const GnssEpoch& ep : epochs) {
    for (const SatEpoch& se : ep.sats) {
      if (!se.tracked || se.path.kind != PathKind::kReflected) continue;
      char name[4];
      se.sat.to_rinex(name);
      const Eigen::Vector3d rel = se.path.reflection_point - se.antenna_enu;
      const int id = se.path.reflector_id;
      const bool is_static = id >= 0 && id < static_cast<int>(scene.statics.size());
      std::fprintf(f, "%.3f,%s,%.2f,%.2f,%.2f,%.4f,%s,%d\n", ep.rx_time.to_seconds(), name, rel.x(), rel.y(), rel.z(),
                   se.path.delay_m,
                   is_static ? object_kind_name(scene.statics[static_cast<std::size_t>(id)].kind) : "bus", id);
    }
  }
  return std::fclose(f) == 0;
}

bool write_objects_csv(const std::string& path, const Scene& scene) {
  // Debug/evaluation aid: the static scene as footprints (not part of the format).
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return false;
  std::fprintf(f, "id,kind,z_bottom_m,z_top_m,footprint_enu_m\n");
  for (const ConvexPrism& p : scene.statics) {
    std::fprintf(f, "%d,%s,%.3f,%.3f,", p.id, object_kind_name(p.kind), p.z_bottom_m, p.z_top_m);
    for (std::size_t i = 0; i < p.footprint.size(); ++i)
      std::fprintf(f, "%s%.3f %.3f", i ? ";" : "", p.footprint[i].x(), p.footprint[i].y());
    std::fprintf(f, "\n");
  }
  return std::fclose(f) == 0;
}

/// Which files a dataset.yaml names: the decoded files (the main yaml) or the
/// raw sensor streams where they were written (streams/dataset.yaml, whose
/// paths lead back into the main folder through "../").
struct YamlForm {
  bool streams = false;
  std::string prefix;  ///< "" for the main yaml, "../" for streams/
};

bool write_dataset_yaml(const std::string& path, const SimOptions& opt, const std::string& lidar_name,
                        const Geodetic& origin, const std::vector<std::string>& nav_names, const VehicleRig& rig,
                        const YamlForm& form) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return false;
  const char* p = form.prefix.c_str();
  std::fprintf(f, "format: skyray-dataset/1\n");
  std::fprintf(f, "name: sim-%s-seed%llu%s%s\n", opt.preset.c_str(), static_cast<unsigned long long>(opt.seed),
               opt.cn0_model == "urban" ? "-cn0urban" : "", form.streams ? "-streams" : "");
  std::fprintf(f, "enu_origin: {lat_deg: %.7f, lon_deg: %.7f, height_m: %.3f}\n", origin.lat_rad * kRadToDeg,
               origin.lon_rad * kRadToDeg, origin.height_m);
  if (opt.gnss) {
    if (form.streams && opt.ubx) {
      std::fprintf(f, "gnss:\n  ubx: %sgnss/raw.ubx\n", p);
    } else {
      std::fprintf(f, "gnss:\n  obs: %sgnss/obs.rnx\n  nav: [", p);
      for (std::size_t i = 0; i < nav_names.size(); ++i)
        std::fprintf(f, "%s%sgnss/%s", i ? ", " : "", p, nav_names[i].c_str());
      std::fprintf(f, "]\n");
      if (opt.ubx) std::fprintf(f, "  # the same epochs and ephemerides as a u-blox log: ubx: gnss/raw.ubx (streams/dataset.yaml uses it)\n");
    }
  }
  if (opt.lidar) {
    if (form.streams && opt.pcap) {
      std::fprintf(f, "lidar:\n  pcap: %slidar/drive.pcap\n  model: %s\n", p, lidar_name.c_str());
    } else {
      std::fprintf(f, "lidar:\n  frames: %slidar/frames.csv\n", p);
      if (opt.pcap) std::fprintf(f, "  # the same scans as Velodyne packets: pcap: lidar/drive.pcap, model: %s\n", lidar_name.c_str());
    }
  }
  if (form.streams && opt.xsens) {
    std::fprintf(f, "xsens: %sahrs/mt.bin\n", p);
  } else {
    std::fprintf(f, "attitude: %sahrs/attitude.csv\n", p);
    if (opt.xsens) std::fprintf(f, "# the same attitude as an Xsens MTData2 stream: xsens: ahrs/mt.bin\n");
  }
  std::fprintf(f, "odometry: %sodom/poses.tum\n", p);
  const Eigen::Quaterniond& q = rig.q_body_lidar;
  std::fprintf(f, "extrinsics:\n  lidar_to_body: {quat_wxyz: [%.9f, %.9f, %.9f, %.9f], translation_m: [%.3f, %.3f, %.3f]}\n",
               q.w(), q.x(), q.y(), q.z(), rig.lidar_in_body_m.x(), rig.lidar_in_body_m.y(), rig.lidar_in_body_m.z());
  std::fprintf(f, "  antenna_in_body_m: [%.3f, %.3f, %.3f]\n", rig.antenna_in_body_m.x(), rig.antenna_in_body_m.y(),
               rig.antenna_in_body_m.z());
  std::fprintf(f, "truth: %struth/truth.csv\n", p);
  if (opt.gnss) std::fprintf(f, "nlos_truth: %struth/nlos.csv\n", p);
  return std::fclose(f) == 0;
}

bool simulate_lidar(const Scene& scene, const VehicleRig& rig, const LidarModel& model, const SimOptions& opt,
                    double t0_gpst_s, SimSummary* summary, std::string* err) {
  const fs::path dir = fs::path(opt.out_dir) / "lidar";
  fs::create_directories(dir / "frames");
  const int n = static_cast<int>(std::floor(opt.duration_s * model.rate_hz + 1e-9));
  std::vector<long long> counts(static_cast<std::size_t>(n), 0);
  std::atomic<int> next{0};
  std::atomic<bool> failed{false};
  VelodynePcapWriter pcap;
  if (opt.pcap && !pcap.open((dir / "drive.pcap").string(), model, t0_gpst_s)) {
    *err = "cannot write " + (dir / "drive.pcap").string();
    return false;
  }
  // The pcap is one time-ordered stream: frames are handed over in order.
  std::mutex pcap_mutex;
  std::condition_variable pcap_cv;
  int pcap_next = 0;
  auto worker = [&]() {
    QueryScratch scratch;
    scene.make_scratch(&scratch);
    LidarRawSweep raw;
    for (int k = next++; k < n; k = next++) {
      LidarFrameSpec spec;
      spec.t_start_s = k / model.rate_hz;
      spec.seed = opt.seed;
      spec.index = static_cast<std::uint64_t>(k);
      spec.noise = opt.noise;
      const std::vector<LidarPoint> pts =
          simulate_lidar_frame(scene, rig, model, spec, &scratch, opt.pcap ? &raw : nullptr);
      if (opt.pcap) {
        std::unique_lock<std::mutex> lock(pcap_mutex);
        pcap_cv.wait(lock, [&] { return pcap_next == k; });
        if (!failed && !pcap.add_sweep(raw)) failed = true;
        ++pcap_next;
        pcap_cv.notify_all();
      }
      char name[32];
      std::snprintf(name, sizeof name, "%06d.pcd", k);
      if (!write_pcd_binary((dir / "frames" / name).string(), pts)) failed = true;
      counts[static_cast<std::size_t>(k)] = static_cast<long long>(pts.size());
    }
  };
  std::vector<std::thread> pool;
  for (int i = 0; i < std::max(1, opt.threads); ++i) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  if (opt.pcap) {
    if (!pcap.close()) failed = true;
    summary->pcap_packets = pcap.packets();
  }
  if (failed) {
    *err = "cannot write PCD frames in " + (dir / "frames").string();
    return false;
  }
  std::FILE* f = std::fopen((dir / "frames.csv").string().c_str(), "w");
  if (f == nullptr) {
    *err = "cannot write " + (dir / "frames.csv").string();
    return false;
  }
  std::fprintf(f, "t,file\n");
  for (int k = 0; k < n; ++k) std::fprintf(f, "%.3f,frames/%06d.pcd\n", t0_gpst_s + k / model.rate_hz, k);
  std::fclose(f);
  summary->lidar_frames = n;
  for (long long c : counts) summary->lidar_points += c;
  return true;
}

}  // namespace

bool run_sim(const SimOptions& opt, SimSummary* summary, std::string* err) {
  const auto start = std::chrono::steady_clock::now();
  *summary = SimSummary{};
  PresetParams preset;
  if (!preset_by_name(opt.preset, &preset)) {
    *err = "unknown preset '" + opt.preset + "' (open, medium, deep, bus)";
    return false;
  }
  if (!(opt.duration_s > 0.0) || opt.duration_s > 3600.0) {
    *err = "--duration-s must be in (0, 3600]";
    return false;
  }
  if (opt.stops < 0 || opt.stops * 32.0 > opt.duration_s) {
    *err = "--stops must be >= 0 and leave 32 s of the drive per stop (20 s standing, 2 x 6 s of ramps)";
    return false;
  }
  preset.stops = opt.stops;
  LidarModel model;
  if (!lidar_model_by_name(opt.lidar_model, &model)) {
    *err = "unknown LiDAR model '" + opt.lidar_model + "' (HDL-32E, VLP-16)";
    return false;
  }
  GnssScenario gs;
  if (!gnss_scenario(opt.gnss_epoch, &gs)) {
    *err = "unknown --gnss-epoch '" + opt.gnss_epoch + "' (2020, 2019)";
    return false;
  }
  ports::NavData nav;
  std::vector<std::string> nav_names;
  if (opt.gnss) {
    for (const std::string& rel : gs.nav_rel) {
      const std::string p = shared_dir(opt) + "/" + rel;
      ports::ParseError perr;
      if (!ports::read_rinex_nav(p, &nav, &perr)) {
        *err = p + ": cannot read broadcast navigation file (" + perr.to_string() + ")";
        return false;
      }
      nav_names.push_back(fs::path(rel).filename().string());
    }
    nav.finalize();
  }

  const Geodetic origin = tst_origin();
  const VehicleRig rig = VehicleRig::standard();
  const Scene scene = build_city(preset, opt.seed, opt.duration_s);
  std::error_code ec;
  fs::create_directories(opt.out_dir, ec);
  for (const char* sub : {"ahrs", "odom", "truth", "sim"}) fs::create_directories(fs::path(opt.out_dir) / sub, ec);
  if (ec) {
    *err = opt.out_dir + ": cannot create the dataset folder (" + ec.message() + ")";
    return false;
  }
  const double t0_s = gs.t0.to_seconds();
  PoseOutputSpec ps;
  ps.t0_gpst_s = t0_s;
  ps.duration_s = opt.duration_s;
  ps.seed = opt.seed;
  ps.noise = opt.noise;
  ps.enu_origin = origin;
  const fs::path out(opt.out_dir);
  if (!write_attitude_csv((out / "ahrs/attitude.csv").string(), scene.ego, ps) ||
      !write_odometry_tum((out / "odom/poses.tum").string(), scene.ego, rig, ps) ||
      !write_truth_csv((out / "truth/truth.csv").string(), scene.ego, rig, ps) ||
      !write_lidar_truth_tum((out / "truth/lidar_poses.tum").string(), scene.ego, rig, ps) ||
      !write_objects_csv((out / "sim/objects.csv").string(), scene)) {
    *err = opt.out_dir + ": cannot write the pose/truth files";
    return false;
  }
  if (opt.xsens) {
    summary->xsens_frames = write_xsens_stream((out / "ahrs/mt.bin").string(), scene.ego, ps);
    if (summary->xsens_frames < 0) {
      *err = (out / "ahrs/mt.bin").string() + ": cannot write";
      return false;
    }
  }
  if (opt.lidar && !simulate_lidar(scene, rig, model, opt, t0_s, summary, err)) return false;

  if (opt.gnss) {
    fs::create_directories(out / "gnss", ec);
    GnssSimConfig gc;
    gc.t0 = gs.t0;
    gc.duration_s = opt.duration_s;
    gc.systems = gs.systems;
    gc.noise = opt.noise;
    gc.cn0_model = opt.cn0_model == "urban" ? GnssSimConfig::Cn0Model::kUrban : GnssSimConfig::Cn0Model::kClean;
    gc.seed = opt.seed;
    gc.enu_origin = origin;
    const std::vector<GnssEpoch> epochs = simulate_gnss(scene, rig, nav, gc);
    const Eigen::Vector3d approx = enu_to_ecef(antenna_enu(scene.ego, rig, 0.0), origin);
    if (!write_rinex_obs((out / "gnss/obs.rnx").string(), epochs, gs.systems, approx, 1.0 / gc.rate_hz) ||
        !write_nlos_csv((out / "truth/nlos.csv").string(), epochs) ||
        !write_nlos_observed_csv((out / "sim/nlos_observed.csv").string(), epochs, scene, rig, model) ||
        !write_reflections_csv((out / "sim/reflections.csv").string(), epochs, scene)) {
      *err = opt.out_dir + ": cannot write gnss/obs.rnx, truth/nlos.csv, sim/nlos_observed.csv or sim/reflections.csv";
      return false;
    }
    // The nav files the obs needs (copied into the dataset, never into the repo).
    for (std::size_t i = 0; i < gs.nav_rel.size(); ++i) {
      fs::copy_file(shared_dir(opt) + "/" + gs.nav_rel[i], out / "gnss" / nav_names[i],
                    fs::copy_options::overwrite_existing, ec);
      if (ec) {
        *err = (out / "gnss" / nav_names[i]).string() + ": cannot copy nav file (" + ec.message() + ")";
        return false;
      }
      fs::permissions(out / "gnss" / nav_names[i], fs::perms::owner_read | fs::perms::owner_write,
                      fs::perm_options::add, ec);
    }
    if (opt.ubx) {
      // The UBX log is made from obs.rnx as written (RINEX text precision), so
      // both forms of the dataset carry the same numbers; only C/N0 is
      // rounded to RAWX's whole dB-Hz.
      tools::UbxStreamWriter w;
      tools::RinexUbxStats st;
      ports::ParseError perr;
      const std::string ubx_path = (out / "gnss/raw.ubx").string();
      if (!tools::rinex_to_ubx_stream((out / "gnss/obs.rnx").string(), nav, gs.systems, -1, &w, &st, &perr)) {
        *err = perr.to_string();
        return false;
      }
      std::FILE* f = std::fopen(ubx_path.c_str(), "wb");
      const bool ok = f != nullptr && std::fwrite(w.bytes().data(), 1, w.bytes().size(), f) == w.bytes().size();
      if (f == nullptr || std::fclose(f) != 0 || !ok) {
        *err = ubx_path + ": cannot write";
        return false;
      }
      summary->ubx_bytes = static_cast<long long>(w.bytes().size());
    }
    double delay_sum = 0.0;
    summary->gnss_epochs = static_cast<int>(epochs.size());
    for (const GnssEpoch& ep : epochs)
      for (const SatEpoch& se : ep.sats) {
        ++summary->sat_epochs_visible;
        if (!se.tracked) {
          if (se.path.kind == PathKind::kBlocked) ++summary->not_tracked_blocked;
          continue;
        }
        ++summary->tracked;
        const bool nlos = se.path.kind != PathKind::kLos;
        if (se.path.kind == PathKind::kLos) ++summary->tracked_los;
        if (se.path.kind == PathKind::kReflected) ++summary->tracked_reflected;
        if (se.path.kind == PathKind::kDiffracted) ++summary->tracked_diffracted;
        if (nlos) delay_sum += se.path.delay_m;
        if (se.el_deg < 30.0) {
          ++summary->tracked_low;
          if (nlos) ++summary->tracked_low_nlos;
        }
      }
    const long long n_nlos = summary->tracked_reflected + summary->tracked_diffracted;
    summary->mean_nlos_delay_m = n_nlos > 0 ? delay_sum / static_cast<double>(n_nlos) : 0.0;
  }
  if (!write_dataset_yaml((out / "dataset.yaml").string(), opt, model.name, origin, nav_names, rig, YamlForm{})) {
    *err = (out / "dataset.yaml").string() + ": cannot write";
    return false;
  }
  const bool any_stream = (opt.pcap && opt.lidar) || (opt.ubx && opt.gnss) || opt.xsens;
  if (any_stream) {
    fs::create_directories(out / "streams", ec);
    if (ec || !write_dataset_yaml((out / "streams/dataset.yaml").string(), opt, model.name, origin, nav_names, rig,
                                  YamlForm{true, "../"})) {
      *err = (out / "streams/dataset.yaml").string() + ": cannot write";
      return false;
    }
  }
  summary->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return true;
}

std::string format_summary(const SimSummary& s) {
  char buf[1024];
  const double low_share = s.tracked_low > 0 ? 100.0 * static_cast<double>(s.tracked_low_nlos) / static_cast<double>(s.tracked_low) : 0.0;
  const double nlos_share = s.tracked > 0 ? 100.0 * static_cast<double>(s.tracked - s.tracked_los) / static_cast<double>(s.tracked) : 0.0;
  std::snprintf(buf, sizeof buf,
                "lidar_frames %d\nlidar_points %lld\npcap_packets %lld\nubx_bytes %lld\nxsens_frames %ld\ngnss_epochs %d\nsat_epochs_visible %lld\n"
                "tracked %lld\ntracked_los %lld\ntracked_reflected %lld\ntracked_diffracted %lld\n"
                "not_tracked_blocked %lld\nnlos_share_pct %.1f\ntracked_below_30deg %lld\n"
                "nlos_share_below_30deg_pct %.1f\nmean_nlos_delay_m %.2f\nwall_time_s %.1f\n",
                s.lidar_frames, s.lidar_points, s.pcap_packets, s.ubx_bytes, s.xsens_frames, s.gnss_epochs, s.sat_epochs_visible, s.tracked, s.tracked_los,
                s.tracked_reflected, s.tracked_diffracted, s.not_tracked_blocked, nlos_share, s.tracked_low, low_share,
                s.mean_nlos_delay_m, s.seconds);
  return buf;
}

}  // namespace skyray::sim
