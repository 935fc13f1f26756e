// Ground truth for "was the NLOS blocking point inside the space the LiDAR
// observed" (issue 5: detection >= 90 % of the NLOS whose direct ray is
// blocked inside observed space). The map can only know what a beam saw: a
// satellite's direct ray that first enters a facade above the LiDAR's top beam
// (or beyond its range, or behind another object) is blocked by something
// the map never held.
//
// Rule: the point P where the direct ray first enters an object is observed at
// drive time t when, from one of the LiDAR poses of the sliding window (t, t -
// step, ... t - window), P lies within [min_range, max_range], inside the
// vertical field of view (between the lowest and highest laser elevation, in
// the tilted LiDAR frame), and the first thing a beam toward P hits is P's own
// surface (within tolerance_m). The scan's horizontal and vertical beam
// spacing is not modelled (a moving LiDAR sweeps every elevation between two
// lasers within a few frames). A moving blocker (a bus) counts only from the
// pose at t: earlier frames saw it elsewhere.
#pragma once
#include <Eigen/Core>

#include "ports/sim/lidar_model.hpp"
#include "ports/sim/scene.hpp"
#include "ports/sim/vehicle_rig.hpp"

namespace skyray::sim {

struct CoverageOptions {
  double window_s = 20.0;    ///< N_sw = 200 frames at 10 Hz
  double step_s = 0.5;       ///< poses tried within the window
  double tolerance_m = 0.3;  ///< first beam hit this close to P counts as P's surface
};

bool point_observed_by_lidar(const Scene& scene, const VehicleRig& rig, const LidarModel& model, double t_s,
                             const Eigen::Vector3d& p_enu, bool moving_blocker, const CoverageOptions& opt,
                             QueryScratch* scratch);

}  // namespace skyray::sim
