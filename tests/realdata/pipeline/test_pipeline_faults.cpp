// Sensor gaps and faults (issue 5, Done-when 4) and the 100 m-off prior
// (Done-when 2) on one short simulated drive: 20 s `medium`, seed 1 (21 GNSS
// epochs, 200 HDL-32E frames). Each fault is a small explicit edit of that
// drive (fault_dataset.hpp): rows dropped from frames.csv or attitude.csv, a
// shortened RINEX epoch, the BeiDou nav files left out of dataset.yaml, frame
// times shifted. The reference is the run of the unedited drive. `realdata`:
// the simulator's GNSS uses the broadcast ephemerides of ../shared/data.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "ports/report/run_driver.hpp"
#include "ports/sim/sim_runner.hpp"
#include "tests/common/test_data.hpp"
#include "tests/realdata/pipeline/fault_dataset.hpp"

namespace skyray {
namespace {

using Classes = std::map<std::pair<long long, std::string>, std::string>;

class PipelineFaults : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = "/tmp/skyray_pipe_faults_" + std::to_string(getpid());
    std::filesystem::remove_all(root_);
    sim::SimOptions so;
    so.preset = "medium";
    so.seed = 1;
    so.duration_s = 20.0;
    so.out_dir = clean();
    so.shared_data_dir = test::shared_data_dir();
    sim::SimSummary ss;
    std::string err;
    ASSERT_TRUE(sim::run_sim(so, &ss, &err)) << err;
    ASSERT_EQ(ss.gnss_epochs, 21);
    ASSERT_EQ(ss.lidar_frames, 200);
    t0_s_ = std::strtod(test::split_csv(test::read_lines(clean() + "/lidar/frames.csv").at(1)).at(0).c_str(), nullptr);
    ports::RunOptions ro = options(clean(), "run_clean");
    ASSERT_TRUE(ports::run_dataset(ro, &clean_summary_, &err)) << err;
  }
  static void TearDownTestSuite() { std::filesystem::remove_all(root_); }

  static std::string clean() { return root_ + "/clean"; }
  static ports::RunOptions options(const std::string& dataset, const std::string& run) {
    ports::RunOptions ro;
    ro.dataset_dir = dataset;
    ro.out_dir = root_ + "/" + run;
    return ro;
  }
  static ports::RunSummary run(const ports::RunOptions& ro) {
    ports::RunSummary rs;
    std::string err;
    EXPECT_TRUE(ports::run_dataset(ro, &rs, &err)) << err;
    return rs;
  }
  /// Share of the clean run's classified satellite-epochs (not NO_EPHEMERIS)
  /// whose class is the same in `run_dir`.
  static double agreement(const std::string& run_dir, long long* compared) {
    const Classes a = test::read_classes(root_ + "/run_clean"), b = test::read_classes(run_dir);
    long long same = 0, n = 0;
    for (const auto& [key, cls] : a) {
      if (cls == "NO_EPHEMERIS") continue;
      ++n;
      const auto it = b.find(key);
      if (it != b.end() && it->second == cls) ++same;
    }
    *compared = n;
    return n > 0 ? static_cast<double>(same) / static_cast<double>(n) : 0.0;
  }
  static long long epoch_key(double t_s) { return std::llround(1e3 * t_s); }

  static std::string root_;
  static double t0_s_;
  static ports::RunSummary clean_summary_;
};
std::string PipelineFaults::root_;
double PipelineFaults::t0_s_ = 0.0;
ports::RunSummary PipelineFaults::clean_summary_;

TEST_F(PipelineFaults, CleanDriveRaisesNoStreamFault) {
  EXPECT_EQ(clean_summary_.epochs, 21);
  EXPECT_EQ(clean_summary_.frames_inserted, 200);
  EXPECT_EQ(clean_summary_.epochs_map_stale, 0);
  EXPECT_EQ(clean_summary_.epochs_track_gap, 0);
  EXPECT_EQ(clean_summary_.no_ephemeris, 0);
  EXPECT_TRUE(clean_summary_.input_warnings.empty()) << clean_summary_.input_warnings.front();
}

// The paper: NLOS detection needs no accurate prior. The approximate position
// only sets azimuth/elevation (the ray starts at pose * extrinsics in the map
// frame, nlos_pipeline.cpp classify()); 100 m of 20 000 km turns a line of
// sight by at most 100 / 2.0e7 rad = 0.0003 deg.
TEST_F(PipelineFaults, ClassesBarelyMoveWithAPrior100mOff) {
  struct Offset {
    const char* name;
    double enu_m[3];
  };
  for (const Offset& o : {Offset{"east-north", {60.0, 80.0, 0.0}}, Offset{"up", {0.0, 0.0, 100.0}}}) {
    ports::RunOptions ro = options(clean(), std::string("run_prior_") + o.name);
    for (int k = 0; k < 3; ++k) ro.params.approx_offset_enu_m[k] = o.enu_m[k];
    const ports::RunSummary rs = run(ro);
    EXPECT_EQ(rs.sats_classified, clean_summary_.sats_classified);
    long long n = 0;
    const double same = agreement(ro.out_dir, &n);
    std::printf("prior %.0f m off (%s): %.2f %% of %lld satellite-epoch classes unchanged\n",
                std::sqrt(o.enu_m[0] * o.enu_m[0] + o.enu_m[1] * o.enu_m[1] + o.enu_m[2] * o.enu_m[2]), o.name,
                100.0 * same, n);
    EXPECT_GT(n, 300);
    // Azimuth/elevation move by < 0.0003 deg: sats.csv (0.01 deg) shows at most one rounding step.
    const std::vector<std::string> a = test::read_lines(root_ + "/run_clean/sats.csv"),
                                   b = test::read_lines(ro.out_dir + "/sats.csv");
    ASSERT_EQ(a.size(), b.size());
    double max_step_deg = 0.0;
    for (std::size_t k = 1; k < a.size(); ++k) {
      const std::vector<std::string> x = test::split_csv(a[k]), y = test::split_csv(b[k]);
      ASSERT_EQ(x.at(1), y.at(1));
      if (x.at(3).empty()) continue;
      const double daz = std::fabs(std::strtod(x[2].c_str(), nullptr) - std::strtod(y[2].c_str(), nullptr));
      max_step_deg = std::max({max_step_deg, std::min(daz, 360.0 - daz),
                               std::fabs(std::strtod(x[3].c_str(), nullptr) - std::strtod(y[3].c_str(), nullptr))});
    }
    EXPECT_LE(max_step_deg, 0.0100001);
    // A 0.0003 deg turn changes the march only for a ray grazing a voxel
    // corner (classes are sensitive to mm-level changes, docs/pipeline.md);
    // at most 1 in 100 may flip.
    EXPECT_GE(same, 0.99);
  }
}

// No LiDAR for 5 s: frames in [t0 + 5, t0 + 10) removed. The newest frame is
// then t0 + 4.9, so the epochs t0 + 6 ... t0 + 9 see a map older than
// max_map_age_s (1 s) and are not classified; t0 + 10 has its frame again.
TEST_F(PipelineFaults, NoLidarFor5sLeavesTheMapStaleAndRefusesTheEpochs) {
  const std::string dir = root_ + "/lidar_gap";
  test::make_variant(clean(), dir, [&](std::vector<std::string>* yaml) {
    test::point_yaml_at(yaml, clean() + "/lidar/frames.csv", dir + "/frames.csv");
  });
  std::filesystem::create_directories(dir);
  test::edit_timed_csv(clean() + "/lidar/frames.csv", dir + "/frames.csv", clean() + "/lidar", [&](double* t) {
    return !(*t >= t0_s_ + 5.0 - 1e-3 && *t < t0_s_ + 10.0 - 1e-3);
  });
  ports::RunOptions ro = options(dir, "run_lidar_gap");
  const ports::RunSummary rs = run(ro);
  EXPECT_EQ(rs.frames_inserted, 150);
  EXPECT_EQ(rs.epochs_map_stale, 4);
  const Classes cls = test::read_classes(ro.out_dir);
  for (const test::EpochRow& e : test::read_epochs(ro.out_dir)) {
    const double dt = e.t_s - t0_s_;
    const bool in_gap = dt > 5.5 && dt < 9.5;
    EXPECT_EQ(e.has("map_stale"), in_gap) << dt;
    for (const auto& [key, c] : cls)
      if (key.first == epoch_key(e.t_s) && in_gap) {
        EXPECT_TRUE(c == "LOS_DEFAULT" || c == "BELOW_MASK" || c == "NO_EPHEMERIS") << dt << " " << key.second << " " << c;
      }
  }
  // Before the gap nothing differs from the clean drive.
  const Classes ref = test::read_classes(root_ + "/run_clean");
  for (const auto& [key, c] : ref)
    if (key.first <= epoch_key(t0_s_ + 5.0)) {
      EXPECT_EQ(cls.at(key), c) << key.second;
    }

  // What refusing avoids: the same epochs classified from the stale map
  // (max_map_age_s lifted) against the simulator's truth, and the fresh-map
  // verdicts of the clean drive for the same satellite-epochs. Printed, for
  // docs/pipeline.md "Faults".
  ro = options(dir, "run_lidar_gap_stale_allowed");
  ro.params.max_map_age_s = 1e9;
  const ports::RunSummary allowed = run(ro);
  EXPECT_EQ(allowed.epochs_map_stale, 0);
  std::map<std::pair<long long, std::string>, int> truth;
  const std::vector<std::string> rows = test::read_lines(clean() + "/truth/nlos.csv");
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const std::vector<std::string> w = test::split_csv(rows[k]);
    truth[{epoch_key(std::strtod(w.at(0).c_str(), nullptr)), w.at(1)}] = std::atoi(w.at(2).c_str());
  }
  for (const char* which : {"run_lidar_gap_stale_allowed", "run_clean"}) {
    long long los = 0, false_alarm = 0, nlos = 0, detected = 0;
    for (const auto& [key, c] : test::read_classes(root_ + "/" + which)) {
      const double dt = 1e-3 * static_cast<double>(key.first) - t0_s_;
      const auto t = truth.find(key);
      if (dt < 5.5 || dt > 9.5 || t == truth.end() || c == "BELOW_MASK" || c == "NO_EPHEMERIS") continue;
      const bool flagged = c == "NLOS_CORRECTED" || c == "NLOS_DEWEIGHTED";
      if (t->second == 1) los += 1, false_alarm += flagged ? 1 : 0;
      if (t->second == 0) nlos += 1, detected += flagged ? 1 : 0;
    }
    std::printf("epochs t0+6..9, %s: detection %lld/%lld, false alarms %lld/%lld\n", which, detected, nlos,
                false_alarm, los);
  }
}

// AHRS gap: attitude rows in (t0 + 4.5, t0 + 8.5) removed. Slerp across the
// hole is not an extrapolation (the old counter stays 0), but the epochs
// t0 + 5 ... t0 + 8 lie 0.5-1.5 s from any attitude sample: not classified.
TEST_F(PipelineFaults, AhrsGapRefusesTheEpochsItCovers) {
  const std::string dir = root_ + "/ahrs_gap";
  test::make_variant(clean(), dir, [&](std::vector<std::string>* yaml) {
    test::point_yaml_at(yaml, clean() + "/ahrs/attitude.csv", dir + "/attitude.csv");
  });
  test::edit_timed_csv(clean() + "/ahrs/attitude.csv", dir + "/attitude.csv", "",
                       [&](double* t) { return !(*t > t0_s_ + 4.5 + 1e-3 && *t < t0_s_ + 8.5 - 1e-3); });
  ports::RunOptions ro = options(dir, "run_ahrs_gap");
  const ports::RunSummary rs = run(ro);
  EXPECT_EQ(rs.frames_inserted, 200);  // frames take their pose from odometry, not attitude
  EXPECT_EQ(rs.extrapolation_warnings, 0);
  EXPECT_EQ(rs.epochs_track_gap, 4);
  const Classes cls = test::read_classes(ro.out_dir);
  for (const test::EpochRow& e : test::read_epochs(ro.out_dir)) {
    const double dt = e.t_s - t0_s_;
    const bool in_gap = dt > 4.9 && dt < 8.1;
    EXPECT_EQ(e.has("track_gap"), in_gap) << dt;
    for (const auto& [key, c] : cls)
      if (key.first == epoch_key(e.t_s) && in_gap) {
        EXPECT_TRUE(c == "LOS_DEFAULT" || c == "BELOW_MASK" || c == "NO_EPHEMERIS") << dt << " " << key.second;
      }
  }
}

// Odometry gap: poses.tum rows in (t0 + 12.45, t0 + 15.55) removed (samples
// 12.5 ... 15.5 s). Sweeps 12.6 ... 15.4 lie >= 0.2 s from any pose and are
// not inserted (12.5 and 15.5 are 0.1 s from a neighbour: at the limit, either
// way); epochs t0 + 13, 14, 15 are >= 0.5 s from a pose: not classified.
TEST_F(PipelineFaults, OdometryGapRefusesItsSweepsAndEpochs) {
  const std::string dir = root_ + "/odom_gap";
  test::make_variant(clean(), dir, [&](std::vector<std::string>* yaml) {
    test::point_yaml_at(yaml, clean() + "/odom/poses.tum", dir + "/poses.tum");
  });
  std::vector<std::string> kept;
  for (const std::string& l : test::read_lines(clean() + "/odom/poses.tum")) {
    const double t = std::strtod(l.c_str(), nullptr);
    if (!(t > t0_s_ + 12.45 && t < t0_s_ + 15.55)) kept.push_back(l);
  }
  test::write_lines(dir + "/poses.tum", kept);
  ports::RunOptions ro = options(dir, "run_odom_gap");
  const ports::RunSummary rs = run(ro);
  EXPECT_GE(rs.frames_without_pose, 29);
  EXPECT_LE(rs.frames_without_pose, 31);
  EXPECT_EQ(rs.frames_inserted + rs.frames_without_pose, 200);
  std::printf("odometry gap: %d sweeps refused, %d inserted\n", rs.frames_without_pose, rs.frames_inserted);
  EXPECT_EQ(rs.epochs_track_gap, 3);
  for (const test::EpochRow& e : test::read_epochs(ro.out_dir)) {
    const double dt = e.t_s - t0_s_;
    EXPECT_EQ(e.has("track_gap"), dt > 12.9 && dt < 15.1) << dt;
  }
}

// An epoch cut to 4 satellites (the RINEX epoch line's count and the rows
// after the 4th removed): flagged few_sats; the next epoch solves as before.
TEST_F(PipelineFaults, EpochWithFourSatellitesIsFlagged) {
  const std::string dir = root_ + "/few_sats";
  test::make_variant(clean(), dir, [&](std::vector<std::string>* yaml) {
    test::point_yaml_at(yaml, clean() + "/gnss/obs.rnx", dir + "/obs.rnx");
  });
  std::vector<std::string> obs = test::read_lines(clean() + "/gnss/obs.rnx"), cut;
  int epoch_index = -1, keep_rows = -1;  // -1: keep every line (header, other epochs)
  for (const std::string& l : obs) {
    if (!l.empty() && l[0] == '>') {
      ++epoch_index;
      keep_rows = -1;
      if (epoch_index == 10) {
        cut.push_back(l.substr(0, 32) + "  4" + l.substr(35));
        keep_rows = 4;
        continue;
      }
    } else if (keep_rows == 0) {
      continue;
    } else if (keep_rows > 0) {
      --keep_rows;
    }
    cut.push_back(l);
  }
  test::write_lines(dir + "/obs.rnx", cut);
  ports::RunOptions ro = options(dir, "run_few_sats");
  const ports::RunSummary rs = run(ro);
  EXPECT_EQ(rs.epochs, 21);
  const std::vector<test::EpochRow> clean_rows = test::read_epochs(root_ + "/run_clean");
  const std::vector<test::EpochRow> rows = test::read_epochs(ro.out_dir);
  ASSERT_EQ(rows.size(), 21u);
  EXPECT_FALSE(clean_rows[10].has("few_sats"));
  EXPECT_TRUE(rows[10].has("few_sats"));
  EXPECT_LE(rows[10].n_usable, 4);
  EXPECT_EQ(rs.epochs_few_sats, clean_summary_.epochs_few_sats + 1);
  // Whatever epoch 10 made of the fix, epoch 11 starts over from its own WLS.
  EXPECT_EQ(rows[11].flags, clean_rows[11].flags);
  // The 4 rows kept are GPS (obs.rnx lists G first): 4 unknowns, no spare
  // measurement, so the fix does not depend on the weights: r-wls = wls.
  const std::vector<std::string> wls = test::split_csv(test::read_lines(ro.out_dir + "/wls.csv").at(11));
  const std::vector<std::string> rwls = test::split_csv(test::read_lines(ro.out_dir + "/r-wls.csv").at(11));
  ASSERT_EQ(wls.at(6), "ok");
  EXPECT_EQ(wls.at(4), "4");
  EXPECT_NEAR(std::strtod(wls.at(1).c_str(), nullptr), std::strtod(rwls.at(1).c_str(), nullptr), 1e-8);
  EXPECT_NEAR(std::strtod(wls.at(2).c_str(), nullptr), std::strtod(rwls.at(2).c_str(), nullptr), 1e-8);
}

// The BeiDou nav files left out: every C satellite is NO_EPHEMERIS, a warning
// names the constellation, and GPS + Galileo still solve.
TEST_F(PipelineFaults, MissingBeidouNavLeavesItsSatellitesWithoutEphemeris) {
  const std::string dir = root_ + "/no_bds_nav";
  test::make_variant(clean(), dir, [&](std::vector<std::string>* yaml) {
    for (const char* f : {"hksc155c.20b", "hksc155d.20b"}) test::point_yaml_at(yaml, clean() + "/gnss/" + f + ", ", "");
  });
  ports::RunOptions ro = options(dir, "run_no_bds_nav");
  const ports::RunSummary rs = run(ro);
  const Classes cls = test::read_classes(ro.out_dir);
  long long bds = 0, others_without = 0;
  for (const auto& [key, c] : cls) {
    if (key.second[0] == 'C') {
      ++bds;
      EXPECT_EQ(c, "NO_EPHEMERIS") << key.second;
    } else if (c == "NO_EPHEMERIS") {
      ++others_without;
    }
  }
  EXPECT_GT(bds, 50);
  EXPECT_EQ(others_without, 0);
  EXPECT_EQ(rs.no_ephemeris, bds);
  bool warned = false;
  for (const std::string& w : rs.input_warnings) warned = warned || w.find("BeiDou") != std::string::npos;
  EXPECT_TRUE(warned);
  std::printf("without BeiDou nav: wls solved %d/%d epochs (all nav: %d)\n", rs.solved[0], rs.epochs,
              clean_summary_.solved[0]);
  EXPECT_GT(rs.solved[0], 0);
}

// LiDAR frame times shifted by +0.5 s: both ends of the LiDAR span move the
// same way against the GNSS span, which is warned; with the offset configured
// (--lidar-time-offset-s 0.5) the run is the clean one again.
TEST_F(PipelineFaults, LidarTimeOffsetIsWarnedAndCorrectable) {
  const std::string dir = root_ + "/lidar_offset";
  test::make_variant(clean(), dir, [&](std::vector<std::string>* yaml) {
    test::point_yaml_at(yaml, clean() + "/lidar/frames.csv", dir + "/frames.csv");
  });
  test::edit_timed_csv(clean() + "/lidar/frames.csv", dir + "/frames.csv", clean() + "/lidar", [](double* t) {
    *t += 0.5;
    return true;
  });
  ports::RunOptions ro = options(dir, "run_lidar_offset");
  const ports::RunSummary shifted = run(ro);
  bool warned = false;
  for (const std::string& w : shifted.input_warnings) warned = warned || w.find("time offset") != std::string::npos;
  EXPECT_TRUE(warned);
  EXPECT_TRUE(test::read_epochs(ro.out_dir).at(0).has("map_stale"));  // no frame before t0 + 0.5
  long long n = 0;
  std::printf("LiDAR +0.5 s, uncorrected: %.2f %% of classes as in the clean run\n", 100.0 * agreement(ro.out_dir, &n));

  ro = options(dir, "run_lidar_offset_corrected");
  ro.lidar_time_offset_s = 0.5;
  const ports::RunSummary fixed = run(ro);
  EXPECT_TRUE(fixed.input_warnings.empty());
  EXPECT_EQ(fixed.frames_inserted, 200);
  const double same = agreement(ro.out_dir, &n);
  std::printf("LiDAR +0.5 s, --lidar-time-offset-s 0.5: %.2f %% of %lld classes as in the clean run\n", 100.0 * same, n);
  EXPECT_GE(same, 0.99);  // frame times differ from the clean ones by float rounding only
}

}  // namespace
}  // namespace skyray
