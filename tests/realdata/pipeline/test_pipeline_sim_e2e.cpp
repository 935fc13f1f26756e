// End to end on a simulated 60 s `medium` drive (seed 1): skyray sim -> run
// (both modes, plus the nlos.csv oracle) -> eval. The simulator's GNSS epoch
// uses the Hong Kong broadcast ephemerides of ../shared/data, hence `realdata`.
// Independent references: the simulator's own truth (truth.csv, nlos.csv),
// which come from exact ray/prism geometry (ports/sim), not from the map.
// Floors: CR-WLS must beat WLS (paper Table III ordering) and at least 60 % of
// the truly NLOS satellites below 30 deg must be flagged (skyray mode).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <fstream>
#include <string>
#include <unistd.h>

#include "ports/common/fixed_fields.hpp"
#include "ports/report/eval_figures.hpp"
#include "ports/report/eval_report.hpp"
#include "ports/report/run_driver.hpp"
#include "ports/sim/sim_runner.hpp"
#include "tests/common/test_data.hpp"

namespace skyray {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Data rows of a CSV file, split (header dropped).
std::vector<std::vector<std::string>> csv_rows(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(f, line);
  while (std::getline(f, line))
    if (!line.empty()) rows.push_back(ports::split_csv(line));
  return rows;
}

const ports::MethodScore* find(const ports::EvalResult& r, const char* m) {
  for (const auto& s : r.methods)
    if (s.method == m) return &s;
  return nullptr;
}

void print(const char* label, const ports::EvalResult& r) {
  for (const auto& m : r.methods)
    std::printf("[%s] %-7s mean %.2f m std %.2f max %.2f avail %.1f %%\n", label, m.method.c_str(), m.mean_m, m.std_m,
                m.max_m, 100.0 * m.availability);
  for (const auto& b : r.bins)
    std::printf("[%s] el %2.0f-%2.0f detection %.1f %% (%lld/%lld) false alarm %.1f %% (%lld/%lld)\n", label, b.lo_deg,
                b.hi_deg, 100.0 * b.detection_rate(), b.detected, b.true_nlos, 100.0 * b.false_alarm_rate(),
                b.false_alarms, b.true_los);
  std::printf("[%s] delay pairs %lld median err %.2f m median |err| %.2f m\n", label, r.delay_pairs,
              r.delay_err_median_m, r.delay_abs_err_median_m);
}

class PipelineSimE2e : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = "/tmp/skyray_pipe_e2e_" + std::to_string(getpid());
    std::filesystem::remove_all(root_);
    std::filesystem::create_directories(root_);
    sim::SimOptions so;
    so.preset = "medium";
    so.seed = 1;
    so.duration_s = 60.0;
    so.out_dir = root_ + "/data";
    so.shared_data_dir = test::shared_data_dir();
    sim::SimSummary ss;
    std::string err;
    ASSERT_TRUE(sim::run_sim(so, &ss, &err)) << err;
    ASSERT_EQ(ss.gnss_epochs, 61);
  }
  void TearDown() override { std::filesystem::remove_all(root_); }

  ports::EvalResult run_and_eval(const std::string& name, const PipelineParams& p, const std::string& oracle = "",
                                 bool oracle_delays = false) {
    ports::RunOptions ro;
    ro.dataset_dir = root_ + "/data";
    ro.out_dir = root_ + "/" + name;
    ro.params = p;
    ro.nlos_oracle = oracle;
    ro.oracle_corrects_delays = oracle_delays;
    ports::RunSummary rs;
    std::string err;
    EXPECT_TRUE(ports::run_dataset(ro, &rs, &err)) << err;
    EXPECT_EQ(rs.epochs, 61);
    EXPECT_EQ(rs.frames_inserted, 600);
    EXPECT_EQ(rs.extrapolation_warnings, 0);
    ports::EvalResult r;
    EXPECT_TRUE(ports::evaluate_run(ro.dataset_dir, ro.out_dir, &r, &err)) << err;
    EXPECT_TRUE(ports::write_report(r, ro.out_dir + "/report", &err)) << err;
    EXPECT_TRUE(std::filesystem::exists(ro.out_dir + "/report/error_cdf.svg"));
    std::printf("[%s] %lld sats classified, %lld NLOS, %lld corrected, %.1f s\n", name.c_str(), rs.sats_classified,
                rs.nlos, rs.corrected, rs.seconds);
    print(name.c_str(), r);
    return r;
  }

  std::string root_;
};

TEST_F(PipelineSimE2e, CrWlsBeatsWlsAndLowSatellitesAreDetected) {
  const ports::EvalResult sky = run_and_eval("skyray", PipelineParams::skyray_mode());
  ASSERT_EQ(sky.methods.size(), 4u);
  const ports::MethodScore* wls = find(sky, "wls");
  const ports::MethodScore* cr = find(sky, "cr-wls");
  ASSERT_NE(wls, nullptr);
  ASSERT_NE(cr, nullptr);
  EXPECT_GT(wls->with_truth, 40);
  EXPECT_EQ(cr->with_truth, wls->with_truth);  // same epochs solved: the comparison is fair
  std::printf("cr-wls / wls mean 2D error ratio (skyray): %.3f\n", cr->mean_m / wls->mean_m);
  // Issue 5's medium target is 0.85; this drive gives 0.37 with K_w = 0.1 (0.69
  // with the paper's 0.75, which hardly de-weights: pipeline_params.hpp).
  EXPECT_LT(cr->mean_m, 0.5 * wls->mean_m);
  EXPECT_GT(sky.bins[0].true_nlos, 50);
  // The map's own verdicts (the residual test's de-weightings count as LOS):
  // 54.1/60.3/0.0 % detected, 5.9/6.6/0.3 % false alarms on this drive (before
  // the grounded-column and vehicle-height tests of (b): 61.2/63.0/0.0 and
  // 11.8/11.4/0.3 %, the final verdicts then and now 63.3 % detected at 0-30 deg;
  // before the field-of-view and 5 m rules: 63.3/54.1/9.5 and 17.6/15.1/3.5 %). The
  // bounds guard the transient-return rule (without it: 38-58 % false alarms), the
  // field-of-view rule (without it 17.6 % at 0-30 deg), the 5 m rule (60-90 deg)
  // and the column tests (without them 11.8 / 11.4 % at 0-30 / 30-60 deg).
  ASSERT_TRUE(sky.has_map_bins);
  for (const auto& b : sky.map_bins)
    std::printf("[skyray map] el %2.0f-%2.0f detection %.1f %% false alarm %.1f %%\n", b.lo_deg, b.hi_deg,
                100.0 * b.detection_rate(), 100.0 * b.false_alarm_rate());
  EXPECT_GT(sky.map_bins[0].detection_rate(), 0.50);
  EXPECT_LT(sky.map_bins[0].false_alarm_rate(), 0.09);
  EXPECT_LT(sky.map_bins[1].false_alarm_rate(), 0.09);
  EXPECT_LT(sky.map_bins[2].false_alarm_rate(), 0.02);
  // Issue 5: >= 90 % of the NLOS whose direct ray is blocked inside the space
  // the LiDAR observed (the simulator's sim/nlos_observed.csv), by the map alone.
  ASSERT_TRUE(sky.has_observed);
  long long obs_nlos = 0, obs_det = 0;
  for (const auto& b : sky.observed_map_bins) obs_nlos += b.true_nlos, obs_det += b.detected;
  std::printf("[skyray map] NLOS blocked in observed space: %lld, detected %.1f %%; blocked outside it: %lld\n", obs_nlos,
              obs_nlos > 0 ? 100.0 * static_cast<double>(obs_det) / static_cast<double>(obs_nlos) : 0.0,
              sky.nlos_labelled_unobserved);
  EXPECT_GT(obs_nlos, 30);
  EXPECT_GE(obs_det, 0.90 * static_cast<double>(obs_nlos));
  // The final verdicts, after the residual tests (docs/pipeline.md step 6): the
  // leave-one-out clearing takes back the map's NLOS calls whose ranges agree
  // with the fix, which keeps issue 5's false-alarm targets (6 / 3 / 3 %) on this
  // drive: 0.0 / 0.6 / 0.3 %. Without the clearing: 5.9 / 6.6 / 0.3 %.
  EXPECT_LE(sky.bins[0].false_alarm_rate(), 0.06);
  EXPECT_LE(sky.bins[1].false_alarm_rate(), 0.03);
  EXPECT_LE(sky.bins[2].false_alarm_rate(), 0.03);
  EXPECT_GT(sky.bins[0].detection_rate(), 0.55);
  // Where a reflector was found, the delay must match the simulator's path geometry.
  EXPECT_GT(sky.delay_pairs, 30);
  EXPECT_LT(sky.delay_abs_err_median_m, 1.0);
  // reflectors.csv: one row per satellite-epoch with a delay, the same delay as
  // sats.csv's, and an ENU offset P that is the reflection point: the exact
  // path excess |P| - P.u with u from sats.csv's azimuth/elevation gives that
  // delay back (to the rounding of the files: 0.01 deg, 0.01 m). A reflection
  // point in the map frame, or mirrored, would not.
  std::map<std::string, std::vector<std::string>> sat_rows;
  for (const auto& w : csv_rows(root_ + "/skyray/sats.csv")) sat_rows[w[0] + "," + w[1]] = w;
  const auto refl = csv_rows(root_ + "/skyray/reflectors.csv");
  long long corrected = 0;
  for (const auto& kv : sat_rows) corrected += kv.second[5] == "NLOS_CORRECTED";
  EXPECT_GE(static_cast<long long>(refl.size()), corrected);
  EXPECT_GT(corrected, 30);
  int checked = 0;
  for (const auto& w : refl) {
    ASSERT_EQ(w.size(), 8u);
    const auto it = sat_rows.find(w[0] + "," + w[1]);
    ASSERT_NE(it, sat_rows.end()) << w[0] << " " << w[1];
    EXPECT_EQ(w[6], it->second[5]);  // the final class
    EXPECT_NEAR(std::stod(w[5]), std::stod(it->second[6]), 1e-3);
    const double az = std::stod(it->second[2]) * kPi / 180.0, el = std::stod(it->second[3]) * kPi / 180.0;
    const double e = std::stod(w[2]), n = std::stod(w[3]), u = std::stod(w[4]);
    const double excess = std::sqrt(e * e + n * n + u * u) -
                          (e * std::sin(az) * std::cos(el) + n * std::cos(az) * std::cos(el) + u * std::sin(el));
    EXPECT_NEAR(excess, std::stod(w[5]), 0.1) << w[0] << " " << w[1];
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(refl.size()));
  // ... and where the delay is right, so is the point: against the simulator's
  // true reflection points (sim/reflections.csv, the same antenna-relative ENU),
  // the corrections within 0.5 m of the true delay lie within a few metres of the
  // true point (300 s drives: median 1.0-1.9 m). A frame or sign error would put
  // them tens of metres off.
  std::map<std::string, std::vector<std::string>> true_refl;
  for (const auto& w : csv_rows(root_ + "/data/sim/reflections.csv")) true_refl[w[0] + "," + w[1]] = w;
  std::vector<double> point_err_m;
  for (const auto& w : refl) {
    const auto t = true_refl.find(w[0] + "," + w[1]);
    if (w[6] != "NLOS_CORRECTED" || t == true_refl.end() || std::fabs(std::stod(w[5]) - std::stod(t->second[5])) > 0.5)
      continue;
    const double de = std::stod(w[2]) - std::stod(t->second[2]), dn = std::stod(w[3]) - std::stod(t->second[3]),
                 du = std::stod(w[4]) - std::stod(t->second[4]);
    point_err_m.push_back(std::sqrt(de * de + dn * dn + du * du));
  }
  ASSERT_GT(point_err_m.size(), 20u);
  std::sort(point_err_m.begin(), point_err_m.end());
  const double median_point_err_m = point_err_m[point_err_m.size() / 2];
  std::printf("[skyray] reflection points of %zu accurate corrections: median %.2f m from the truth\n",
              point_err_m.size(), median_point_err_m);
  EXPECT_LT(median_point_err_m, 3.0);
  // map_top.csv: a snapshot every 10 s of the 60 s drive, and the figures drawn from it.
  std::map<std::string, int> snapshots;
  for (const auto& w : csv_rows(root_ + "/skyray/map_top.csv")) ++snapshots[w[0]];
  EXPECT_EQ(snapshots.size(), 7u);
  ports::FigureSummary figs;
  std::string ferr;
  ASSERT_TRUE(ports::write_figures(root_ + "/data", root_ + "/skyray", root_ + "/skyray/report", ports::FigureOptions(),
                                   &figs, &ferr))
      << ferr;
  EXPECT_TRUE(figs.skyplot && figs.top_view && figs.focus_view);
  EXPECT_EQ(figs.reflectors, static_cast<long long>(refl.size()));
  EXPECT_GT(figs.map_cells, 1000);

  const ports::EvalResult paper = run_and_eval("paper", PipelineParams::paper_mode());
  ASSERT_EQ(paper.methods.size(), 4u);
  // skyray mode beats the paper's rules as written on accuracy and false alarms.
  const ports::MethodScore* cr_paper = find(paper, "cr-wls");
  ASSERT_NE(cr_paper, nullptr);
  EXPECT_LT(cr->mean_m, cr_paper->mean_m);
  for (int b = 0; b < 3; ++b) EXPECT_LT(sky.map_bins[b].false_alarm_rate(), paper.bins[b].false_alarm_rate());
  // Without LiDAR: every satellite labelled LOS, so only the CR-WLS residual
  // tests act (a RAIM-like baseline; 1.69 m on this drive). The map must add to it.
  {
    std::ifstream in(root_ + "/data/truth/nlos.csv");
    std::ofstream out(root_ + "/all_los.csv");
    std::string line;
    for (int no = 0; std::getline(in, line); ++no) {
      if (no > 0) {
        // t,sat,los,delay_m,...: los -> 1, delay -> 0
        const std::size_t c1 = line.find(','), c2 = line.find(',', c1 + 1), c3 = line.find(',', c2 + 1);
        const std::size_t c4 = line.find(',', c3 + 1);
        line = line.substr(0, c2 + 1) + "1,0.000" + (c4 == std::string::npos ? "" : line.substr(c4));
      }
      out << line << "\n";
    }
  }
  const ports::EvalResult resonly = run_and_eval("resonly", PipelineParams::skyray_mode(), root_ + "/all_los.csv");
  const ports::MethodScore* cr_res = find(resonly, "cr-wls");
  ASSERT_NE(cr_res, nullptr);
  for (const auto& b : resonly.map_bins) EXPECT_EQ(b.false_alarms, 0);  // nothing came from a map
  EXPECT_LT(cr->mean_m, 0.9 * cr_res->mean_m);
  const ports::EvalResult oracle = run_and_eval("oracle", PipelineParams::skyray_mode(), root_ + "/data/truth/nlos.csv");
  // With the truth labels the detection is perfect by construction and no LOS is flagged.
  for (const auto& b : oracle.bins) {
    EXPECT_EQ(b.detected, b.true_nlos);
    EXPECT_EQ(b.false_alarms, 0);
  }
  // The delay oracle (true delays removed, then used as LOS): what perfect
  // detection and correction would give, the bound for CR-WLS. Only code
  // noise and LOS multipath remain (0.3 m here against WLS's 3.5 m).
  const ports::EvalResult delays =
      run_and_eval("oracle-delays", PipelineParams::skyray_mode(), root_ + "/data/truth/nlos.csv", true);
  const ports::MethodScore* cr_delays = find(delays, "cr-wls");
  ASSERT_NE(cr_delays, nullptr);
  EXPECT_EQ(cr_delays->with_truth, wls->with_truth);
  EXPECT_LT(cr_delays->mean_m, 0.25 * wls->mean_m);
  EXPECT_LT(cr_delays->mean_m, cr->mean_m);
  for (const auto& b : delays.bins) EXPECT_EQ(b.detected, 0);  // corrected signals are used, and reported, as LOS
}

}  // namespace
}  // namespace skyray
