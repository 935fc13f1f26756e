// Every parameter of the LiDAR-aided positioning pipeline in one struct: the
// map (core/map/map_params.hpp), the NLOS handling of docs/algorithms.md
// sections 2-4 and the solver settings shared by the four methods.
// Two presets: paper() follows Wen & Hsu literally (nearest-candidate
// reflector, no carving, no unobserved-space reasoning, K_w = 0.75, eq. 11),
// skyray() adds the project's improvements. The host loads overrides from YAML.
#pragma once
#include <cstdint>

#include "core/map/map_params.hpp"
#include "core/solver/spp_solver.hpp"

namespace skyray {

enum class PipelineMode : std::uint8_t { kPaper, kSkyray };

struct PipelineParams {
  PipelineMode mode = PipelineMode::kSkyray;
  MapParams map;
  /// Weight factor of a de-weighted NLOS measurement (paper eq. 11, K_w). The
  /// paper's (and Wen's code's) 0.75 is the paper preset's; skyray_mode() sets 0.1.
  double k_w = 0.75;
  /// Weight scale of a correction whose reflector is a wall extended into
  /// unobserved space (MapParams::reflector_extends_walls, docs/map.md (d)): a
  /// hypothesis about space the LiDAR never saw, so the range keeps the weight of
  /// a de-weighted NLOS (skyray's K_w) and only loses the delay the hypothesis
  /// explains. At full weight such corrections make `medium` worse (CR/WLS 0.310
  /// -> 0.325: a quarter of them are 5-80 m off); at 0.1 they take it 0.310 ->
  /// 0.289 (docs/pipeline.md "Measured" item 9, tests/tools/extended_walls.sh) [-].
  double extended_wall_weight = 0.1;
  /// ... and made only in epochs with at least this many usable satellites (the
  /// redundancy los_residual_min_used asks for); below it the satellite is
  /// de-weighted instead: with 5-7 satellites a wrong delay moves the fix
  /// unchecked (`deep`, 3 seeds: CR/WLS 0.992 without this gate, 0.972 with it, 0.971 without (d)) [-].
  int extended_wall_min_usable = 8;
  /// ... and at least this many of them called LOS (4: the clean ranges alone fix
  /// position and a clock). With truth labels on `deep` (2-3 LOS satellites in
  /// most epochs) the corrections made CR/WLS 1.008 -> 1.017, median 0.978 ->
  /// 1.024; with this gate 1.009 / 0.975 (5: 1.010 / 0.985, 6: 1.010 / 0.988).
  /// Skyray mode's figures are the same with or without it (its map calls most
  /// deep satellites LOS; the usable-count gate acts there) [-].
  int extended_wall_min_los = 4;
  /// Every correction, from a face the LiDAR saw too, needs this many usable
  /// satellites in its epoch; below it the satellite is de-weighted instead. The
  /// reason is extended_wall_min_usable's: with 5-7 satellites a wrong delay
  /// moves the fix unchecked, and in the deep canyon the seen-face corrections
  /// are wrong more often than not (the true reflection lies higher up a facade
  /// the window never saw). Six 300 s drives, `deep`: corrections 56 -> 47,
  /// pooled delay error 0.80 -> 0.45 m, CR/WLS median 0.959 -> 0.955, mean 0.971
  /// either way; `medium` byte-identical (its epochs have 10 or more). 10 leaves
  /// 7 corrections on `deep` (docs/pipeline.md "Measured" item 13). The paper
  /// preset sets 0 [-].
  int correction_min_usable = 8;
  /// Corrections need spare measurements: with fewer than this many usable
  /// satellites beyond the unknowns (3 + one receiver clock per constellation; QZSS and SBAS share GPS's) every
  /// correction of the epoch is de-weighted instead (demote_unchecked_corrections).
  /// With none to spare the residuals are zero, so validate_corrections cannot
  /// test a delay, and the geometry alone decides how far it moves the fix (deep,
  /// seed 2, urban C/N0: 6 satellites of 3 constellations, one delay 5 m short,
  /// fix 113 -> 805 m off). 1: `deep` CR/WLS 0.972 -> 0.969 with the clean C/N0
  /// model, 1.033 -> 0.999 with the urban one (docs/pipeline.md "Measured" item
  /// 10); `medium` unchanged [-]. The paper preset sets 0.
  int correction_min_redundancy = 1;
  /// Attitude/pose interpolation: extrapolating farther than this is reported [s]
  /// (dataset-format.md "says so when it must extrapolate more than 0.1 s").
  double max_extrapolation_s = 0.1;
  /// A ray that starts above the map's highest occupied voxel (it leaves the top
  /// within this many march steps) is LOS by default: the map holds nothing that
  /// could have blocked it, so the verdict carries no evidence [-].
  std::uint32_t los_default_max_steps = 2;
  /// A map whose newest frame is older than this at the epoch is stale: no ray
  /// is marched and every satellite above the mask is LOS_DEFAULT (the epoch is
  /// flagged). Without LiDAR the window stops following the vehicle (at 10 m/s,
  /// 1 s is 10 m of road the map has not seen from there) and its moving objects
  /// are where they were; no verdict is better than one from the wrong street.
  /// 1 s tolerates a few dropped sweeps of a 10 Hz LiDAR [s].
  double max_map_age_s = 1.0;
  /// Fewer usable satellites (ephemeris, above the mask) than this: the epoch is
  /// flagged. With 4 + clocks unknowns and no spare measurement, re-weighting
  /// changes nothing, an exclusion leaves the fix unsolvable and a wrong delay
  /// correction moves it unchecked [-].
  int min_redundant_sats = 5;
  /// Experiment hook (issue 5: "NLOS detection needs no accurate prior"): the
  /// approximate position that gives azimuth/elevation is moved by this vector,
  /// east/north/up at that position. Zero in production; the ray frame comes
  /// from the pose and attitude, never from this position [m].
  double approx_offset_enu_m[3] = {0.0, 0.0, 0.0};
  /// Largest accepted NLOS delay correction; larger reflector delays de-weight instead [m].
  double max_delay_m = 150.0;
  /// Check each reflector delay against the CR-WLS residual and de-weight the
  /// satellite instead when the correction made its range worse (beyond the paper).
  bool validate_corrections = true;
  /// With validate_corrections: a LOS satellite whose CR-WLS residual exceeds this
  /// (NLOS only ever lengthens a range) is de-weighted too; 0 = off [m].
  double los_residual_limit_m = 8.0;
  /// ... applied only when CR-WLS used at least this many satellites (3 position +
  /// up to 3 clock states, so >= 2 redundant measurements) [-].
  std::uint32_t los_residual_min_used = 8;
  /// With validate_corrections: a satellite the map called NLOS and de-weighted
  /// (no reflector, or a rejected correction) is LOS again when its leave-one-out
  /// CR-WLS residual, uncorrected, is below this. NLOS only lengthens a range; one
  /// that agrees with the others within a few metres was not reflected, or by so
  /// little that full weight does no harm. Most such verdicts are the
  /// unobserved-space rule's (b) guesses over roofs the LiDAR never saw. 0 = off [m].
  double nlos_clear_residual_m = 3.0;
  /// ... applied only when at least this many map-LOS satellites are in the fix:
  /// in a deep canyon the fix is itself made of reflected ranges and a small
  /// residual means nothing (docs/pipeline.md step 6 has the measurements) [-].
  std::uint32_t nlos_clear_min_los = 10;
  /// ... and only when the fix leaves at least this share of the range's own
  /// error in its residual (1 - leverage): a range the others cannot check has a
  /// small residual whatever its error [-].
  double nlos_clear_min_freedom = 0.3;
  /// Solver options shared by the four methods (goGPS weighting, Wen's R-WLS curve).
  SppOptions spp;

  static PipelineParams skyray_mode() {
    PipelineParams p;
    p.mode = PipelineMode::kSkyray;
    p.map.reflector_rule = ReflectorRule::kSpecular;
    p.map.reflector_extends_walls = true;  // map (d); weighted and gated by extended_wall_*
    p.spp.weighting = WeightingMode::kGoGps;
    p.spp.gate = GateMode::kNone;
    p.spp.gogps = GoGpsParams::wen_rwls();
    // Every constellation the receiver tracks (the paper used GPS + BeiDou): in a
    // canyon, GPS alone leaves most epochs with fewer than 5 satellites, where no
    // re-weighting can act and a wrong correction moves the fix unchecked.
    p.spp.systems = kMaskAllSystems;
    // K_w = 0.1 (sigma x 3.2). A reflected range is tens of metres long (2 d cos(el)
    // for a facade d away) against LOS code noise of 0.3-3 m, so 0.75 (sigma x 1.15)
    // hardly de-weights at all. Chosen once from a sweep on the medium drives,
    // where 0.75 / 0.3 / 0.1 / 0.02 give CR-WLS/WLS 0.82 / 0.48 / 0.31 / 0.26, and
    // kept at the knee: below it the deep drives (2-3 LOS satellites per epoch,
    // where every false alarm costs a LOS range) go above WLS (0.98 at 0.1, 1.02
    // at 0.02). docs/pipeline.md "K_w" has the whole table.
    p.k_w = 0.1;
    return p;
  }
  static PipelineParams paper_mode() {
    PipelineParams p = skyray_mode();
    p.mode = PipelineMode::kPaper;
    p.map = MapParams::paper();
    p.k_w = 0.75;
    p.validate_corrections = false;
    p.correction_min_redundancy = 0;
    p.correction_min_usable = 0;
    p.los_residual_limit_m = 0.0;
    p.nlos_clear_residual_m = 0.0;
    return p;
  }
};

}  // namespace skyray
