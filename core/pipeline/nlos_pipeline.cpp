#include "core/pipeline/nlos_pipeline.hpp"

#include <cmath>

#include "core/map/ray_frame.hpp"
#include "core/pipeline/nlos_classifier.hpp"
#include "core/pipeline/sweep_motion_track.hpp"

namespace skyray {

const char* pipeline_params_problem(const PipelineParams& p) {
  if (!(p.k_w > 0.0 && p.k_w <= 1.0)) return "k_w must be in (0, 1]";
  if (!(p.extended_wall_weight > 0.0 && p.extended_wall_weight <= 1.0)) return "extended_wall_weight must be in (0, 1]";
  if (p.extended_wall_min_usable < 0) return "extended_wall_min_usable must be >= 0";
  if (p.extended_wall_min_los < 0) return "extended_wall_min_los must be >= 0";
  if (p.correction_min_usable < 0) return "correction_min_usable must be >= 0";
  if (!(p.max_delay_m > 0.0)) return "max_delay_m must be > 0";
  if (!(p.los_residual_limit_m >= 0.0 && std::isfinite(p.los_residual_limit_m)))
    return "los_residual_limit_m must be >= 0 (0 = off)";
  if (!(p.nlos_clear_residual_m >= 0.0 && std::isfinite(p.nlos_clear_residual_m)))
    return "nlos_clear_residual_m must be >= 0 (0 = off)";
  if (!(p.nlos_clear_min_freedom > 0.0 && p.nlos_clear_min_freedom <= 1.0))
    return "nlos_clear_min_freedom must be in (0, 1]";
  // The march's local-top exit must not change how many steps a ray that left the top early counted.
  if (p.los_default_max_steps >= p.map.local_top_exit_min_steps)
    return "los_default_max_steps must be below map.local_top_exit_min_steps";
  return map_params_problem(p.map);
}

Status NlosPipeline::init(const PipelineParams& params, const MapStorageView& storage,
                          const PipelineSensors& sensors) {
  params_ = params;
  sensors_ = sensors;
  if (pipeline_params_problem(params) != nullptr) return Status::kInvalidArgument;
  const Status s = map_.init(params.map, storage);
  if (s != Status::kOk) return s;
  for (SppSolver& solver : solvers_) solver = SppSolver(params.spp);
  odo_hint_ = att_hint_ = 1;
  have_prev_ = false;
  have_frame_ = false;
  return Status::kOk;
}

void NlosPipeline::set_tracks(Span<const TimedPose> odometry, Span<const TimedPose> attitude) {
  sensors_.odometry = odometry;
  sensors_.attitude = attitude;
  // The hints may now index other samples: interpolate_pose() only starts
  // from a hint whose predecessor is not after the query time and walks
  // forward, so the result does not depend on them (only the walk length).
}

bool NlosPipeline::sweep_motion_for(const InterpolatedPose& start, double t_s, Span<const float> point_time_s,
                                    SweepMotion* m) const {
  // The sweep's span: its latest usable firing time (0.1 s for a 10 Hz Velodyne).
  const double span_s = latest_usable_time_s(point_time_s, params_.map.max_point_time_s);
  if (span_s < 1e-3) return false;
  return sweep_motion_from_track(sensors_.odometry, start, t_s, span_s, odo_hint_, m);
}

InsertReport NlosPipeline::insert_frame(double t_s, Span<const LidarPoint> points, double* extrapolated_s,
                                        Span<const float> point_time_s) {
  const InterpolatedPose pose = interpolate_pose(sensors_.odometry, t_s, &odo_hint_);
  if (extrapolated_s != nullptr) *extrapolated_s = pose.extrapolated_s;
  // A sweep placed with a pose guessed across an odometry gap would sit in the
  // window, wrongly, for N_sw frames: refused like a sweep without any pose.
  if (pose.status != Status::kOk || pose.nearest_sample_s > params_.max_extrapolation_s) {
    InsertReport r;
    r.status = pose.status != Status::kOk ? pose.status : Status::kNotFound;
    return r;
  }
  LidarFrameInput in;
  in.points = points;
  in.q_map_lidar = pose.q;
  in.t_map_lidar_m = pose.t_m;
  if (!point_time_s.empty() && params_.map.motion_compensation) {
    // A count mismatch goes to the map, which refuses the frame (an input fault, not a rigid sweep).
    SweepMotion m;
    if (point_time_s.size() != points.size() || sweep_motion_for(pose, t_s, point_time_s, &m)) {
      in.point_time_s = point_time_s;
      in.motion = m;
    }
  }
  const InsertReport r = map_.insert_frame(in);
  if (r.status == Status::kOk || r.status == Status::kCapacityExceeded) {
    // The map's age is that of its newest sweep (frames arrive in time order).
    if (!have_frame_ || t_s > newest_frame_t_s_) newest_frame_t_s_ = t_s;
    have_frame_ = true;
  }
  return r;
}

namespace {

/// approx moved by an east/north/up vector taken at approx (the prior-offset hook).
Eigen::Vector3d offset_approx(const Eigen::Vector3d& approx_ecef_m, const double offset_enu_m[3]) {
  if (offset_enu_m[0] == 0.0 && offset_enu_m[1] == 0.0 && offset_enu_m[2] == 0.0) return approx_ecef_m;
  const Geodetic g = ecef_to_geodetic(approx_ecef_m);
  return enu_to_ecef(Eigen::Vector3d(offset_enu_m[0], offset_enu_m[1], offset_enu_m[2]), g);
}

}  // namespace

void NlosPipeline::classify(const ObsEpoch& epoch, const Eigen::Vector3d& approx_ecef_m,
                            Span<const OracleLabel> oracle, EpochOutput* out) {
  const double t_s = epoch.time.to_seconds();
  const InterpolatedPose att = interpolate_pose(sensors_.attitude, t_s, &att_hint_);
  const InterpolatedPose odo = interpolate_pose(sensors_.odometry, t_s, &odo_hint_);
  out->attitude_extrapolated_s = att.extrapolated_s;
  out->pose_extrapolated_s = odo.extrapolated_s;
  out->extrapolation_warning =
      att.extrapolated_s > params_.max_extrapolation_s || odo.extrapolated_s > params_.max_extrapolation_s;

  RayFrameInputs rin;
  rin.q_enu_body = att.q;
  rin.q_body_lidar = sensors_.q_body_lidar;
  rin.lidar_in_body_m = sensors_.lidar_in_body_m;
  rin.antenna_in_body_m = sensors_.antenna_in_body_m;
  rin.q_map_lidar = odo.q;
  rin.t_map_lidar_m = odo.t_m;
  const Result<RayFrame> frame = make_ray_frame(rin);
  const bool have_ray_frame = att.status == Status::kOk && odo.status == Status::kOk && frame.ok();
  if (!have_ray_frame) out->status = frame.ok() ? Status::kNotFound : frame.status();
  // Refusals (docs/pipeline.md "Faults"): a verdict from a map that no longer
  // follows the vehicle, or from a ray frame guessed across a sensor gap, is
  // evidence of nothing; LOS_DEFAULT leaves the satellite at its WLS weight.
  out->attitude_nearest_s = att.nearest_sample_s;
  out->pose_nearest_s = odo.nearest_sample_s;
  out->map_age_s = have_frame_ ? t_s - newest_frame_t_s_ : -1.0;
  out->faults.map_stale = !have_frame_ || out->map_age_s > params_.max_map_age_s;
  out->faults.track_gap = have_ray_frame && (att.nearest_sample_s > params_.max_extrapolation_s ||
                                             odo.nearest_sample_s > params_.max_extrapolation_s);
  const bool can_march = have_ray_frame && !out->faults.map_stale && !out->faults.track_gap;
  out->ray_frame_valid = can_march;
  if (can_march) {
    out->antenna_map_m = frame.value().antenna_map_m;
    out->r_map_enu = frame.value().r_map_enu;
  }

  const Geodetic origin = ecef_to_geodetic(approx_ecef_m);
  const RayMarcher marcher(map_);
  const SppSolution& wls = out->sol[static_cast<int>(Method::kWls)];
  for (int i = 0; i < out->n; ++i) {
    SatVerdict& v = out->sats[i];
    v = SatVerdict();
    v.sat = epoch.sats[i].sat;
    v.cn0_dbhz = epoch.sats[i].sig[0].cn0_dbhz;
    const Eigen::Vector3d sat_pos = wls.sats[i].sat_pos_ecef_m;
    if (wls.sats[i].use == SatUse::kNoEphemeris || sat_pos.norm() < 1e6) {
      v.cls = SatClass::kNoEphemeris;
      continue;
    }
    v.azel = line_of_sight_az_el(origin, (sat_pos - approx_ecef_m).normalized());
    if (v.azel.el_rad < params_.spp.elevation_mask_rad) {
      v.cls = SatClass::kBelowMask;
      continue;
    }
    ++out->n_usable;
    if (!can_march) {
      v.cls = SatClass::kLosDefault;
      continue;
    }
    const OracleLabel label = oracle.empty() ? OracleLabel::kUnknown : oracle[static_cast<std::size_t>(i)];
    RayVerdict r;
    if (label == OracleLabel::kClear) r.cls = SatClass::kLos;
    else if (label == OracleLabel::kBlocked)
      r = classify_blocked(marcher, map_, frame.value().antenna_map_m, frame.value().r_map_enu, v.azel.az_rad,
                           v.azel.el_rad, params_);
    else
      r = classify_ray(marcher, map_, frame.value().antenna_map_m, frame.value().r_map_enu, v.azel.az_rad,
                       v.azel.el_rad, params_);
    v.cls = r.status == Status::kOk ? r.cls : SatClass::kLosDefault;
    v.outcome = r.outcome;
    v.has_delay = r.has_delay;
    v.delay_m = r.delay_m;
    v.extended_wall = r.extended_wall;
    v.reflector_offset_enu_m = r.reflector_offset_enu_m;
    if (is_nlos(v.cls)) ++out->n_nlos;
    if (v.cls == SatClass::kNlosCorrected) ++out->n_corrected;
  }
  demote_extended_wall_corrections(out, params_.extended_wall_min_usable, params_.extended_wall_min_los);
  demote_small_epoch_corrections(out, params_.correction_min_usable);
  demote_unchecked_corrections(out, params_.correction_min_redundancy);
}

namespace {

/// Every correction (or only those from extended walls) becomes a de-weighting.
int demote_corrections(EpochOutput* out, bool extended_only) {
  int demoted = 0;
  for (int i = 0; i < out->n; ++i) {
    SatVerdict& v = out->sats[i];
    if (v.cls != SatClass::kNlosCorrected || (extended_only && !v.extended_wall)) continue;
    v.cls = SatClass::kNlosDeweighted;
    v.has_delay = false;
    v.delay_m = 0.0;
    --out->n_corrected;
    ++demoted;
  }
  return demoted;
}

}  // namespace

int demote_unchecked_corrections(EpochOutput* out, int min_redundancy) {
  if (min_redundancy <= 0) return 0;
  bool clock_used[kNumClockStates] = {};  // the receiver clocks the solver estimates for the usable satellites
  for (int i = 0; i < out->n; ++i) {
    const SatClass c = out->sats[i].cls;
    if (c != SatClass::kNoEphemeris && c != SatClass::kBelowMask) clock_used[clock_state(out->sats[i].sat.sys)] = true;
  }
  int clocks = 0;
  for (const bool used : clock_used) clocks += used ? 1 : 0;
  if (out->n_usable - 3 - clocks >= min_redundancy) return 0;
  return demote_corrections(out, false);
}

int demote_extended_wall_corrections(EpochOutput* out, int min_usable, int min_los) {
  const int los = out->n_usable - static_cast<int>(out->n_nlos);  // usable satellites the map (or a label) calls LOS
  if (out->n_usable >= min_usable && los >= min_los) return 0;
  return demote_corrections(out, true);
}

int demote_small_epoch_corrections(EpochOutput* out, int min_usable) {
  if (out->n_usable >= min_usable) return 0;
  return demote_corrections(out, false);
}

Status NlosPipeline::process_epoch(const ObsEpoch& epoch, const NavView& nav, Span<const OracleLabel> oracle,
                                   EpochOutput* out) {
  out->status = Status::kOk;
  out->n_nlos = out->n_corrected = out->n_corrections_rejected = out->n_residual_cleared = 0;
  out->n_usable = 0;
  out->ray_frame_valid = false;
  out->faults = EpochFaults();
  out->map_age_s = -1.0;
  out->attitude_nearest_s = out->pose_nearest_s = 0.0;
  out->n = epoch.n < kMaxObsPerEpoch ? epoch.n : kMaxObsPerEpoch;
  if (!oracle.empty() && oracle.size() != static_cast<std::size_t>(epoch.n)) return Status::kInvalidArgument;
  const std::size_t n = static_cast<std::size_t>(out->n);

  // Step 3: the all-satellite WLS is both the `wls` method and the approximate
  // position; without it the previous fix stands in.
  SppSolution& wls = out->sol[static_cast<int>(Method::kWls)];
  solvers_[0].solve(epoch, nav, Span<const MeasurementAdjust>(), &wls);
  out->have_approx = wls.converged || have_prev_;
  if (out->have_approx) {
    classify(epoch, offset_approx(wls.converged ? wls.pos_ecef_m : prev_ecef_m_, params_.approx_offset_enu_m),
             oracle, out);
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      out->sats[i] = SatVerdict();
      out->sats[i].sat = epoch.sats[i].sat;
      out->sats[i].cn0_dbhz = epoch.sats[i].sig[0].cn0_dbhz;
      out->sats[i].cls = wls.sats[i].use == SatUse::kNoEphemeris ? SatClass::kNoEphemeris : SatClass::kLosDefault;
      // No elevation without a position: every satellite with an ephemeris counts.
      if (out->sats[i].cls != SatClass::kNoEphemeris) ++out->n_usable;
    }
  }
  out->faults.few_sats = out->n_usable < params_.min_redundant_sats;
  for (int m = 1; m < kNumMethods; ++m) solve_method(static_cast<Method>(m), epoch, nav, out);
  if (params_.validate_corrections) validate_corrections(epoch, nav, !oracle.empty(), out);
  for (int m = 0; m < kNumMethods; ++m)
    for (std::size_t i = 0; i < n; ++i)
      out->sats[i].weight[m] = out->sol[m].sats[i].use == SatUse::kUsed ? out->sol[m].sats[i].weight : 0.0;
  const SppSolution& best = out->sol[static_cast<int>(Method::kCrWls)];
  if (best.converged) {
    prev_ecef_m_ = best.pos_ecef_m;
    have_prev_ = true;
  } else if (wls.converged) {
    prev_ecef_m_ = wls.pos_ecef_m;
    have_prev_ = true;
  }
  return out->status;
}

void NlosPipeline::validate_corrections(const ObsEpoch& epoch, const NavView& nav, bool labels_given,
                                        EpochOutput* out) {
  // Beyond the paper: a reflector the map found is only a hypothesis. With the
  // CR-WLS fix, a corrected pseudorange whose residual r is below -delay/2 sits
  // closer to the geometry uncorrected (|r + delay| < |r|): the correction made it
  // worse, as when a truly LOS satellite is called NLOS and a ~25 m delay is taken
  // off a good range. Such satellites fall back to de-weighting (eq. 11) and CR-WLS
  // is solved once more. One pass only, so the cost is bounded (one extra solve).
  SppSolution& cr = out->sol[static_cast<int>(Method::kCrWls)];
  if (!cr.converged) return;
  const std::size_t n = static_cast<std::size_t>(out->n);
  bool changed = false;
  std::uint32_t n_los_used = 0;  // map-LOS satellites in the fix, before the tests below
  for (std::size_t i = 0; i < n; ++i)
    if ((out->sats[i].cls == SatClass::kLos || out->sats[i].cls == SatClass::kLosDefault) &&
        cr.sats[i].use == SatUse::kUsed)
      ++n_los_used;
  for (std::size_t i = 0; i < n; ++i) {
    SatVerdict& v = out->sats[i];
    if (v.cls != SatClass::kNlosCorrected || cr.sats[i].use != SatUse::kUsed) continue;
    if (cr.sats[i].residual_m < -0.5 * v.delay_m) {
      v.cls = SatClass::kNlosDeweighted;
      v.correction_rejected = true;
      --out->n_corrected;
      ++out->n_corrections_rejected;
      changed = true;
    }
  }
  // The one-sided residual test (NLOS only lengthens a range) needs redundancy:
  // with few satellites one bad range drags the fix and every residual is large.
  // It complements the map's LOS verdicts; an epoch the map could not classify
  // (stale map, track gap: every satellite LOS by default) stays plain WLS.
  const bool refused = out->faults.map_stale || out->faults.track_gap;
  if (params_.los_residual_limit_m > 0.0 && !refused && cr.n_used >= static_cast<int>(params_.los_residual_min_used)) {
    for (std::size_t i = 0; i < n; ++i) {
      SatVerdict& v = out->sats[i];
      if ((v.cls != SatClass::kLos && v.cls != SatClass::kLosDefault) || cr.sats[i].use != SatUse::kUsed) continue;
      if (cr.sats[i].residual_m > params_.los_residual_limit_m) {
        v.cls = SatClass::kNlosDeweighted;
        v.residual_flagged = true;
        changed = true;
      }
    }
  }
  // The converse test: a de-weighted satellite whose range agrees with the fix of
  // the others. r / (1 - h) is its leave-one-out residual (SppSatInfo::leverage);
  // a rejected correction is judged on its uncorrected range (+ delay). Truth
  // labels (--nlos-oracle) are never overruled.
  if (params_.nlos_clear_residual_m > 0.0 && !refused && !labels_given && n_los_used >= params_.nlos_clear_min_los) {
    for (std::size_t i = 0; i < n; ++i) {
      SatVerdict& v = out->sats[i];
      const SppSatInfo& s = cr.sats[i];
      if (v.cls != SatClass::kNlosDeweighted || v.residual_flagged || s.use != SatUse::kUsed) continue;
      const double freedom = 1.0 - s.leverage;
      if (!(freedom >= params_.nlos_clear_min_freedom)) continue;
      const double loo_m = s.residual_m / freedom + (v.correction_rejected ? v.delay_m : 0.0);
      if (loo_m < params_.nlos_clear_residual_m) {
        v.cls = SatClass::kLos;
        v.residual_cleared = true;
        v.has_delay = false;
        v.delay_m = 0.0;
        --out->n_nlos;
        ++out->n_residual_cleared;
        changed = true;
      }
    }
  }
  if (changed) solve_method(Method::kCrWls, epoch, nav, out);
}

void NlosPipeline::solve_method(Method m, const ObsEpoch& epoch, const NavView& nav, EpochOutput* out) {
  const std::size_t n = static_cast<std::size_t>(out->n);
  for (std::size_t i = 0; i < n; ++i) adjust_[i] = method_adjust(m, out->sats[i].cls, out->sats[i].delay_m, params_.k_w,
                                                           out->sats[i].extended_wall ? params_.extended_wall_weight : 1.0);
  const int k = static_cast<int>(m);
  solvers_[k].solve(epoch, nav, Span<const MeasurementAdjust>(adjust_, n), &out->sol[k]);
}

}  // namespace skyray
