// Two `skyray run` folders of the same dataset side by side (issue 8, "Done
// when" 2: built-in registration vs the true LiDAR poses): agreement of the
// per-satellite-epoch classes in sats.csv, and each run's CR-WLS mean 2D error
// from `evaluate_run`.
#pragma once
#include <string>

namespace skyray::ports {

struct ClassAgreement {
  long long compared = 0;     ///< (t, sat) rows in both runs, classified (not BELOW_MASK / NO_EPHEMERIS) in either
  long long same_class = 0;   ///< identical class (LOS_DEFAULT counted as LOS, as `skyray eval` does)
  long long same_los_nlos = 0;  ///< same LOS / NLOS decision
  long long only_in_one = 0;  ///< rows present in one run only
  double class_share() const { return compared > 0 ? static_cast<double>(same_class) / static_cast<double>(compared) : 0.0; }
  double los_nlos_share() const { return compared > 0 ? static_cast<double>(same_los_nlos) / static_cast<double>(compared) : 0.0; }
};

/// False with *err set when a sats.csv cannot be read.
bool compare_sat_classes(const std::string& run_a, const std::string& run_b, ClassAgreement* out, std::string* err);

/// `skyray_compare_runs <dataset-dir> <run-a> <run-b>`: prints class agreement
/// and the CR-WLS mean 2D error of both runs (ratio b/a); exit 0 / 2.
int run_compare_runs(int argc, char** argv);

}  // namespace skyray::ports
