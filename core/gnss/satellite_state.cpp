#include "core/gnss/satellite_state.hpp"

#include "core/geo/wgs84.hpp"
#include "core/gnss/constants.hpp"
#include "core/gnss/ephemeris_select.hpp"
#include "core/gnss/glonass_orbit.hpp"
#include "core/gnss/kepler_orbit.hpp"

namespace skyray {
namespace {

constexpr double kVelocityStep_s = 1e-3;  // forward difference for velocity and drift

// The same steps for both kinds of broadcast ephemeris: clock at the nominal
// transmission time, position at the corrected one, then a 1 ms step for velocity.
template <typename Eph, typename ClockFn, typename OrbitFn>
SatelliteState state_from(const GnssTime& t0, const Eph& eph, ClockFn clock_at, OrbitFn orbit_at) {
  SatelliteState st;
  const GnssTime tx = add_s(t0, -clock_at(t0, eph));
  const OrbitClock a = orbit_at(tx, eph);
  const OrbitClock b = orbit_at(add_s(tx, kVelocityStep_s), eph);
  if (!a.ok || !b.ok) return st;
  st.pos_ecef_m = a.pos_ecef_m;
  st.vel_ecef_mps = (b.pos_ecef_m - a.pos_ecef_m) / kVelocityStep_s;
  st.clock_s = a.clock_s;
  st.clock_drift_sps = (b.clock_s - a.clock_s) / kVelocityStep_s;
  st.variance_m2 = a.variance_m2;
  st.svh = eph.svh;
  st.ok = true;
  return st;
}

}  // namespace

SatelliteState compute_satellite_state(const GnssTime& rx_time, double pr_m, const SatId& sat,
                                       const NavView& nav, bool galileo_fnav) {
  if (!(pr_m > 0.0) || pr_m > 1e9) return SatelliteState{};
  const GnssTime t0 = add_s(rx_time, -pr_m / kSpeedOfLight_mps);
  if (sat.sys == GnssSystem::kGlonass) {
    const int k = select_glonass(nav, sat, rx_time);
    if (k < 0) return SatelliteState{};
    return state_from(t0, nav.geph[static_cast<std::size_t>(k)], glonass_clock, glonass_position);
  }
  const int k = select_kepler(nav, sat, rx_time, galileo_fnav);
  if (k < 0) return SatelliteState{};
  return state_from(t0, nav.eph[static_cast<std::size_t>(k)], kepler_clock, kepler_position);
}

double geometric_range_m(const Eigen::Vector3d& rs, const Eigen::Vector3d& rr, Eigen::Vector3d* e) {
  if (rs.norm() < kWgs84A_m) return -1.0;
  const Eigen::Vector3d d = rs - rr;
  const double r = d.norm();
  if (!(r > 0.0)) return -1.0;
  *e = d / r;
  // Sagnac: Earth rotates during the flight (IS-GPS-200 20.3.3.4.3.4).
  return r + kOmegaEarthGps_radps * (rs.x() * rr.y() - rs.y() * rr.x()) / kSpeedOfLight_mps;
}

}  // namespace skyray
