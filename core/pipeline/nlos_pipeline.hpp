// The 3D-LiDAR-aided positioning pipeline, one GNSS epoch at a time
// (Wen & Hsu, section III-V):
//   1. the host inserts every LiDAR frame with time <= t (insert_frame): the
//      pose of L comes from the odometry track, interpolated to the frame time;
//   2. attitude (B -> ENU, slerp) and odometry pose at t give the antenna
//      position and the ENU -> map rotation (core/map/ray_frame.hpp, eq. 1-2);
//   3. an approximate position (all-satellite WLS, else the previous fix)
//      gives each satellite's azimuth/elevation;
//   4. each satellite's ray is marched (Alg. 2) and, when blocked, a reflector
//      searched (Alg. 3): LOS / LOS_DEFAULT / NLOS_CORRECTED / NLOS_DEWEIGHTED;
//   5. the four methods (method_adjust.hpp) are solved from that one pass.
// Memory: the map lives in the caller's storage; the odometry and attitude
// tracks are caller-owned spans; everything else is inside this object.
// No heap, no I/O.
#pragma once
#include <cstdint>

#include "core/common/span.hpp"
#include "core/geo/wgs84.hpp"
#include "core/map/lidar_frame.hpp"
#include "core/map/ray_marcher.hpp"
#include "core/map/sliding_window_map.hpp"
#include "core/pipeline/method_adjust.hpp"
#include "core/pipeline/pipeline_params.hpp"
#include "core/pipeline/pose_interpolation.hpp"
#include "core/pipeline/sat_class.hpp"
#include "core/solver/spp_solver.hpp"

namespace skyray {

struct PipelineSensors {
  Span<const TimedPose> odometry;  ///< pose of L in the odometry (= map) frame
  Span<const TimedPose> attitude;  ///< rotation B -> ENU (translation unused)
  Eigen::Quaterniond q_body_lidar = Eigen::Quaterniond::Identity();  ///< L -> B
  Eigen::Vector3d lidar_in_body_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d antenna_in_body_m = Eigen::Vector3d::Zero();
};

/// Oracle labels per measurement of an epoch (nlos.csv `los`).
enum class OracleLabel : std::int8_t { kUnknown = -1, kBlocked = 0, kClear = 1 };

struct SatVerdict {
  SatId sat;
  AzEl azel;
  double cn0_dbhz = 0.0;
  SatClass cls = SatClass::kNoEphemeris;
  RayOutcome outcome = RayOutcome::kLos;
  bool has_delay = false;
  double delay_m = 0.0;
  /// The map found a reflector but the CR-WLS residual contradicted its delay
  /// (PipelineParams::validate_corrections): cls became kNlosDeweighted.
  bool correction_rejected = false;
  bool residual_flagged = false;  ///< called LOS by the map, de-weighted by the CR-WLS residual test
  /// Called NLOS (de-weighted) by the map, LOS by the CR-WLS leave-one-out residual
  /// (PipelineParams::nlos_clear_residual_m): cls became kLos.
  bool residual_cleared = false;
  bool extended_wall = false;  ///< the correction's reflector lies on a wall extended into unobserved space (map (d))
  /// Reflection point minus the antenna in ENU [m], when has_delay (RayVerdict).
  Eigen::Vector3d reflector_offset_enu_m = Eigen::Vector3d::Zero();
  double weight[kNumMethods] = {0, 0, 0, 0};  ///< weight used by each method (0 = not used)
};

/// Why an epoch was not classified, or is weak (docs/pipeline.md "Faults").
/// All false on a healthy epoch; `skyray run` counts each and writes epochs.csv.
struct EpochFaults {
  bool map_stale = false;  ///< no frame yet, or the newest is older than max_map_age_s: not classified
  bool track_gap = false;  ///< attitude or pose farther than max_extrapolation_s from any sample: not classified
  bool few_sats = false;   ///< fewer than min_redundant_sats usable satellites: no redundancy
};

struct EpochOutput {
  Status status = Status::kOk;        ///< kOk; else why no classification was possible
  bool have_approx = false;           ///< an approximate position existed (else every sat is LOS by default)
  double attitude_extrapolated_s = 0.0;
  double pose_extrapolated_s = 0.0;
  bool extrapolation_warning = false; ///< either exceeded params.max_extrapolation_s
  double attitude_nearest_s = 0.0;    ///< distance to the nearest attitude sample (sees gaps inside the track)
  double pose_nearest_s = 0.0;        ///< the same for the odometry track
  double map_age_s = -1.0;            ///< epoch time minus the newest inserted frame's time; < 0: no frame yet
  int n_usable = 0;                   ///< satellites with ephemeris above the mask
  /// The ray frame the satellites were marched in, when ray_frame_valid: the
  /// antenna in the map frame and the ENU-to-map rotation (a caller maps the
  /// window into ENU with them, e.g. the report's top view).
  bool ray_frame_valid = false;
  Eigen::Vector3d antenna_map_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d r_map_enu = Eigen::Matrix3d::Identity();
  EpochFaults faults;
  int n = 0;
  SatVerdict sats[kMaxObsPerEpoch];
  SppSolution sol[kNumMethods];
  std::uint32_t n_nlos = 0, n_corrected = 0;
  std::uint32_t n_corrections_rejected = 0;  ///< corrected satellites turned de-weighted by the residual check
  std::uint32_t n_residual_cleared = 0;      ///< map NLOS verdicts the residual check turned LOS (not in n_nlos)
};

/// Why init() would refuse these parameters (the field, `map.` fields
/// included, and its valid range), or nullptr when they are valid.
const char* pipeline_params_problem(const PipelineParams& params);

/// A correction from an extended wall (map (d)) is a hypothesis about space the
/// LiDAR never saw: in an epoch with fewer than min_usable usable satellites, or
/// fewer than min_los of them called LOS, where a wrong delay moves the fix
/// unchecked, such a satellite is de-weighted instead
/// (PipelineParams::extended_wall_min_usable / _min_los). Returns how many were.
int demote_extended_wall_corrections(EpochOutput* out, int min_usable, int min_los);
/// In an epoch with fewer than min_usable usable satellites every correction, a
/// seen face's too, is de-weighted instead (PipelineParams::correction_min_usable;
/// 0 = off). Returns how many were.
int demote_small_epoch_corrections(EpochOutput* out, int min_usable);

/// Without spare measurements a correction cannot be checked and the geometry
/// alone decides how far it moves the fix (with 3 + one clock per constellation
/// unknowns, 6 satellites of GPS, Galileo and BDS fix the position exactly: a
/// delay estimate a few metres off can move it hundreds of metres). In an epoch
/// whose usable satellites exceed the unknowns by fewer than min_redundancy,
/// every correction is de-weighted instead (PipelineParams::correction_min_redundancy).
/// Returns how many were.
int demote_unchecked_corrections(EpochOutput* out, int min_redundancy);

class NlosPipeline {
 public:
  Status init(const PipelineParams& params, const MapStorageView& storage, const PipelineSensors& sensors);
  /// Points the pipeline at new odometry/attitude spans (same conventions as
  /// PipelineSensors). For a caller whose tracks grow and slide (the ECU keeps
  /// a bounded history of streamed samples); the map and the last fix are kept.
  void set_tracks(Span<const TimedPose> odometry, Span<const TimedPose> attitude);
  const PipelineParams& params() const { return params_; }
  const SlidingWindowMap& map() const { return map_; }

  /// One LiDAR sweep started at t_s (points in L). Its pose is interpolated from
  /// the odometry track; extrapolated_s (may be null) reports the distance outside it.
  /// A sweep farther than max_extrapolation_s from every pose sample is not
  /// inserted (status kNotFound). point_time_s (empty, or one per point: firing
  /// time after t_s) de-skews the sweep with the odometry's motion over it
  /// (sweep_motion_for); InsertReport::motion_compensated says whether it was.
  InsertReport insert_frame(double t_s, Span<const LidarPoint> points, double* extrapolated_s = nullptr,
                            Span<const float> point_time_s = Span<const float>());

  /// Classifies the epoch's satellites and solves the four methods. `oracle`
  /// is empty or has epoch.n labels; known labels replace the map's decision.
  Status process_epoch(const ObsEpoch& epoch, const NavView& nav, Span<const OracleLabel> oracle, EpochOutput* out);

 private:
  /// The odometry's motion of L over the sweep started at t_s from `start`
  /// (the pose there); false when it cannot be known or is implausible.
  bool sweep_motion_for(const InterpolatedPose& start, double t_s, Span<const float> point_time_s,
                        SweepMotion* m) const;
  void classify(const ObsEpoch& epoch, const Eigen::Vector3d& approx_ecef_m, Span<const OracleLabel> oracle,
                EpochOutput* out);
  void validate_corrections(const ObsEpoch& epoch, const NavView& nav, bool labels_given, EpochOutput* out);
  /// Adjusts every measurement for method m from the current classes and solves it.
  void solve_method(Method m, const ObsEpoch& epoch, const NavView& nav, EpochOutput* out);

  PipelineParams params_;
  PipelineSensors sensors_;
  SlidingWindowMap map_;
  SppSolver solvers_[kNumMethods] = {SppSolver(SppOptions()), SppSolver(SppOptions()), SppSolver(SppOptions()),
                                     SppSolver(SppOptions())};
  MeasurementAdjust adjust_[kMaxObsPerEpoch];
  std::size_t odo_hint_ = 1, att_hint_ = 1;
  bool have_prev_ = false;
  Eigen::Vector3d prev_ecef_m_ = Eigen::Vector3d::Zero();
  bool have_frame_ = false;
  double newest_frame_t_s_ = 0.0;
};

}  // namespace skyray
