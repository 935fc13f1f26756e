#include "ports/sim/gnss_sim.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/gnss/constants.hpp"
#include "core/gnss/ephemeris_select.hpp"
#include "core/gnss/ionosphere.hpp"
#include "core/gnss/kepler_orbit.hpp"
#include "core/gnss/troposphere.hpp"
#include "ports/sim/sim_rng.hpp"

namespace skyray::sim {
namespace {

constexpr double kC = kSpeedOfLight_mps;

struct SatRange {
  bool ok = false;
  double rho_m = 0.0;       ///< geometric range incl. Earth rotation
  double dts_s = 0.0;
  Eigen::Vector3d sat_ecef_rx;  ///< satellite at transmission, in the ECEF frame of reception
};

// Light-time iteration: the signal leaves at t_rx - tau; during tau the Earth
// turns by omega*tau, so the transmit position is rotated into the frame of
// the reception instant. GPS omega for every system, as RTKLIB geodist.
SatRange solve_range(const GnssTime& t_rx, const Eigen::Vector3d& rx_ecef, const KeplerEphemeris& eph) {
  SatRange r;
  double tau = 0.075;
  for (int it = 0; it < 6; ++it) {
    const OrbitClock oc = kepler_position(add_s(t_rx, -tau), eph);
    if (!oc.ok) return r;
    const double a = kOmegaEarthGps_radps * tau;
    const Eigen::Vector3d s(std::cos(a) * oc.pos_ecef_m.x() + std::sin(a) * oc.pos_ecef_m.y(),
                            -std::sin(a) * oc.pos_ecef_m.x() + std::cos(a) * oc.pos_ecef_m.y(), oc.pos_ecef_m.z());
    const double rho = (s - rx_ecef).norm();
    r.rho_m = rho;
    r.dts_s = oc.clock_s;
    r.sat_ecef_rx = s;
    r.ok = true;
    if (std::fabs(rho / kC - tau) < 1e-13) break;
    tau = rho / kC;
  }
  return r;
}

double first_tgd_m(const ports::NavData& nav, const SatId& sat) {
  // Same choice as core/solver (RTKLIB gettgd): the first record of the satellite.
  const int type = sat.sys == GnssSystem::kGalileo ? 1 : 0;
  for (const KeplerEphemeris& e : nav.eph)
    if (e.sat == sat) return e.tgd_s[type] * kC;
  return 0.0;
}

double isb_m(GnssSystem sys) {
  // Receiver inter-system biases (hardware group delays), constant.
  switch (sys) {
    case GnssSystem::kGalileo: return 4.2;
    case GnssSystem::kBeidou: return -7.5;
    default: return 0.0;
  }
}

// C/N0: LOS grows with elevation (antenna gain pattern); a reflection loses
// 6-12 dB (reflection coefficient of glass/concrete), diffraction 10-16 dB.
double cn0_model(double el_deg, PathKind kind, double loss_db) {
  const double los = 34.0 + 14.0 * std::pow(std::sin(std::max(el_deg, 0.0) * kDegToRad), 0.7);
  return kind == PathKind::kLos ? los : los - loss_db;
}

// kUrban (GnssSimConfig::Cn0Model): spreads fitted by tests/tools/cn0_truth_residuals.py
// to the TST 2019 drive's C/N0 deficits (docs/simulator.md "C/N0 realism").
constexpr double kUrbanOffsetSigma_db = 2.5;
constexpr double kUrbanFadeSigma_db = 3.0;
constexpr double kUrbanFadeTau_s = 10.0;
constexpr double kUrbanWhiteSigma_db = 1.5;
constexpr double kUrbanLossMin_db = 4.0;
constexpr double kUrbanLossMax_db = 18.0;

// Code noise grows as C/N0 drops (DLL thermal noise ~ 1/sqrt(C/N0)).
double code_sigma_m(double cn0_dbhz) { return std::clamp(0.3 * std::pow(10.0, (45.0 - cn0_dbhz) / 20.0), 0.2, 5.0); }

}  // namespace

double signal_frequency_hz(GnssSystem sys) { return sys == GnssSystem::kBeidou ? kFreqB1I_hz : kFreqL1_hz; }

std::vector<GnssEpoch> simulate_gnss(const Scene& scene, const VehicleRig& rig, const ports::NavData& nav,
                                     const GnssSimConfig& cfg) {
  const NavView view = nav.view();
  std::vector<SatId> sats;
  for (const KeplerEphemeris& e : nav.eph) {
    if ((system_bit(e.sat.sys) & cfg.systems) == 0) continue;
    if (std::find(sats.begin(), sats.end(), e.sat) == sats.end()) sats.push_back(e.sat);
  }
  std::sort(sats.begin(), sats.end(), [](const SatId& a, const SatId& b) { return a.index() < b.index(); });

  SimRng rng(cfg.seed, Stream::kGnss);
  SimRng urban_rng(cfg.seed, Stream::kGnss, 1);  // kUrban's own draws (the main stream stays aligned)
  const bool urban = cfg.noise && cfg.cn0_model == GnssSimConfig::Cn0Model::kUrban;
  // Receiver clock: 120 ns offset, 2 ns/s drift (TCXO), random walk 0.5 ns/sqrt(s).
  double clk_s = 120e-9;
  const double drift_sps = 2e-9;
  struct Track {
    bool was_tracked = false;
    double ambiguity_cyc = 0.0;
    double multipath_m = 0.0;
    double loss_db = 8.0;
    double urban_offset_db = 0.0;  ///< kUrban: this track's C/N0 offset (satellite power, antenna pattern)
    double urban_loss_db = 8.0;    ///< kUrban: reflection loss of this track
    double urban_fade_db = 0.0;    ///< kUrban: slow fading (Gauss-Markov), updated every visible epoch
  };
  std::map<int, Track> tracks;
  QueryScratch scratch;
  scene.make_scratch(&scratch);
  SignalPathOptions opt;

  std::vector<GnssEpoch> out;
  const int n = static_cast<int>(std::floor(cfg.duration_s * cfg.rate_hz + 1e-9));
  for (int k = 0; k <= n; ++k) {
    const double t = k / cfg.rate_hz;
    if (k > 0) {
      clk_s += drift_sps / cfg.rate_hz;
      if (cfg.noise) clk_s += rng.normal(0.0, 0.5e-9 * std::sqrt(1.0 / cfg.rate_hz));
    }
    GnssEpoch ep;
    ep.t_s = t;
    // The receiver tags epochs on whole steps of its own clock; the true
    // reception time is the tag minus the clock offset (RINEX keeps only
    // 0.1 us of the tag, so the tag must be exact and the truth follows it).
    ep.rx_time = add_s(cfg.t0, t);
    const GnssTime t_true = add_s(ep.rx_time, -clk_s);
    const Eigen::Vector3d ant = antenna_enu(scene.ego, rig, t - clk_s);
    const Eigen::Vector3d ant_ecef = enu_to_ecef(ant, cfg.enu_origin);
    const Geodetic ant_geo = ecef_to_geodetic(ant_ecef);
    const std::vector<ConvexPrism> buses = scene.buses_at(t);
    for (const SatId& sat : sats) {
      const int ie = select_kepler(view, sat, ep.rx_time, false);
      if (ie < 0) continue;
      const KeplerEphemeris& eph = nav.eph[static_cast<std::size_t>(ie)];
      if (eph.svh != 0) continue;
      const SatRange sr = solve_range(t_true, ant_ecef, eph);
      if (!sr.ok) continue;
      const Eigen::Vector3d los = (sr.sat_ecef_rx - ant_ecef).normalized();
      const AzEl ae = line_of_sight_az_el(ant_geo, los);
      if (ae.el_rad <= 0.0) continue;
      SatEpoch se;
      se.t_s = t;
      se.sat = sat;
      se.antenna_enu = ant;
      se.sat_enu = ecef_to_enu(sr.sat_ecef_rx, cfg.enu_origin);
      se.az_deg = ae.az_rad * kRadToDeg;
      se.el_deg = ae.el_rad * kRadToDeg;
      se.path = trace_signal(scene, buses, ant, se.sat_enu, opt, &scratch);
      Track& tr = tracks[sat.index()];
      if (!tr.was_tracked) {
        tr.ambiguity_cyc = std::round(rng.uniform(-2e7, 2e7));
        tr.loss_db = cfg.noise ? rng.uniform(6.0, 12.0) : 8.0;
        if (urban) {
          tr.urban_offset_db = urban_rng.normal(0.0, kUrbanOffsetSigma_db);
          tr.urban_loss_db = urban_rng.uniform(kUrbanLossMin_db, kUrbanLossMax_db);
        }
      }
      double loss = urban ? tr.urban_loss_db : tr.loss_db;
      if (se.path.kind == PathKind::kDiffracted) loss += 6.0;
      se.cn0_dbhz = cn0_model(se.el_deg, se.path.kind, loss);
      if (cfg.noise) se.cn0_dbhz += rng.normal(0.0, 1.0);
      if (urban) {
        const double phi = std::exp(-1.0 / (kUrbanFadeTau_s * cfg.rate_hz));
        tr.urban_fade_db = phi * tr.urban_fade_db + std::sqrt(1 - phi * phi) * kUrbanFadeSigma_db * urban_rng.normal();
        se.cn0_dbhz += tr.urban_offset_db + tr.urban_fade_db + urban_rng.normal(0.0, kUrbanWhiteSigma_db);
      }
      se.tracked = se.path.kind != PathKind::kBlocked && se.el_deg >= cfg.min_elevation_deg &&
                   se.cn0_dbhz >= cfg.cn0_track_threshold_dbhz;
      if (se.tracked) {
        const double f = signal_frequency_hz(sat.sys);
        const double lambda = kC / f;
        const double iono_l1 = klobuchar_gps_l1_m(t_true, nav.ion_gps, ant_geo, ae);
        const double iono = iono_l1 * (kFreqL1_hz / f) * (kFreqL1_hz / f);
        const double trop = saastamoinen_delay_m(ant_geo, ae);
        // Small LOS multipath: Gauss-Markov, tau 20 s, larger at low elevation.
        double eps = 0.0;
        if (cfg.noise) {
          const double sig_mp = 0.6 * std::exp(-se.el_deg / 25.0);
          const double phi = std::exp(-1.0 / (20.0 * cfg.rate_hz));
          tr.multipath_m = phi * tr.multipath_m + std::sqrt(1 - phi * phi) * sig_mp * rng.normal();
          eps = tr.multipath_m + rng.normal(0.0, code_sigma_m(se.cn0_dbhz));
        }
        const double common = sr.rho_m + kC * (clk_s - sr.dts_s) + trop + isb_m(sat.sys) + se.path.delay_m;
        se.pr_m = common + first_tgd_m(nav, sat) + iono + eps;
        // Phase: ionosphere advances the phase; noise 3 mm.
        se.cp_cyc = (common - iono + (cfg.noise ? rng.normal(0.0, 0.003) : 0.0)) / lambda + tr.ambiguity_cyc;
        // Doppler from the range rate over +-0.05 s (the sign convention of
        // RINEX: positive for an approaching satellite).
        const Eigen::Vector3d ant_a = enu_to_ecef(antenna_enu(scene.ego, rig, t - 0.05), cfg.enu_origin);
        const Eigen::Vector3d ant_b = enu_to_ecef(antenna_enu(scene.ego, rig, t + 0.05), cfg.enu_origin);
        const SatRange a = solve_range(add_s(t_true, -0.05), ant_a, eph);
        const SatRange b = solve_range(add_s(t_true, 0.05), ant_b, eph);
        const double rate_mps = ((b.rho_m - kC * b.dts_s) - (a.rho_m - kC * a.dts_s)) / 0.1 + kC * drift_sps;
        se.dop_hz = -rate_mps / lambda;
        se.lli = !tr.was_tracked;
      }
      tr.was_tracked = se.tracked;
      ep.sats.push_back(se);
    }
    out.push_back(std::move(ep));
  }
  return out;
}

}  // namespace skyray::sim
