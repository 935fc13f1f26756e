#include "core/solver/spp_solver.hpp"

#include <cmath>

#include "core/geo/wgs84.hpp"
#include "core/gnss/constants.hpp"
#include "core/gnss/ionosphere.hpp"
#include "core/gnss/satellite_state.hpp"
#include "core/gnss/signals.hpp"
#include "core/gnss/troposphere.hpp"
#include "core/solver/small_cholesky.hpp"

namespace skyray {
namespace {

using StateVec = Eigen::Matrix<double, kNumStates, 1>;
using StateMat = Eigen::Matrix<double, kNumStates, kNumStates>;

constexpr double kMaxEphemerisVariance_m2 = 300.0 * 300.0;  // RTKLIB MAX_VAR_EPH
constexpr double kCodeBiasVariance_m2 = 0.3 * 0.3;          // RTKLIB ERR_CBIAS
constexpr double kBroadcastIonoErrorFactor = 0.5;           // RTKLIB ERR_BRDCI
constexpr double kSaastamoinenError_m = 0.3;                // RTKLIB ERR_SAAS
constexpr double kConstraintVariance_m2 = 0.01;             // rank-deficiency pseudo-observation
constexpr double kDopplerSigma_hz = 1.0;                    // RTKLIB err[4]

// RTKLIB rtkcmn.c chisqr[]: chi-square quantiles at alpha = 0.001, dof 1..100.
constexpr double kChiSquare001[100] = {
    10.8, 13.8, 16.3, 18.5, 20.5, 22.5, 24.3, 26.1, 27.9, 29.6, 31.3, 32.9, 34.5, 36.1, 37.7, 39.3, 40.8,
    42.3, 43.8, 45.3, 46.8, 48.3, 49.7, 51.2, 52.6, 54.1, 55.5, 56.9, 58.3, 59.7, 61.1, 62.5, 63.9, 65.2,
    66.6, 68.0, 69.3, 70.7, 72.1, 73.4, 74.7, 76.0, 77.3, 78.6, 80.0, 81.3, 82.6, 84.0, 85.4, 86.7, 88.0,
    89.3, 90.6, 91.9, 93.3, 94.7, 96.0, 97.4, 98.7, 100,  101,  102,  103,  104,  105,  107,  108,  109,
    110,  112,  113,  114,  115,  116,  118,  119,  120,  122,  123,  125,  126,  127,  128,  129,  131,
    132,  133,  134,  135,  137,  138,  139,  140,  142,  143,  144,  145,  147,  148,  149};

// First ephemeris of the satellite in the table, as RTKLIB gettgd does.
double first_group_delay_m(const NavView& nav, const SatId& sat, int type) {
  if (sat.sys == GnssSystem::kGlonass) {
    for (const GlonassEphemeris& g : nav.geph)
      if (g.sat == sat) return -g.dtaun_s * kSpeedOfLight_mps;
    return 0.0;
  }
  for (const KeplerEphemeris& e : nav.eph)
    if (e.sat == sat) return e.tgd_s[type] * kSpeedOfLight_mps;
  return 0.0;
}

// Single-frequency pseudorange with the broadcast group delay (RTKLIB b34 prange).
double corrected_pseudorange_m(const SignalObs& s, const SatId& sat, const NavView& nav, bool gal_fnav) {
  const double p1 = s.pr_m;
  if (p1 == 0.0) return 0.0;
  switch (sat.sys) {
    case GnssSystem::kGps:
    case GnssSystem::kQzss:
      return p1 - first_group_delay_m(nav, sat, 0);
    case GnssSystem::kGlonass: {
      const double gamma = (kFreqG1_hz / kFreqG2_hz) * (kFreqG1_hz / kFreqG2_hz);
      return p1 - first_group_delay_m(nav, sat, 0) / (gamma - 1.0);
    }
    case GnssSystem::kGalileo:
      return p1 - first_group_delay_m(nav, sat, gal_fnav ? 0 : 1);
    case GnssSystem::kBeidou:
      if (s.code.band == '2' && s.code.attr == 'I') return p1 - first_group_delay_m(nav, sat, 0);
      if (s.code.band == '1' && s.code.attr == 'P') return p1 - first_group_delay_m(nav, sat, 2);
      return p1 - (first_group_delay_m(nav, sat, 2) + first_group_delay_m(nav, sat, 4));
    case GnssSystem::kNavic: {
      const double gamma = (kFreqS_hz / kFreqL5_hz) * (kFreqS_hz / kFreqL5_hz);
      return p1 - gamma * first_group_delay_m(nav, sat, 0);
    }
    default:
      return p1;
  }
}

}  // namespace

int clock_state(GnssSystem sys) {
  switch (sys) {
    case GnssSystem::kGlonass: return 1;
    case GnssSystem::kGalileo: return 2;
    case GnssSystem::kBeidou: return 3;
    case GnssSystem::kNavic: return 4;
    default: return 0;  // GPS, QZSS and SBAS share the GPS clock (RTKLIB b34)
  }
}

double chi_square_threshold(int dof) {
  if (dof < 1) return 0.0;
  if (dof > 100) return kChiSquare001[99];
  return kChiSquare001[dof - 1];
}

Status SppSolver::solve(const ObsEpoch& epoch, const NavView& nav, Span<const MeasurementAdjust> adjust,
                        SppSolution* out) {
  *out = SppSolution{};
  out->time = epoch.time;
  const int n = epoch.n < kMaxObsPerEpoch ? epoch.n : kMaxObsPerEpoch;
  out->n_sats = n;
  if (n <= 0) {
    out->status = Status::kTooFewSatellites;
    return out->status;
  }
  if (!adjust.empty() && adjust.size() != static_cast<std::size_t>(epoch.n)) {
    out->status = Status::kInvalidArgument;
    return out->status;
  }
  for (int i = 0; i < n; ++i) {
    const SatObs& so = epoch.sats[i];
    out->sats[i].sat = so.sat;
    out->sats[i].cn0_dbhz = so.sig[0].cn0_dbhz;
    double pr = 0.0;
    for (const SignalObs& s : so.sig) {
      if (s.pr_m != 0.0) {
        pr = s.pr_m;
        break;
      }
    }
    const SatelliteState st = compute_satellite_state(epoch.time, pr, so.sat, nav, opt_.galileo_fnav);
    SatCache& c = cache_[i];
    c.ok = st.ok;
    c.pos = st.pos_ecef_m;
    c.vel = st.vel_ecef_mps;
    c.clock_s = st.clock_s;
    c.drift_sps = st.clock_drift_sps;
    c.var_m2 = st.variance_m2;
    c.svh = st.svh;
    out->sats[i].sat_pos_ecef_m = st.pos_ecef_m;
  }

  bool fde_excluded[kMaxObsPerEpoch] = {};
  StateVec x;
  Status st = estimate(epoch, nav, adjust, fde_excluded, out, &x);
  // Multi-satellite FDE: greedy exclusion of the worst normalised residual.
  for (int k = 0; k < opt_.fde_max_exclusions && st == Status::kChiSquareFailed; ++k) {
    int worst = -1;
    double worst_score = 0.0;
    for (int i = 0; i < n; ++i) {
      const SppSatInfo& si = out->sats[i];
      if (si.use != SatUse::kUsed || si.variance_m2 <= 0.0) continue;
      const double score = std::fabs(si.residual_m) / std::sqrt(si.variance_m2);
      if (score > worst_score) {
        worst_score = score;
        worst = i;
      }
    }
    if (worst < 0) break;
    fde_excluded[worst] = true;
    st = estimate(epoch, nav, adjust, fde_excluded, out, &x);
  }
  for (int i = 0; i < n; ++i)
    if (fde_excluded[i] && out->sats[i].use != SatUse::kUsed) out->sats[i].use = SatUse::kExcludedByFde;

  if (out->converged) {
    seed_ecef_m_ = out->pos_ecef_m;  // RTKLIB keeps sol->rr even when the gate fails
    if (opt_.gate == GateMode::kNone && (st == Status::kChiSquareFailed || st == Status::kGdopTooLarge))
      st = Status::kOk;
  }
  out->status = st;
  if (st == Status::kOk) estimate_velocity(epoch, nav, out);
  return st;
}

Status SppSolver::estimate(const ObsEpoch& epoch, const NavView& nav, Span<const MeasurementAdjust> adjust,
                           const bool* fde_excluded, SppSolution* out, StateVec* xout) {
  const int n = out->n_sats;
  StateVec x = StateVec::Zero();
  x.head<3>() = seed_ecef_m_;
  out->converged = false;
  for (int iter = 0; iter < opt_.max_iterations; ++iter) {
    const Eigen::Vector3d rr = x.head<3>();
    const Geodetic pos = ecef_to_geodetic(rr);
    StateMat nmat = StateMat::Zero();
    StateVec bvec = StateVec::Zero();
    bool clock_used[kNumClockStates] = {};
    int ns = 0;
    double vv = 0.0;
    for (int i = 0; i < n; ++i) {
      const SatObs& so = epoch.sats[i];
      SppSatInfo& info = out->sats[i];
      info.residual_m = 0.0;
      info.variance_m2 = 0.0;
      info.weight = 0.0;
      info.leverage = 0.0;
      info.azel = AzEl{};
      if (i + 1 < n && epoch.sats[i + 1].sat == so.sat) {
        // RTKLIB rejects both copies of a duplicated satellite.
        info.use = SatUse::kDuplicate;
        out->sats[i + 1].use = SatUse::kDuplicate;
        ++i;
        continue;
      }
      SatCache& c = cache_[i];
      if (!c.ok || c.svh < 0) {
        info.use = SatUse::kNoEphemeris;
        continue;
      }
      if (!(system_bit(so.sat.sys) & opt_.systems)) {
        info.use = SatUse::kSystemOff;
        continue;
      }
      int svh = c.svh;
      if (so.sat.sys == GnssSystem::kQzss) svh &= 0xFE;  // LEX health bit
      if (svh != 0 || c.var_m2 > kMaxEphemerisVariance_m2) {
        info.use = SatUse::kUnhealthy;
        continue;
      }
      Eigen::Vector3d e;
      const double r = geometric_range_m(c.pos, rr, &e);
      if (r <= 0.0) {
        info.use = SatUse::kNoEphemeris;
        continue;
      }
      const AzEl ae = line_of_sight_az_el(pos, e);
      double dion = 0.0, vion = 0.0, dtrp = 0.0, vtrp = 0.0;
      double el_w = 0.0;  // iteration 0 weights every satellite as at the horizon (RTKLIB)
      if (iter > 0) {
        info.azel = ae;
        el_w = ae.el_rad;
        if (ae.el_rad < opt_.elevation_mask_rad) {
          info.use = SatUse::kBelowMask;
          continue;
        }
        if (opt_.min_cn0_dbhz > 0.0 && so.sig[0].cn0_dbhz < opt_.min_cn0_dbhz) {
          info.use = SatUse::kLowCn0;
          continue;
        }
        const double freq = signal_frequency_hz(so.sat, so.sig[0].code, nav);
        if (freq == 0.0) {
          info.use = SatUse::kNoPseudorange;
          continue;
        }
        if (opt_.ionosphere) {
          double ion_ref_m = 0.0, f_ref = kFreqL1_hz;
          if (opt_.bds_klobuchar && so.sat.sys == GnssSystem::kBeidou && nav.ion_bds.valid()) {
            ion_ref_m = klobuchar_bds_b1i_m(epoch.time, nav.ion_bds, pos, ae);
            f_ref = kFreqB1I_hz;
          } else {
            ion_ref_m = klobuchar_gps_l1_m(epoch.time, nav.ion_gps, pos, ae);
          }
          const double scale = (f_ref / freq) * (f_ref / freq);
          dion = ion_ref_m * scale;
          // b34 scales the variance by (f1/f)^2, not ^4 (kept for compatibility).
          vion = (ion_ref_m * kBroadcastIonoErrorFactor) * (ion_ref_m * kBroadcastIonoErrorFactor) * scale;
        } else {
          vion = 5.0 * 5.0;
        }
        if (opt_.troposphere) {
          dtrp = saastamoinen_delay_m(pos, ae);
          const double s = kSaastamoinenError_m / (std::sin(ae.el_rad) + 0.1);
          vtrp = s * s;
        } else {
          vtrp = 3.0 * 3.0;
        }
      }
      double p = corrected_pseudorange_m(so.sig[0], so.sat, nav, opt_.galileo_fnav);
      if (p == 0.0) {
        info.use = SatUse::kNoPseudorange;
        continue;
      }
      const MeasurementAdjust adj = adjust.empty() ? MeasurementAdjust{} : adjust[static_cast<std::size_t>(i)];
      if (adj.exclude || !(adj.weight_scale > 0.0)) {
        info.use = SatUse::kExcludedByCaller;
        continue;
      }
      if (fde_excluded[i]) {
        info.use = SatUse::kExcludedByFde;
        continue;
      }
      p -= adj.delay_m;
      const int k = clock_state(so.sat.sys);
      const double v = p - (r + x(3 + k) - kSpeedOfLight_mps * c.clock_s + dion + dtrp);
      double var = 0.0;
      if (opt_.weighting == WeightingMode::kRtklib) {
        var = rtklib_measurement_variance_m2(opt_.rtklib_errors, el_w, so.sat.sys) + c.var_m2 +
              kCodeBiasVariance_m2 + vion + vtrp;
      } else {
        var = opt_.gogps.sigma0_m * opt_.gogps.sigma0_m * gogps_cofactor(opt_.gogps, el_w, so.sig[0].cn0_dbhz);
      }
      var /= adj.weight_scale;
      if (!(var > 0.0) || !std::isfinite(v)) {
        info.use = SatUse::kNoPseudorange;
        continue;
      }
      StateVec h = StateVec::Zero();
      h.head<3>() = -e;
      h(3 + k) = 1.0;
      nmat.noalias() += h * h.transpose() / var;
      bvec += h * (v / var);
      vv += v * v / var;
      clock_used[k] = true;
      info.use = SatUse::kUsed;
      info.residual_m = v;
      info.variance_m2 = var;
      c.los_unit = e;
      c.clock_state = k;
      info.weight = 1.0 / var;
      ++ns;
    }
    int nv = ns;
    for (int k = 0; k < kNumClockStates; ++k) {
      if (clock_used[k]) continue;
      nmat(3 + k, 3 + k) += 1.0 / kConstraintVariance_m2;  // v = 0: keeps the unused clock fixed
      ++nv;
    }
    out->iterations = iter + 1;
    out->n_used = ns;
    if (nv < kNumStates) return Status::kTooFewSatellites;
    SmallCholesky<kNumStates> chol;
    if (!chol.compute(nmat)) return Status::kSingular;
    const StateVec dx = chol.solve(bvec);
    if (!dx.allFinite()) return Status::kSingular;
    x += dx;
    if (dx.norm() < opt_.convergence_m) {
      *xout = x;
      out->converged = true;
      out->pos_ecef_m = x.head<3>();
      for (int k = 0; k < kNumClockStates; ++k) out->clock_m[k] = x(3 + k);
      out->time = add_s(epoch.time, -x(3) / kSpeedOfLight_mps);
      const StateMat q = chol.inverse();
      out->pos_cov_m2 = q.topLeftCorner<3, 3>();
      for (int i = 0; i < n; ++i) {
        SppSatInfo& si = out->sats[i];
        if (si.use != SatUse::kUsed) continue;
        StateVec h = StateVec::Zero();
        h.head<3>() = -cache_[i].los_unit;
        h(3 + cache_[i].clock_state) = 1.0;
        si.leverage = h.dot(q * h) / si.variance_m2;
      }
      out->chi_square = vv;
      out->dof = nv - kNumStates;
      AzEl used_azel[kMaxObsPerEpoch];
      int nu = 0;
      for (int i = 0; i < n; ++i)
        if (out->sats[i].use == SatUse::kUsed) used_azel[nu++] = out->sats[i].azel;
      out->dops = compute_dops(used_azel, nu, opt_.elevation_mask_rad);
      if (nv > kNumStates && vv > chi_square_threshold(nv - kNumStates)) return Status::kChiSquareFailed;
      if (out->dops.gdop <= 0.0 || out->dops.gdop > opt_.max_gdop) return Status::kGdopTooLarge;
      return Status::kOk;
    }
  }
  return Status::kNotConverged;
}

void SppSolver::estimate_velocity(const ObsEpoch& epoch, const NavView& nav, SppSolution* out) {
  // Doppler velocity (RTKLIB estvel): unknowns v_x, v_y, v_z and one clock drift.
  const Eigen::Vector3d rr = out->pos_ecef_m;
  const Geodetic pos = ecef_to_geodetic(rr);
  const Eigen::Matrix3d enu_rot = ecef_to_enu_rotation(pos);
  Eigen::Vector4d x = Eigen::Vector4d::Zero();
  out->velocity_ok = false;
  for (int iter = 0; iter < 10; ++iter) {
    Eigen::Matrix4d nmat = Eigen::Matrix4d::Zero();
    Eigen::Vector4d bvec = Eigen::Vector4d::Zero();
    int nv = 0;
    for (int i = 0; i < out->n_sats; ++i) {
      const SppSatInfo& info = out->sats[i];
      const SatObs& so = epoch.sats[i];
      const double freq = signal_frequency_hz(so.sat, so.sig[0].code, nav);
      const SatCache& c = cache_[i];
      if (info.use != SatUse::kUsed || so.sig[0].dop_hz == 0.0 || freq == 0.0 || c.vel.norm() <= 0.0) continue;
      const Eigen::Vector3d a(std::sin(info.azel.az_rad) * std::cos(info.azel.el_rad),
                              std::cos(info.azel.az_rad) * std::cos(info.azel.el_rad), std::sin(info.azel.el_rad));
      const Eigen::Vector3d e = enu_rot.transpose() * a;
      const Eigen::Vector3d vs = c.vel - x.head<3>();
      const double rate = vs.dot(e) + kOmegaEarthGps_radps / kSpeedOfLight_mps *
                                          (c.vel.y() * rr.x() + c.pos.y() * x(0) - c.vel.x() * rr.y() - c.pos.x() * x(1));
      const double sig = kDopplerSigma_hz * kSpeedOfLight_mps / freq;
      const double v = (-so.sig[0].dop_hz * kSpeedOfLight_mps / freq - (rate + x(3) - kSpeedOfLight_mps * c.drift_sps)) / sig;
      Eigen::Vector4d h(-e.x() / sig, -e.y() / sig, -e.z() / sig, 1.0 / sig);
      nmat.noalias() += h * h.transpose();
      bvec += h * v;
      ++nv;
    }
    if (nv < 4) return;
    SmallCholesky<4> chol;
    if (!chol.compute(nmat)) return;
    const Eigen::Vector4d dx = chol.solve(bvec);
    if (!dx.allFinite()) return;
    x += dx;
    if (dx.norm() < 1e-6) {
      out->vel_ecef_mps = x.head<3>();
      out->velocity_ok = true;
      return;
    }
  }
}

}  // namespace skyray
