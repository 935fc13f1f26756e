// skyray eval statistics on a hand-made dataset and run folder:
//   truth at latitude 22.3 deg; wls.csv fixes displaced north by 3 m and 4 m
//   (latitude step = d / M, M the WGS84 meridian radius of curvature, computed
//   here by its textbook formula), one few-sats epoch;
//   sats.csv vs nlos.csv rows chosen so that each elevation bin has a known
//   count of detections, misses and false alarms, and one delay pair (est 20 m, true 18 m).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "ports/report/eval_report.hpp"

namespace skyray::ports {
namespace {

constexpr double kPi = 3.14159265358979323846;

double meridian_radius_m(double lat_deg) {
  const double a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2.0 - f);
  const double s = std::sin(lat_deg * kPi / 180.0);
  return a * (1.0 - e2) / std::pow(1.0 - e2 * s * s, 1.5);
}

void put(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
}

/// The hand-made dataset and run folder of the header comment; returns its root.
std::string write_hand_dataset() {
  const std::string root = "/tmp/skyray_pipe_eval_" + std::to_string(getpid());
  std::filesystem::remove_all(root);
  std::filesystem::create_directories(root + "/run");
  put(root + "/dataset.yaml",
      "format: skyray-dataset/1\nname: hand\ngnss: {obs: o.rnx, nav: [n.rnx]}\ntruth: truth.csv\nnlos_truth: nlos.csv\n");
  put(root + "/truth.csv",
      "t,lat_deg,lon_deg,height_m\n100.0,22.3,114.17,10.0\n101.0,22.3,114.17,10.0\n102.0,22.3,114.17,10.0\n");
  const double deg_per_m = 180.0 / kPi / meridian_radius_m(22.3);
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "t,lat_deg,lon_deg,height_m,n_sat,hdop,status\n100.000,%.12f,114.17,10.0,7,1.0,ok\n"
                "101.000,%.12f,114.17,10.0,7,1.0,ok\n102.000,,,,2,,few-sats\n",
                22.3 + 3.0 * deg_per_m, 22.3 + 4.0 * deg_per_m);
  put(root + "/run/wls.csv", buf);
  put(root + "/nlos.csv",
      "t,sat,los,delay_m\n100.0,G01,0,18.0\n100.0,G02,0,30.0\n100.0,G03,1,0\n100.0,G04,1,0\n100.0,G05,0,5.0\n"
      "100.0,G06,1,0\n100.0,G07,-1,\n");
  put(root + "/run/sats.csv",
      "t,sat,az_deg,el_deg,cn0_dbhz,class,delay_m,weight\n"
      "100.000,G01,10,12,30,NLOS_CORRECTED,20.0,0.1\n"    // 0-30: true NLOS, detected, delay pair
      "100.000,G02,10,25,30,LOS,,0.1\n"                   // 0-30: true NLOS, missed
      "100.000,G03,10,45,40,NLOS_DEWEIGHTED,,0.1\n"       // 30-60: true LOS, false alarm
      "100.000,G04,10,50,40,LOS_DEFAULT,,0.1\n"           // 30-60: true LOS, correct
      "100.000,G05,10,70,45,NLOS_DEWEIGHTED,,0.1\n"       // 60-90: true NLOS, detected
      "100.000,G06,10,80,45,BELOW_MASK,,0\n"              // not classified: ignored
      "100.000,G07,10,80,45,NLOS_DEWEIGHTED,,0.1\n"       // unknown truth: ignored
      "100.000,G08,10,80,45,LOS,,0.1\n");                 // no truth row: ignored
  return root;
}

TEST(EvalReport, HandComputedErrorsAndDetectionBins) {
  const std::string root = write_hand_dataset();
  EvalResult r;
  std::string err;
  ASSERT_TRUE(evaluate_run(root, root + "/run", &r, &err)) << err;
  ASSERT_EQ(r.methods.size(), 1u);
  const MethodScore& m = r.methods[0];
  EXPECT_EQ(m.epochs, 3);
  EXPECT_EQ(m.solved, 2);
  EXPECT_NEAR(m.availability, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(m.mean_m, 3.5, 2e-3);
  EXPECT_NEAR(m.max_m, 4.0, 2e-3);
  EXPECT_EQ(r.matched_sats, 5);
  EXPECT_EQ(r.bins[0].true_nlos, 2);
  EXPECT_EQ(r.bins[0].detected, 1);
  EXPECT_EQ(r.bins[1].true_los, 2);
  EXPECT_EQ(r.bins[1].false_alarms, 1);
  EXPECT_NEAR(r.bins[1].false_alarm_rate(), 0.5, 1e-12);
  EXPECT_EQ(r.bins[2].true_nlos, 1);
  EXPECT_EQ(r.bins[2].detected, 1);
  EXPECT_EQ(r.delay_pairs, 1);
  EXPECT_NEAR(r.delay_err_median_m, 2.0, 1e-9);
  ASSERT_TRUE(write_report(r, root + "/report", &err)) << err;
  std::ifstream js(root + "/report/report.json");
  const std::string text((std::istreambuf_iterator<char>(js)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"wls\": {\"epochs\": 3, \"solved\": 2"), std::string::npos);
  std::ifstream svg(root + "/report/error_cdf.svg");
  const std::string s((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
  EXPECT_EQ(s.rfind("<svg", 0), 0u);
  EXPECT_NE(s.find("<polyline"), std::string::npos);
  EXPECT_NE(s.find("</svg>"), std::string::npos);
  std::filesystem::remove_all(root);
}

// sim/nlos_observed.csv: G01 (detected, 0-30) and G02 (missed, 0-30) blocked
// inside observed space, G05 (60-90) outside it; G01 came from the residual
// test, so the map alone detected none.
TEST(EvalReport, DetectionInsideObservedSpace) {
  const std::string root = write_hand_dataset();
  std::filesystem::create_directories(root + "/sim");
  put(root + "/sim/nlos_observed.csv",
      "t,sat,observed,blocker,distance_m,height_m\n100.000,G01,1,building,20,4\n100.000,G02,1,building,30,9\n"
      "100.000,G05,0,building,15,40\n");
  put(root + "/run/sats_source.csv", "t,sat,source\n100.000,G01,residual\n");
  EvalResult r;
  std::string err;
  ASSERT_TRUE(evaluate_run(root, root + "/run", &r, &err)) << err;
  ASSERT_TRUE(r.has_observed);
  EXPECT_EQ(r.observed_bins[0].true_nlos, 2);
  EXPECT_EQ(r.observed_bins[0].detected, 1);
  EXPECT_EQ(r.observed_map_bins[0].detected, 0);
  EXPECT_EQ(r.observed_bins[2].true_nlos, 0);
  EXPECT_EQ(r.nlos_labelled_unobserved, 1);
  ASSERT_TRUE(write_report(r, root + "/report", &err)) << err;
  std::ifstream js(root + "/report/report.json");
  const std::string text((std::istreambuf_iterator<char>(js)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"nlos_detection_observed\": [\n    {\"lo_deg\": 0, \"hi_deg\": 30, \"true_nlos\": 2, \"detected\": 1"),
            std::string::npos);

  // G02 reported LOS because the residual test cleared the map's NLOS verdict:
  // a miss in the final classes, a detection by the map alone.
  put(root + "/run/sats_source.csv", "t,sat,source\n100.000,G01,residual\n100.000,G02,cleared\n");
  ASSERT_TRUE(evaluate_run(root, root + "/run", &r, &err)) << err;
  EXPECT_EQ(r.observed_bins[0].detected, 1);
  EXPECT_EQ(r.observed_map_bins[0].detected, 1);
  EXPECT_EQ(r.map_bins[0].detected, r.bins[0].detected);

  // Bad label files are refused with the file and line, never half-read.
  put(root + "/sim/nlos_observed.csv", "t,sat,observed\n100.000,G01,yes\n");
  EXPECT_FALSE(evaluate_run(root, root + "/run", &r, &err));
  EXPECT_NE(err.find("nlos_observed.csv:2"), std::string::npos) << err;
  put(root + "/sim/nlos_observed.csv", "");
  EXPECT_FALSE(evaluate_run(root, root + "/run", &r, &err));
  EXPECT_NE(err.find("empty"), std::string::npos) << err;
  put(root + "/sim/nlos_observed.csv", "time,sat\n");
  EXPECT_FALSE(evaluate_run(root, root + "/run", &r, &err));
  EXPECT_NE(err.find(":1:"), std::string::npos) << err;
  std::filesystem::remove_all(root);
}

}  // namespace
}  // namespace skyray::ports
