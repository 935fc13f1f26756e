// Every threshold of the sliding-window map, the ray marcher and the reflector
// search, with its default and unit (PX4-ECL "one parameters struct" style).
// Defaults are argued in docs/map.md; the paper (Wen & Hsu) gives only
// N_sw = 200 and D_thres = 250 m, the rest are docs/algorithms.md section 4 [REC].
#pragma once
#include <cstdint>

#include "skyray/config.hpp"

namespace skyray {

/// How Alg. 2 decides "blocked" along a ray.
enum class MarchMode : std::uint8_t {
  kFixedStep,  ///< paper Alg. 2: steps of step_m, neighbourhood count > count_threshold
  kVoxelDda,   ///< exact voxel traversal (Amanatides-Woo 3D-DDA), voxel count > dda_count_threshold
};

/// Points counted as N_k around a fixed-step march point.
enum class Neighbourhood : std::uint8_t {
  k2x2x2,  ///< the 8 voxels nearest the point: a 2-voxel cube containing the sphere of radius v/2
  k3x3x3,  ///< the point's voxel and its 26 neighbours (KISS-ICP stencil): contains the sphere of radius v
};

/// How the NLOS delay is computed from the reflection point P (relative to the antenna).
enum class DelayModel : std::uint8_t {
  kGeneral,    ///< docs/algorithms.md section 3: delta = |P| - P.u (exact for a specular point)
  kPaperEq6,   ///< paper eq. 6 taken literally: |P| sec(e) (1 + cos 2e) = 2 |P| cos(e)
};

/// Which candidate of Alg. 3 wins.
enum class ReflectorRule : std::uint8_t {
  kClosest,    ///< paper Alg. 3 step 5: the candidate closest to the antenna
  kSpecular,   ///< beyond the paper (c): closest candidate whose local plane mirrors the satellite ray
};

struct MapParams {
  // --- grid -----------------------------------------------------------------
  double voxel_size_m = config::kVoxelSizeM;  ///< edge of a hash voxel [m] (skyray/config.hpp); 0.25..1.0 accepted
  std::uint32_t max_probe = 32;     ///< linear-probing bound [slots]; full policy: point dropped+counted
  double max_load = 0.85;           ///< new voxels refused above this fill ratio of the table [-]
  // --- insert-time filters (all evaluated in the LiDAR frame) ---------------
  double max_range_m = 120.0;       ///< points farther than this from the sensor are dropped [m]
  double min_range_m = 0.5;         ///< points closer than this are dropped (mount, rain) [m]
  double lidar_height_m = 1.9;      ///< LiDAR origin above the road plane [m]
  double ground_band_m = 0.25;      ///< points below road plane + band are ground, dropped [m]
  double ego_min_x_m = -3.0, ego_max_x_m = 2.0;   ///< ego-vehicle crop box, LiDAR frame [m]
  double ego_min_y_m = -1.2, ego_max_y_m = 1.2;
  double ego_min_z_m = -2.5, ego_max_z_m = 0.3;
  double downsample_m = 0.0;        ///< per-frame voxel filter edge; 0 = off [m]
  double max_pose_jump_m = 50.0;    ///< larger jump between frames clears the window [m]
  double quat_norm_tolerance = 1e-2;  ///< | |q| - 1 | up to this is renormalised, above: frame rejected
  /// Motion compensation (core/map/sweep_motion.hpp): with per-return firing
  /// times in the frame, each return is moved into the sweep start's frame
  /// before it is stored and before its carving beam is cast. Off = rigid
  /// sweeps, for comparison (docs/map.md "Motion compensation").
  bool motion_compensation = true;
  double max_point_time_s = 0.25;   ///< |firing time| above this (or NaN) drops the return (bad_time) [s]
  /// The de-skew and the rotation into the map are one affine map per firing
  /// time, reused for the returns fired soon after, as long as the reuse moves
  /// no return more than this (sweep_motion.hpp SweepMapTransform; 2 mm is a
  /// fifth of the cm packing's step, and a twentieth of the second-order
  /// de-skew's own error at 1 rad/s and 100 m). 0: evaluated per return [m].
  double deskew_hold_error_m = 0.002;
  // --- ray march (Alg. 2) ----------------------------------------------------
  MarchMode march_mode = MarchMode::kFixedStep;
  double step_m = 0.5;              ///< Delta d_pix [m]
  double max_distance_m = 250.0;    ///< D_thres [m]
  Neighbourhood neighbourhood = Neighbourhood::k2x2x2;  ///< N_k stencil (paper: radius search)
  std::uint32_t count_threshold = 2;  ///< N_thres: blocked when N_k > this [points]
  std::uint32_t dda_count_threshold = 1;  ///< DDA: blocked when a voxel count > this [points]
  double start_offset_m = 0.5;      ///< first step from the antenna [m]
  /// Local-top exit (fixed step): a climbing ray with no occupied brick left at
  /// or above its height (less the (b) column depth) along the rest of its way
  /// to the map's top stops there as it would have at the top, same answer and
  /// profile, fewer steps. Taken from this many steps on, so that a ray which
  /// leaves the top within fewer steps (the pipeline's LOS_DEFAULT, its
  /// los_default_max_steps must stay below this) counts the same steps [-].
  std::uint32_t local_top_exit_min_steps = 3;
  // --- reflector search (Alg. 3) --------------------------------------------
  double azimuth_res_deg = 1.0;     ///< alpha_res [deg]
  double clearance_offset_m = 1.0;  ///< restart of the clearance march beyond P toward the satellite [m]
  ReflectorRule reflector_rule = ReflectorRule::kClosest;
  /// Sweep azimuth within +-90 deg of (satellite azimuth + 180 deg): the reflector
  /// must lie on the far side from the satellite (docs/algorithms.md section 4 option).
  bool require_facing = true;
  DelayModel delay_model = DelayModel::kGeneral;
  double specular_tolerance_deg = 5.0;  ///< mirrored satellite ray vs. ray to the antenna [deg]
  std::uint32_t specular_min_points = 6;  ///< plane fit needs this many points in the 3x3x3 block
  /// Beyond the paper (d): a sweep ray of Alg. 3 that enters never-observed space
  /// right above an occupied column ((b)'s "likely blocked") meets the upward
  /// continuation of that column's wall. The plane fitted at the column's top
  /// voxel, if within extended_wall_max_tilt_deg of vertical, is intersected with
  /// the sweep ray; the intersection is a candidate like a seen point (clearance
  /// march, specular check against that plane) and is marked extended_wall. The
  /// pipeline weighs and gates such corrections (PipelineParams::extended_wall_*).
  bool reflector_extends_walls = false;
  double extended_wall_max_tilt_deg = 10.0;  ///< [deg]
  /// The sweep looks this many voxels (20 m at 0.5 m) below a step for the wall's
  /// top, and above the window's highest voxel by as much; detection keeps
  /// unobserved_column_depth. 20 / 40 / 80 gave `medium` CR/WLS 0.292 / 0.289 /
  /// 0.294, `deep` 0.973 / 0.972 / 0.974 (docs/pipeline.md "Measured" item 9) [-].
  std::uint32_t extended_wall_depth_voxels = 40;
  /// With (b), fixed-step march: a climbing ray stops at the window's top plus
  /// unobserved_column_depth instead of at the top (the DDA march keeps its exit). Off for detection (with it and a 40-voxel depth, medium's
  /// false alarms at 0-30 deg rose several-fold); the sweep of (d) sets it.
  bool unobserved_above_map_top = false;
  // --- beyond the paper (a): free-space carving -------------------------------
  bool carving = true;              ///< beams clear the occupied voxels they pass
  double carve_margin_m = 1.0;      ///< stop carving this far before a beam's return [m]
  double carve_max_range_m = 60.0;  ///< carve at most this far along a beam (no-return beams too) [m]
  std::uint32_t carve_beams_per_frame = 2048;  ///< carving budget: beams of a frame evenly subsampled to this; 0 = all [-]
  std::uint32_t carve_frame_stride = 1;  ///< carve with every n-th frame; >1 leaves fresh trails of movers [-]
  bool carve_ego_volume = true;     ///< the vehicle's own box (at each pose) is free space
  /// With carve_ego_volume, the carved box reaches up to this height above the
  /// road (if above ego_max_z_m): the column over the vehicle's footprint is free
  /// up to the headroom any road keeps clear (bridges and gantries: >= 4.5 m in
  /// the EU, 5.1 m in Hong Kong). What the map holds there is a vehicle that drove
  /// through the lane before this one, typically the roof and rear of a bus
  /// ahead, which no later beam can carve (the LiDAR looks at most ~11 deg up) [m].
  double ego_sweep_top_m = 4.5;
  /// ... and this far to either side of the LiDAR (LiDAR frame y; at least the
  /// ego box's own width). The vehicle that drove the lane before this one may
  /// be wider than the ego box and further to one side of the lane: a bus
  /// (2.55 m wide, half 1.28 m) 0.5 m off the car's line leaves the top of its
  /// side up to 1.8 m beside the LiDAR; a 3.5 m lane is 1.75 m each side of
  /// its centre. docs/map.md "(a) Free-space carving" has the measurements [m].
  double ego_sweep_half_width_m = 1.8;
  /// Transient returns: a voxel hit by one short run of frames (span < transient_max_span_frames)
  /// and by none of the transient_delay_frames frames after it is retired like a carved
  /// one. A bus driving ahead leaves such a trail right above the ego's later path,
  /// where no beam of a later frame can carve it (the LiDAR looks at most ~11 deg up).
  /// Static surfaces near the sensor are hit frame after frame, so they keep a long span.
  bool transient_removal = true;
  std::uint32_t transient_max_span_frames = 3;  ///< presence shorter than this many frames is transient [-]
  std::uint32_t transient_delay_frames = 3;     ///< frames without a new hit before retiring [-]
  double transient_max_range_m = 30.0;          ///< only voxels this close to the frame's sensor [m]
  // --- beyond the paper (b): unobserved space ---------------------------------
  bool unobserved_outcome = true;   ///< report "likely blocked" above occupied, never-observed columns
  /// A reflector's leg toward the satellite may cross never-observed space above an
  /// occupied column (the usual case over the facade across a canyon); false: it must be LOS.
  bool clearance_accepts_unobserved = false;
  /// The leg's march looks this many voxels (40 m at 0.5 m) down for an
  /// unobserved column top, and as far above the window's top; 0: as detection
  /// (unobserved_column_depth). Detection keeps a shallow look-down because a
  /// false alarm de-weights a good range; a correction needs the leg to be
  /// clear with some confidence, and in a canyon the leg from a low face the
  /// LiDAR saw climbs over the facade across the street far above its highest
  /// observed voxel, where the real building blocks it. Sweep over the six
  /// 300 s drives (tests/tools/clearance_depth_sweep.py, docs/pipeline.md
  /// "Measured" item 12), depth 0 / 40 / 80 / 120 / 160: medium CR/WLS 0.289 /
  /// 0.273 / 0.271 / 0.271 / 0.275, deep median delay error on seed 2 4.88 /
  /// 4.52 / 1.37 / 1.37 / 1.37 m, deep CR/WLS median 0.954 / 0.954 / 0.959 /
  /// 0.967 / 0.971 [-].
  std::uint32_t clearance_column_depth_voxels = 80;
  std::uint32_t unobserved_column_depth = 16;  ///< look this many voxels down for the column top [-]
  /// A return whose point, raised by fov_top_margin_voxels, still lies inside the
  /// frame's vertical field of view (below its highest beam) marks its voxel's
  /// top as observed: the beams above it passed over the voxel (or returned from
  /// behind it), so a column ending there really ends there (b). Without it only
  /// the carving subsample marks tops, and most roof edges stay "unobserved".
  bool fov_marks_observed_top = true;
  double fov_top_margin_voxels = 0.5;  ///< how far above the point the field of view must reach [voxels]
  /// The unobserved-space outcome is not given closer than this horizontally to the
  /// ray's start. There, an occupied column whose top the LiDAR never saw is mostly a
  /// vehicle in the next lane (a 4.4 m bus roof 5 m away is 26 deg up, far above the
  /// +10.7 deg field of view), not a facade taller than what was seen [m].
  double unobserved_min_distance_m = 5.0;
  /// The column under the unobserved space must stand on the ground: occupied voxels
  /// from its top down to within grounded_column_foot_m of the road (the road under the
  /// window frame nearest to the column), with no run of more than
  /// grounded_column_max_gap_voxels empty ones. Walls do; tree crowns (their lowest leaves
  /// 2.5-3.5 m above the road) and a bus side whose lower part was carved away do not, and
  /// the wall-continues-upward premise of (b) is wrong over them (docs/map.md).
  bool unobserved_requires_grounded_column = true;
  double grounded_column_foot_m = 2.0;               ///< [m] above the road
  std::uint32_t grounded_column_max_gap_voxels = 4;  ///< longest run of empty voxels in the column [-]
  /// The grounded test is applied only while the car moves: its sensor travelled at
  /// least grounded_column_min_travel_m over the last grounded_column_travel_frames
  /// frames. Standing still, the lower part of a facade stays hidden behind trees,
  /// parked cars and buses from the one place the window sees it from, and the
  /// test would take its verdict away (docs/map.md "Standing still"). 0 m: always.
  double grounded_column_min_travel_m = 5.0;
  std::uint32_t grounded_column_travel_frames = 50;
  /// ... and, once the window looked at the column from unobserved_column_min_view_m
  /// or farther, its top must rise above the tallest road vehicle: the upper face of
  /// its top voxel higher than unobserved_column_min_height_m above the road. A
  /// vehicle alongside is never seen from above, so its top is "unobserved", and it
  /// stands on the ground too; a facade seen from 20 m or farther shows more than
  /// 5.7 m to the +10.7 deg beam, unless something hid it. Standing still, the
  /// window saw everything from one place: a wall beside the car then shows no more
  /// than a van, and the test is not applied (the premise of (b) is kept).
  /// min_height 0 switches the test off [m].
  double unobserved_column_min_height_m = 4.5;
  double unobserved_column_min_view_m = 20.0;

  /// The paper's method literally: every improvement off.
  static MapParams paper() {
    MapParams p;
    p.carving = false;
    p.carve_ego_volume = false;
    p.transient_removal = false;
    p.unobserved_outcome = false;
    p.reflector_rule = ReflectorRule::kClosest;
    p.require_facing = false;
    // docs/algorithms.md section 4 defaults for the paper's unstated values:
    // neighbour radius = step = 0.5 m (-> the 2x2x2 stencil), N_thres = 3.
    p.neighbourhood = Neighbourhood::k2x2x2;
    p.count_threshold = 3;
    p.delay_model = DelayModel::kPaperEq6;
    p.clearance_column_depth_voxels = 0;  // no (b) in the paper; stated for clarity
    return p;
  }
};

}  // namespace skyray
