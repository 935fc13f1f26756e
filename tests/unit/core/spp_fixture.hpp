// Synthetic single-epoch measurements from real broadcast ephemerides (bundled
// GEONET nav file), built with an explicit light-time iteration in a rotating
// frame — a different formulation from the solver's Sagnac term.
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include "core/gnss/constants.hpp"
#include "core/gnss/ephemeris_select.hpp"
#include "core/gnss/kepler_orbit.hpp"
#include "ports/rinex/rinex_nav_reader.hpp"
#include "tests/common/test_data.hpp"

namespace skyray::test {

struct SyntheticEpoch {
  ports::NavData nav;
  ObsEpoch epoch;
  Eigen::Vector3d truth_ecef = Eigen::Vector3d(-3976219.5082, 3382372.5671, 3652512.9849);
  double clock_bias_s = 1.2e-4;
};

inline bool make_synthetic_epoch(SyntheticEpoch* s) {
  ports::ParseError err;
  if (!ports::read_rinex_nav(bundled_data("rtklib-test-rinex/07590920.05n"), &s->nav, &err)) return false;
  s->nav.finalize();
  const NavView nav = s->nav.view();
  s->epoch.time = from_calendar(2005, 4, 2, 0, 30, 0.0);
  s->epoch.n = 0;
  for (int prn = 1; prn <= 32; ++prn) {
    const SatId sat{GnssSystem::kGps, static_cast<std::uint8_t>(prn)};
    const int k = select_kepler(nav, sat, s->epoch.time, false);
    if (k < 0) continue;
    const KeplerEphemeris& e = nav.eph[static_cast<std::size_t>(k)];
    // The epoch tag is receiver time; the true reception time is earlier by the clock bias.
    const GnssTime t_true = add_s(s->epoch.time, -s->clock_bias_s);
    double tau = 0.075;
    OrbitClock oc;
    for (int it = 0; it < 20; ++it) {
      const GnssTime t_tx_true = add_s(t_true, -tau);
      oc = kepler_position(t_tx_true, e);  // satellite clock does not move the true transmission instant
      const double th = kOmegaEarthGps_radps * tau;  // frame rotation during the flight
      const Eigen::Vector3d rs(std::cos(th) * oc.pos_ecef_m.x() + std::sin(th) * oc.pos_ecef_m.y(),
                               -std::sin(th) * oc.pos_ecef_m.x() + std::cos(th) * oc.pos_ecef_m.y(), oc.pos_ecef_m.z());
      tau = (rs - s->truth_ecef).norm() / kSpeedOfLight_mps;
    }
    const Eigen::Vector3d up = s->truth_ecef.normalized();
    if ((oc.pos_ecef_m - s->truth_ecef).normalized().dot(up) < std::sin(10.5 * 3.14159265 / 180.0)) continue;
    SatObs so;
    so.sat = sat;
    so.sig[0].code = {'1', 'C'};
    so.sig[0].pr_m = kSpeedOfLight_mps * (tau + s->clock_bias_s - oc.clock_s + e.tgd_s[0]);
    // (oc.clock_s is evaluated at the true transmission time: P = c (t_rx - t_tx^sat clock))
    so.sig[0].cn0_dbhz = 45.0;
    s->epoch.sats[s->epoch.n++] = so;
  }
  return s->epoch.n >= 7;
}

}  // namespace skyray::test
