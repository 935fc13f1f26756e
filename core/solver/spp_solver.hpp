// Single point positioning by iterated weighted least squares, one receiver
// clock per constellation, RTKLIB-compatible when asked (pntpos/estpos/valsol
// of 2.4.3 b34, docs/algorithms.md section 1), with hooks for the NLOS
// pipeline: per-measurement delay correction, weight scaling and exclusion.
//
// Memory: everything lives in the solver object and the caller's output struct;
// the normal equations are accumulated in fixed 8x8 Eigen matrices. No heap.
#pragma once
#include <Eigen/Core>

#include "core/common/span.hpp"
#include "core/common/status.hpp"
#include "core/gnss/ephemeris.hpp"
#include "core/gnss/observation.hpp"
#include "core/solver/dop.hpp"
#include "core/solver/weighting.hpp"

namespace skyray {

enum class WeightingMode : std::uint8_t { kRtklib, kGoGps };
enum class GateMode : std::uint8_t { kRtklib, kNone };

/// Clock states: GPS (also QZSS, SBAS), GLONASS, Galileo, BeiDou, NavIC.
constexpr int kNumClockStates = 5;
constexpr int kNumStates = 3 + kNumClockStates;

/// The receiver clock state (0 .. kNumClockStates-1) a system's pseudoranges share.
int clock_state(GnssSystem sys);

struct SppOptions {
  SystemMask systems = system_bit(GnssSystem::kGps);
  double elevation_mask_rad = 15.0 * 3.1415926535897932 / 180.0;
  double min_cn0_dbhz = 0.0;  ///< 0 = no SNR mask
  WeightingMode weighting = WeightingMode::kRtklib;
  GateMode gate = GateMode::kRtklib;
  bool ionosphere = true;     ///< broadcast Klobuchar
  bool bds_klobuchar = false; ///< BeiDou satellites use the BDS model and coefficients
  bool troposphere = true;    ///< Saastamoinen
  bool galileo_fnav = false;
  double max_gdop = 30.0;
  int max_iterations = 10;
  double convergence_m = 1e-4;
  /// Fault detection and exclusion: while the chi-square test fails, drop the
  /// measurement with the largest normalised residual (at most this many; 0 = off).
  int fde_max_exclusions = 0;
  RtklibErrorModel rtklib_errors;
  GoGpsParams gogps;
};

/// Per-measurement adjustment from the NLOS pipeline (index = position in the epoch).
struct MeasurementAdjust {
  double delay_m = 0.0;       ///< subtracted from the pseudorange (eq. 6 correction)
  double weight_scale = 1.0;  ///< multiplies the weight (K_w for de-weighted NLOS, eq. 11)
  bool exclude = false;
};

enum class SatUse : std::uint8_t {
  kUsed,
  kNoEphemeris,
  kUnhealthy,
  kSystemOff,
  kBelowMask,
  kLowCn0,
  kNoPseudorange,
  kExcludedByCaller,
  kExcludedByFde,
  kDuplicate,
};

struct SppSatInfo {
  SatId sat;
  AzEl azel;
  double cn0_dbhz = 0.0;
  double residual_m = 0.0;   ///< prefit-at-solution residual (observed - modelled)
  double variance_m2 = 0.0;
  double weight = 0.0;       ///< 1 / variance actually used
  /// Diagonal of the hat matrix, h_ii = w_i g_i^T (G^T W G)^-1 g_i in [0, 1]: the
  /// share of its own error the fix absorbs. residual_m / (1 - leverage) is the
  /// leave-one-out residual, the range error against a fix made without it.
  double leverage = 0.0;
  Eigen::Vector3d sat_pos_ecef_m = Eigen::Vector3d::Zero();
  SatUse use = SatUse::kNoEphemeris;
};

struct SppSolution {
  Status status = Status::kNotFound;  ///< kOk, or why there is no valid solution
  bool converged = false;             ///< a position exists (possibly failing the gate)
  GnssTime time;                      ///< receiver time corrected by the GPS clock
  Eigen::Vector3d pos_ecef_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d vel_ecef_mps = Eigen::Vector3d::Zero();
  bool velocity_ok = false;
  double clock_m[kNumClockStates] = {0, 0, 0, 0, 0};
  Eigen::Matrix3d pos_cov_m2 = Eigen::Matrix3d::Zero();
  Dops dops;
  int n_used = 0;
  int iterations = 0;
  double chi_square = 0.0;  ///< sum of squared whitened residuals
  int dof = 0;
  int n_sats = 0;
  SppSatInfo sats[kMaxObsPerEpoch];
};

/// RTKLIB's chi-square table (alpha = 0.001), dof 1..100.
double chi_square_threshold(int dof);

class SppSolver {
 public:
  explicit SppSolver(const SppOptions& options) : opt_(options) {}
  const SppOptions& options() const { return opt_; }
  /// Solve one epoch. `adjust` may be empty, else it has epoch.n entries.
  /// The previous converged position seeds the iteration (as RTKLIB's sol->rr).
  Status solve(const ObsEpoch& epoch, const NavView& nav, Span<const MeasurementAdjust> adjust,
               SppSolution* out);
  void reset() { seed_ecef_m_.setZero(); }
  void set_seed(const Eigen::Vector3d& ecef_m) { seed_ecef_m_ = ecef_m; }

 private:
  Status estimate(const ObsEpoch& epoch, const NavView& nav, Span<const MeasurementAdjust> adjust,
                  const bool* fde_excluded, SppSolution* out, Eigen::Matrix<double, kNumStates, 1>* x);
  void estimate_velocity(const ObsEpoch& epoch, const NavView& nav, SppSolution* out);

  SppOptions opt_;
  Eigen::Vector3d seed_ecef_m_ = Eigen::Vector3d::Zero();
  // Per-epoch satellite states, computed once and reused across iterations/FDE.
  struct SatCache {
    Eigen::Vector3d pos = Eigen::Vector3d::Zero();
    Eigen::Vector3d vel = Eigen::Vector3d::Zero();
    double clock_s = 0.0, drift_sps = 0.0, var_m2 = 0.0;
    Eigen::Vector3d los_unit = Eigen::Vector3d::Zero();  ///< receiver-to-satellite, last iteration
    int clock_state = 0;                                 ///< index of its receiver clock state
    int svh = -1;
    bool ok = false;
  };
  SatCache cache_[kMaxObsPerEpoch];
};

}  // namespace skyray
