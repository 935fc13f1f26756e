// Simulator checks that need the real Hong Kong broadcast ephemerides
// (../shared/data/hk-tst-2020-f9p-static): RTKLIB SPP on the noise-free open
// preset, NLOS labels of a real-ephemeris deep drive against the brute-force
// oracle, the deep preset being hard, and determinism including GNSS.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/time/gnss_time.hpp"
#include "ports/dataset/dataset_config.hpp"
#include "ports/io/track_readers.hpp"
#include "ports/rinex/rinex_nav_reader.hpp"
#include "ports/rinex/rinex_obs_reader.hpp"
#include "ports/sim/city_builder.hpp"
#include "ports/sim/gnss_sim.hpp"
#include "ports/sim/rtklib_check.hpp"
#include "ports/sim/sim_runner.hpp"
#include "tests/unit/sim/scratch_dir.hpp"
#include "tests/common/test_data.hpp"
#include "tests/unit/sim/brute_force_visibility.hpp"

namespace fs = std::filesystem;

namespace skyray::sim {
namespace {

SimOptions gnss_only(const std::string& preset, double duration_s, bool noise, const fs::path& out) {
  SimOptions o;
  o.preset = preset;
  o.seed = 7;
  o.duration_s = duration_s;
  o.noise = noise;
  o.lidar = false;
  o.out_dir = out.string();
  o.shared_data_dir = skyray::test::shared_data_dir();
  return o;
}

TEST(SimRealData, OpenNoiseFreeRtklibSppWithinHalfMetreEveryEpoch) {
  const fs::path out = test::scratch_path("skyray_sim_open");
  fs::remove_all(out);
  SimSummary s;
  std::string err;
  ASSERT_TRUE(run_sim(gnss_only("open", 120.0, false, out), &s, &err)) << err;
  EXPECT_EQ(s.tracked, s.tracked_los);  // open sky: nothing blocks
  EXPECT_GT(s.tracked, 121 * 20);       // GPS+BDS+GAL over Hong Kong: > 20 per epoch
  RtklibCheck c;
  ASSERT_TRUE(run_rtklib_check(out.string(), 15.0, &c, &err)) << err;
  std::printf("%s", format_rtklib_check(c).c_str());
  EXPECT_EQ(c.epochs_obs, 121);
  EXPECT_EQ(c.epochs_solved, 121);
  EXPECT_EQ(c.epochs_compared, 121);
  EXPECT_LT(c.max_3d_m, 0.5);
  fs::remove_all(out);
}

TEST(SimRealData, DeepPresetIsHard) {
  const fs::path out = test::scratch_path("skyray_sim_deep");
  fs::remove_all(out);
  SimSummary s;
  std::string err;
  ASSERT_TRUE(run_sim(gnss_only("deep", 300.0, true, out), &s, &err)) << err;
  std::printf("%s", format_summary(s).c_str());
  ASSERT_GT(s.tracked_low, 50);
  EXPECT_GE(static_cast<double>(s.tracked_low_nlos), 0.30 * static_cast<double>(s.tracked_low));
  RtklibCheck c;
  ASSERT_TRUE(run_rtklib_check(out.string(), 15.0, &c, &err)) << err;
  std::printf("%s", format_rtklib_check(c).c_str());
  ASSERT_GT(c.epochs_compared, 30);
  EXPECT_GE(c.mean_2d_m, 10.0);
  fs::remove_all(out);
}

// Every satellite-epoch of a real-ephemeris deep drive, re-derived by the oracle.
TEST(SimRealData, DeepDriveLabelsMatchBruteForceOnEverySatelliteEpoch) {
  PresetParams preset;
  ASSERT_TRUE(preset_by_name("deep", &preset));
  const double duration = 120.0;
  const Scene scene = build_city(preset, 21, duration);
  ports::NavData nav;
  ports::ParseError perr;
  for (const char* f : {"hksc155c.20n", "hksc155d.20n", "hksc155c.20b", "hksc155d.20b", "hksc155c.20l", "hksc155d.20l"})
    ASSERT_TRUE(ports::read_rinex_nav(skyray::test::shared_data(std::string("hk-tst-2020-f9p-static/") + f), &nav, &perr))
        << perr.to_string();
  nav.finalize();
  GnssSimConfig cfg;
  cfg.t0 = from_calendar(2020, 6, 3, 3, 3, 0.0);
  cfg.duration_s = duration;
  cfg.systems = system_bit(GnssSystem::kGps) | system_bit(GnssSystem::kBeidou) | system_bit(GnssSystem::kGalileo);
  cfg.seed = 21;
  cfg.enu_origin.lat_rad = 22.2999154 * kDegToRad;
  cfg.enu_origin.lon_rad = 114.1777075 * kDegToRad;
  cfg.enu_origin.height_m = 3.0;
  const std::vector<GnssEpoch> epochs = simulate_gnss(scene, VehicleRig::standard(), nav, cfg);
  ASSERT_EQ(epochs.size(), 121u);
  const SignalPathOptions opt;
  int compared = 0, nlos = 0, mismatches = 0;
  for (const GnssEpoch& ep : epochs) {
    const std::vector<ConvexPrism> buses = scene.buses_at(ep.t_s);
    for (const SatEpoch& se : ep.sats) {
      const test::BruteForceResult bf = test::brute_force_trace(scene.statics, buses, se.antenna_enu, se.sat_enu,
                                                                opt.reflector_radius_m, opt.diffraction_edge_m);
      ++compared;
      bool ok = static_cast<int>(se.path.kind) == bf.kind;
      if (ok && (se.path.kind == PathKind::kReflected || se.path.kind == PathKind::kDiffracted)) {
        ++nlos;
        ok = std::fabs(se.path.delay_m - bf.delay_m) < 1e-3;
        const Eigen::Vector3d& r = se.path.reflection_point;
        EXPECT_NEAR(se.path.delay_m,
                    (se.sat_enu - r).norm() + (r - se.antenna_enu).norm() - (se.sat_enu - se.antenna_enu).norm(), 1e-3);
      }
      if (!ok) {
        ++mismatches;
        ADD_FAILURE() << "t=" << ep.t_s << " sat " << static_cast<int>(se.sat.sys) << "/" << int(se.sat.prn)
                      << " sim " << static_cast<int>(se.path.kind) << " " << se.path.delay_m << " brute " << bf.kind
                      << " " << bf.delay_m;
      }
    }
  }
  std::printf("satellite-epochs compared %d, NLOS %d, mismatches %d\n", compared, nlos, mismatches);
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(compared, 121 * 25);
  EXPECT_GT(nlos, 100);
}

std::map<std::string, std::string> tree(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    out[fs::relative(e.path(), dir).string()] = ss.str();
  }
  return out;
}

TEST(SimRealData, GnssOutputIsDeterministic) {
  const fs::path base = test::scratch_path("skyray_sim_det_gnss");
  fs::remove_all(base);
  SimSummary s;
  std::string err;
  ASSERT_TRUE(run_sim(gnss_only("medium", 20.0, true, base / "a"), &s, &err)) << err;
  ASSERT_TRUE(run_sim(gnss_only("medium", 20.0, true, base / "b"), &s, &err)) << err;
  SimOptions other = gnss_only("medium", 20.0, true, base / "c");
  other.seed = 8;
  ASSERT_TRUE(run_sim(other, &s, &err)) << err;
  const auto a = tree(base / "a"), b = tree(base / "b"), c = tree(base / "c");
  ASSERT_TRUE(a.count("gnss/obs.rnx") && a.count("truth/nlos.csv"));
  EXPECT_TRUE(a == b);
  EXPECT_NE(a.at("gnss/obs.rnx"), c.at("gnss/obs.rnx"));
  EXPECT_NE(a.at("truth/nlos.csv"), c.at("truth/nlos.csv"));
  fs::remove_all(base);
}

// --cn0-model urban (GnssSimConfig::Cn0Model::kUrban): the same drive and the
// same signal paths as the clean model, only C/N0 spread as a car's antenna in
// a city sees it (docs/simulator.md "C/N0 realism"). Compared per satellite-
// epoch tracked by both: LOS C/N0 moves by offset + fading + white noise
// (expected sigma sqrt(2.5^2 + 3^2 + 1.5^2) = 4.2 dB, zero mean), a reflection
// loses 4-18 dB instead of 6-12 (2 dB more on average). The white noise of
// both models adds about 1.4 dB (their draws part once tracking differs).
TEST(SimRealData, UrbanCn0ModelSpreadsCn0AndKeepsTheDrive) {
  const fs::path base = test::scratch_path("skyray_sim_cn0");
  fs::remove_all(base);
  SimSummary s;
  std::string err;
  ASSERT_TRUE(run_sim(gnss_only("medium", 120.0, true, base / "clean"), &s, &err)) << err;
  SimOptions u = gnss_only("medium", 120.0, true, base / "urban");
  u.cn0_model = "urban";
  ASSERT_TRUE(run_sim(u, &s, &err)) << err;
  const auto c = tree(base / "clean"), a = tree(base / "urban");
  EXPECT_EQ(c.at("truth/truth.csv"), a.at("truth/truth.csv"));
  EXPECT_NE(c.at("gnss/obs.rnx"), a.at("gnss/obs.rnx"));

  // (t, sat) -> nlos.csv row (los flag, delay, kind): identical wherever both track the satellite.
  const auto rows = [](const std::string& text) {
    std::map<std::string, std::string> m;
    std::istringstream in(text);
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      const std::size_t c2 = line.find(',', line.find(',') + 1);
      m[line.substr(0, c2)] = line.substr(c2 + 1);
    }
    return m;
  };
  const auto nc = rows(c.at("truth/nlos.csv")), na = rows(a.at("truth/nlos.csv"));
  // Identical paths: the same LOS flag and kind, and the delay within a millimetre
  // (the receiver clock's random walk, drawn from the main stream, parts once the
  // tracked sets differ and moves the reception time by nanoseconds).
  const auto fields = [](const std::string& v, std::string* head, double* delay_m, std::string* kind) {
    std::istringstream in(v);
    std::string d;
    std::getline(in, *head, ',');
    std::getline(in, d, ',');
    std::getline(in, *kind, ',');
    *delay_m = std::stod(d);
  };
  int common = 0;
  for (const auto& [k, v] : na)
    if (nc.count(k)) {
      ++common;
      std::string la, lc, ka, kc;
      double da = 0.0, dc = 0.0;
      fields(v, &la, &da, &ka);
      fields(nc.at(k), &lc, &dc, &kc);
      EXPECT_EQ(la, lc) << k;
      EXPECT_EQ(ka, kc) << k;
      EXPECT_NEAR(da, dc, 1e-3) << k;
    }
  ASSERT_GT(common, 1500);

  // (t, sat) -> C/N0 of the first signal, from each obs.rnx.
  const auto cn0 = [](const fs::path& obs) {
    std::map<std::string, double> m;
    ports::RinexObsReader r;
    ports::ParseError perr;
    EXPECT_TRUE(r.open(obs.string(), &perr)) << perr.to_string();
    static ObsEpoch ep;
    while (r.next(&ep, &perr))
      for (int i = 0; i < ep.n; ++i) {
        char name[4];
        ep.sats[i].sat.to_rinex(name);
        char key[48];
        std::snprintf(key, sizeof key, "%.3f,%s", ep.time.to_seconds(), name);
        m[key] = ep.sats[i].sig[0].cn0_dbhz;
      }
    return m;
  };
  const auto cc = cn0(base / "clean/gnss/obs.rnx"), ca = cn0(base / "urban/gnss/obs.rnx");
  double los_sum = 0.0, los_sq = 0.0, refl_sum = 0.0;
  int n_los = 0, n_refl = 0;
  for (const auto& [k, v] : na) {
    if (!nc.count(k) || !cc.count(k) || !ca.count(k)) continue;
    const double d = ca.at(k) - cc.at(k);
    if (v.rfind("1,", 0) == 0) {
      los_sum += d;
      los_sq += d * d;
      ++n_los;
    } else if (v.find("reflected") != std::string::npos) {
      refl_sum += d;
      ++n_refl;
    }
  }
  ASSERT_GT(n_los, 500);
  ASSERT_GT(n_refl, 200);
  const double los_mean = los_sum / n_los, los_sd = std::sqrt(los_sq / n_los - los_mean * los_mean);
  std::printf("urban - clean C/N0: LOS mean %.2f sd %.2f dB (n %d), reflected mean %.2f dB (n %d)\n", los_mean,
              los_sd, n_los, refl_sum / n_refl, n_refl);
  EXPECT_LT(std::fabs(los_mean), 1.5);  // per-track offsets of ~30 tracks: the mean wanders a little
  EXPECT_GT(los_sd, 3.0);
  EXPECT_LT(los_sd, 5.5);
  EXPECT_LT(refl_sum / n_refl, 0.0);  // the wider loss is deeper on average (11 against 9 dB)
  EXPECT_GT(refl_sum / n_refl, -5.0);
  fs::remove_all(base);
}

// The folder must load with the project's own readers: strict dataset.yaml,
// RINEX obs (one epoch per second, as many signals as nlos.csv rows), truth.
TEST(SimRealData, DatasetLoadsWithProjectReaders) {
  const fs::path out = test::scratch_path("skyray_sim_load");
  fs::remove_all(out);
  SimOptions o = gnss_only("medium", 10.0, true, out);
  o.lidar = true;
  o.pcap = true;
  o.ubx = true;
  o.xsens = true;
  o.lidar_model = "VLP-16";
  SimSummary s;
  std::string err;
  ASSERT_TRUE(run_sim(o, &s, &err)) << err;
  ports::DatasetConfig cfg;
  ports::ParseError perr;
  // streams/dataset.yaml: the raw streams in place of obs/nav, frames, attitude.
  ASSERT_TRUE(ports::load_dataset_config((out / "streams").string(), true, &cfg, &perr)) << perr.to_string();
  EXPECT_TRUE(cfg.warnings.empty());
  EXPECT_TRUE(cfg.gnss_obs.empty() && cfg.lidar_frames.empty() && cfg.attitude.empty());
  EXPECT_EQ(cfg.lidar_model, "VLP-16");
  for (const std::string& f : {cfg.gnss_ubx, cfg.lidar_pcap, cfg.xsens, cfg.odometry, cfg.truth})
    EXPECT_TRUE(fs::exists(f)) << f;
  ASSERT_TRUE(ports::load_dataset_config(out.string(), true, &cfg, &perr)) << perr.to_string();
  EXPECT_TRUE(cfg.warnings.empty());
  EXPECT_TRUE(cfg.gnss_ubx.empty() && cfg.lidar_pcap.empty() && cfg.xsens.empty());
  for (const std::string& f : {cfg.gnss_obs, cfg.lidar_frames, cfg.attitude, cfg.odometry, cfg.truth, cfg.nlos_truth})
    EXPECT_TRUE(fs::exists(f)) << f;
  EXPECT_EQ(cfg.gnss_nav.size(), 6u);
  EXPECT_NEAR(cfg.extrinsics.antenna_in_body_m[2], 1.40, 1e-9);
  EXPECT_TRUE(fs::exists(out / "lidar/drive.pcap"));

  ports::RinexObsReader reader;
  ASSERT_TRUE(reader.open(cfg.gnss_obs, &perr)) << perr.to_string();
  std::ifstream nlos(cfg.nlos_truth);
  std::string line;
  std::getline(nlos, line);
  std::map<long, int> rows_per_second;
  while (std::getline(nlos, line)) ++rows_per_second[std::lround(std::stod(line.substr(0, line.find(','))))];
  static ObsEpoch ep;  // large (kMaxObsPerEpoch satellites)
  int epochs = 0;
  while (reader.next(&ep, &perr)) {
    EXPECT_EQ(ep.n, rows_per_second[std::lround(ep.time.to_seconds())]);
    EXPECT_GT(ep.n, 4);
    ++epochs;
  }
  EXPECT_FALSE(perr.set) << perr.to_string();
  EXPECT_EQ(epochs, 11);
  std::vector<ports::TrackPoint> truth;
  ASSERT_TRUE(ports::read_truth_csv(cfg.truth, 0, &truth, &perr)) << perr.to_string();
  EXPECT_EQ(truth.size(), 101u);
  fs::remove_all(out);
}

}  // namespace
}  // namespace skyray::sim
