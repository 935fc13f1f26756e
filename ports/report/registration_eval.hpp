// Accuracy of the built-in registration against the simulator's exact LiDAR
// poses (truth/lidar_poses.tum), issue 8 "Done when" 1: over every window of
// window_s seconds (starting at each whole second), KITTI-style relative
// errors of the window's relative pose:
//   translation error [%]  = |t_rel_est - t_rel_true| / path length,
//   rotation error [deg/m] = angle(R_rel_true^T R_rel_est) / path length,
//   vertical drift [m]     = ENU-up component of the relative translation error
//                            (the true attitude at the window start maps it to ENU).
// Relative poses do not depend on the map frame, so no alignment is needed.
#pragma once
#include <string>
#include <vector>

#include "core/pipeline/pose_interpolation.hpp"
#include "ports/lidar_io/builtin_odometry.hpp"

namespace skyray::ports {

struct WindowError {
  double t0_s = 0.0, path_m = 0.0;
  double translation_pct = 0.0, rotation_deg_per_m = 0.0, vertical_m = 0.0;
};

struct RegistrationAccuracy {
  std::vector<WindowError> windows;  ///< windows with path >= min_path_m
  double mean_translation_pct = 0.0, max_translation_pct = 0.0;
  double mean_rotation_deg_per_m = 0.0, max_rotation_deg_per_m = 0.0;
  double mean_abs_vertical_m = 0.0, max_abs_vertical_m = 0.0;
};

/// est and truth sorted by time; truth is interpolated at the estimate's times.
RegistrationAccuracy evaluate_registration(const std::vector<TimedPose>& est, const std::vector<TimedPose>& truth,
                                           double window_s = 20.0, double min_path_m = 10.0);

/// `skyray_registration_eval <dataset-dir>... [--window-s 20]`: runs the
/// built-in registration on each dataset, prints a markdown table; exit 0 / 2.
int run_registration_eval(int argc, char** argv);

}  // namespace skyray::ports
