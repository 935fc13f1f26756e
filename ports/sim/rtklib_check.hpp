// Independent check of a simulated dataset with Debian RTKLIB (rnx2rtkp
// 2.4.3 b34): single point positioning with broadcast ephemerides, Klobuchar
// and Saastamoinen, compared against truth/truth.csv.
#pragma once
#include <string>

namespace skyray::sim {

struct RtklibCheck {
  int epochs_obs = 0;      ///< epochs in the obs file (= truth rows at whole seconds)
  int epochs_solved = 0;
  int epochs_compared = 0;
  double mean_2d_m = 0.0, max_2d_m = 0.0;
  double mean_3d_m = 0.0, max_3d_m = 0.0;
};

/// Writes <dataset>/sim/spp.conf, runs rnx2rtkp into <dataset>/sim/rtklib.pos
/// and compares. elmask_deg: RTKLIB elevation mask. False + *err on failure.
bool run_rtklib_check(const std::string& dataset_dir, double elmask_deg, RtklibCheck* out, std::string* err);

std::string format_rtklib_check(const RtklibCheck& c);

/// `skyray_sim_tool rtklib-check <dataset-dir> [--elmask-deg D]`.
int run_rtklib_check_command(int argc, char** argv);

}  // namespace skyray::sim
