// `skyray eval`: scores a run folder against the dataset's truth (docs/cli.md):
// 2D error mean/std/max/availability per method; NLOS detection rate and false
// alarm rate by elevation bin (0-30, 30-60, 60-90 deg) against nlos.csv; the
// estimated vs true NLOS delay; report.md, report.json and SVG figures.
#pragma once
#include <string>
#include <vector>

namespace skyray::ports {

struct MethodScore {
  std::string method;
  int epochs = 0, solved = 0, with_truth = 0;
  double mean_m = 0, std_m = 0, max_m = 0, median_m = 0, p95_m = 0;
  double availability = 0;  ///< solved ("ok") epochs / epochs
  std::vector<double> t_s, err_m;  ///< per solved epoch with truth
};

struct ElevationBinScore {
  double lo_deg = 0, hi_deg = 0;
  long long true_nlos = 0, detected = 0;  ///< true NLOS, and of those classified NLOS
  long long true_los = 0, false_alarms = 0;
  double detection_rate() const { return true_nlos > 0 ? static_cast<double>(detected) / static_cast<double>(true_nlos) : 0.0; }
  double false_alarm_rate() const { return true_los > 0 ? static_cast<double>(false_alarms) / static_cast<double>(true_los) : 0.0; }
};

struct EvalResult {
  std::vector<MethodScore> methods;
  ElevationBinScore bins[3];
  /// The same scores counting only the map's verdicts (sats_source.csv rows
  /// marked `residual` count as LOS); has_map_bins when that file exists.
  ElevationBinScore map_bins[3];
  bool has_map_bins = false;
  /// Detection among the NLOS whose direct ray is blocked inside the space the
  /// LiDAR observed (the simulator's sim/nlos_observed.csv; issue 5's >= 90 %
  /// item): all verdicts, and the map's alone. Only true_nlos/detected are used.
  ElevationBinScore observed_bins[3];
  ElevationBinScore observed_map_bins[3];
  bool has_observed = false;
  long long nlos_labelled_unobserved = 0;  ///< matched NLOS the file marks as blocked outside observed space
  long long matched_sats = 0;  ///< sats.csv rows with a known nlos.csv label
  long long delay_pairs = 0;   ///< NLOS_CORRECTED rows whose truth is reflected with a delay
  double delay_err_median_m = 0, delay_err_mean_m = 0, delay_abs_err_median_m = 0;
  std::vector<double> delay_true_m, delay_est_m;
};

/// False with a one-line message on bad input. Methods whose CSV is absent are skipped.
bool evaluate_run(const std::string& dataset_dir, const std::string& run_dir, EvalResult* out, std::string* err);
/// report.md, report.json, error_2d.svg, error_cdf.svg, delay.svg into report_dir (created).
bool write_report(const EvalResult& r, const std::string& report_dir, std::string* err);

}  // namespace skyray::ports
