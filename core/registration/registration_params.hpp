// Every threshold of the built-in scan-to-map registration (issue 8), with its
// default and unit (one parameters struct, PX4-ECL style). It replaces the
// paper's ground-constrained LOAM variant (Wen & Hsu, Alg. 1 step 2-1): each
// sweep is registered against a local map of the last frames, so the
// sliding-window map can be anchored without an external odometry.
#pragma once
#include <cstdint>

namespace skyray {

struct RegistrationParams {
  // --- preprocessing ----------------------------------------------------------
  bool motion_compensation = true;   ///< de-skew each point with its firing time (off: rigid sweep)
  std::uint32_t warmup_frames = 3;   ///< sweeps registered rigidly before the velocity is known [-]
  double min_range_m = 2.5;          ///< closer returns (roof rack, ego car) are dropped [m]
  double max_range_m = 100.0;        ///< farther returns are dropped [m]
  double map_downsample_m = 0.5;     ///< per-frame voxel filter for points entering the local map [m]
  double source_downsample_m = 1.0;  ///< per-frame voxel filter for the points being registered [m]
  // --- local map --------------------------------------------------------------
  double voxel_size_m = 1.0;         ///< edge of a plane voxel (moments -> mean, normal) [m]
  std::uint32_t min_plane_points = 4;  ///< a voxel needs this many points for a plane (a 1 m plane gets ~4 per sweep at 0.5 m downsampling) [-]
  double max_planarity = 0.08;       ///< smallest / middle covariance eigenvalue below this = plane [-]
  double min_plane_extent_m = 0.12;  ///< sqrt(middle eigenvalue) above this (rejects a single scan line) [m]
  std::uint32_t min_plane_frames = 3;  ///< sweeps that must have seen a voxel before it is matched (movers) [-]
  // --- Gauss-Newton -----------------------------------------------------------
  std::uint32_t max_iterations = 12;
  double convergence_m = 1e-4;       ///< stop when the update moves a point at 10 m less than this [m]
  double initial_threshold_m = 2.0;  ///< correspondence threshold of the first sweeps (speed unknown) [m]
  double min_threshold_m = 0.25;     ///< adaptive threshold clamp [m]
  double max_threshold_m = 1.0;
  double threshold_sigmas = 3.0;     ///< threshold = this x RMS model deviation (KISS-ICP's idea)
  // --- priors and the ground constraint ---------------------------------------
  double tilt_prior_sigma_deg = 0.1;  ///< AHRS roll/pitch (absolute: gravity does not drift) [deg]
  double yaw_prior_sigma_deg = 2.0;   ///< AHRS yaw change since the last frame (relative; biased heading) [deg]
  double ground_max_radius_m = 20.0;  ///< ground fit uses points this close (horizontally) [m]
  double ground_min_radius_m = 3.0;
  double ground_band_m = 0.3;         ///< |height - expected road height| below this = ground candidate [m]
  double ground_weight = 2.0;         ///< weight of a road point tied to a road voxel, x a facade point's [-]
  std::uint32_t min_ground_points = 50;
  double ground_normal_max_deg = 8.0;  ///< map voxels with normals within this of vertical are ground [deg]
  // --- degeneracy --------------------------------------------------------------
  std::uint32_t min_source_points = 300;    ///< fewer downsampled points: "too few points", pose = prediction
  std::uint32_t min_correspondences = 100;  ///< fewer point-to-plane matches: same fallback
  /// A fallback sweep is not added to the local map (it would smear it); after
  /// this many in a row the map is restarted from the prediction instead [-]
  std::uint32_t max_fallbacks_before_restart = 5;
  /// Per-correspondence information of the weakest direction (eigenvalue of the
  /// 6x6 Hessian with rotations scaled by degeneracy_length_m, divided by the
  /// correspondence count) below this = that direction is degenerate [-]
  double min_eigen_per_point = 1e-3;
  double degeneracy_length_m = 10.0;  ///< a rotation of 1 rad counts as this displacement [m]
};

}  // namespace skyray
