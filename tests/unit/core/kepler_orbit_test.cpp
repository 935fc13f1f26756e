#include <gtest/gtest.h>

#include <cmath>

#include "core/geo/wgs84.hpp"
#include "core/gnss/constants.hpp"
#include "core/gnss/ephemeris_select.hpp"
#include "core/gnss/glonass_orbit.hpp"
#include "core/gnss/kepler_orbit.hpp"

namespace skyray {
namespace {

KeplerEphemeris circular(GnssSystem sys, int prn) {
  KeplerEphemeris e;
  e.sat = {sys, static_cast<std::uint8_t>(prn)};
  e.sqrt_a = 5153.7;
  e.a_m = e.sqrt_a * e.sqrt_a;
  e.toe = GnssTime::from_week_tow(2051, 0.0);
  e.toc = e.toe;
  e.toes = 0.0;
  return e;
}

TEST(KeplerOrbit, CircularEquatorialClosedForm) {
  const KeplerEphemeris e = circular(GnssSystem::kGps, 1);
  const double a = e.a_m;
  // At toe: on the x axis.
  OrbitClock oc = kepler_position(e.toe, e);
  ASSERT_TRUE(oc.ok);
  EXPECT_NEAR(oc.pos_ecef_m.x(), a, 1e-6);
  EXPECT_NEAR(oc.pos_ecef_m.y(), 0.0, 1e-6);
  // After a quarter period the satellite is at u = 90 deg in inertial space, and the
  // Earth has turned by omega_e * t: ECEF (a sin(we t), a cos(we t), 0).
  const double period = 2.0 * kPi * std::sqrt(a * a * a / kMuGps_m3ps2);
  const double t = period / 4.0;
  oc = kepler_position(add_s(e.toe, t), e);
  const double w = kOmegaEarthGps_radps * t;
  EXPECT_NEAR(oc.pos_ecef_m.x(), a * std::sin(w), 1e-4);
  EXPECT_NEAR(oc.pos_ecef_m.y(), a * std::cos(w), 1e-4);
  EXPECT_NEAR(oc.pos_ecef_m.z(), 0.0, 1e-6);
  EXPECT_NEAR(oc.clock_s, 0.0, 1e-15);  // e = 0: no relativistic term
}

TEST(KeplerOrbit, RelativisticTermEqualsIcdConstant) {
  KeplerEphemeris e = circular(GnssSystem::kGps, 1);
  e.e = 0.01;
  e.m0_rad = 1.0;
  e.af0_s = 1e-4;
  const OrbitClock oc = kepler_position(e.toe, e);
  // Solve Kepler independently (bisection) and apply F e sqrt(A) sin E, F = -4.442807633e-10.
  double lo = 0.0, hi = 2.0 * kPi;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid - e.e * std::sin(mid) - 1.0 > 0.0) hi = mid; else lo = mid;
  }
  const double ecc = 0.5 * (lo + hi);
  EXPECT_NEAR(oc.clock_s, 1e-4 + -4.442807633e-10 * e.e * e.sqrt_a * std::sin(ecc), 1e-15);
  EXPECT_NEAR((oc.pos_ecef_m.norm()), e.a_m * (1.0 - e.e * std::cos(ecc)), 1e-4);
}

TEST(KeplerOrbit, RejectsBadElements) {
  KeplerEphemeris e = circular(GnssSystem::kGps, 1);
  e.a_m = 0.0;
  EXPECT_FALSE(kepler_position(e.toe, e).ok);
  e = circular(GnssSystem::kGps, 1);
  e.e = 0.9999999;  // Newton cannot converge from M
  e.m0_rad = 0.1;
  const OrbitClock oc = kepler_position(e.toe, e);
  EXPECT_TRUE(!oc.ok || oc.pos_ecef_m.allFinite());
}

TEST(KeplerOrbit, UraAndSisaTables) {
  EXPECT_EQ(ura_index(2.0), 0);
  EXPECT_EQ(ura_index(2.4), 0);
  EXPECT_EQ(ura_index(2.5), 1);
  EXPECT_EQ(ura_index(1e9), 15);
  EXPECT_DOUBLE_EQ(ura_variance_m2(GnssSystem::kGps, 0), 2.4 * 2.4);
  EXPECT_DOUBLE_EQ(ura_variance_m2(GnssSystem::kGps, 15), 6144.0 * 6144.0);
  EXPECT_EQ(sisa_index(0.3), 30);
  EXPECT_NEAR(ura_variance_m2(GnssSystem::kGalileo, sisa_index(0.3)), 0.09, 1e-12);
  EXPECT_EQ(sisa_index(3.12), 106);  // RTKLIB b34 rounding, see kepler_orbit.cpp
  EXPECT_EQ(sisa_index(-1.0), 255);
  EXPECT_DOUBLE_EQ(ura_variance_m2(GnssSystem::kGalileo, 255), 500.0 * 500.0);
}

TEST(EphemerisSelect, NearestToeWithinAgeAndGalileoRules) {
  KeplerEphemeris tab[4] = {circular(GnssSystem::kGps, 5), circular(GnssSystem::kGps, 5), circular(GnssSystem::kGalileo, 3),
                            circular(GnssSystem::kGalileo, 3)};
  tab[1].toe = add_s(tab[0].toe, 7200.0);
  tab[2].code = 1 << 9;  // I/NAV
  tab[3].code = 1 << 8;  // F/NAV
  tab[3].toe = add_s(tab[2].toe, -600.0);
  NavView nav;
  nav.eph = Span<const KeplerEphemeris>(tab, 4);
  const GnssTime t0 = tab[0].toe;
  EXPECT_EQ(select_kepler(nav, tab[0].sat, add_s(t0, 3000.0), false), 0);
  EXPECT_EQ(select_kepler(nav, tab[0].sat, add_s(t0, 3600.0), false), 1);  // tie -> later entry
  EXPECT_EQ(select_kepler(nav, tab[0].sat, add_s(t0, 7200.0 + 7202.0), false), -1);
  EXPECT_EQ(select_kepler(nav, tab[2].sat, add_s(t0, 10.0), false), 2);
  EXPECT_EQ(select_kepler(nav, tab[2].sat, add_s(t0, -10.0), false), -1);  // toe in the future
  EXPECT_EQ(select_kepler(nav, tab[2].sat, add_s(t0, 10.0), true), 3);
  EXPECT_EQ(select_kepler(nav, SatId{GnssSystem::kGps, 6}, t0, false), -1);
}

TEST(GlonassOrbit, StaysOnOrbitAndReturns) {
  GlonassEphemeris g;
  g.sat = {GnssSystem::kGlonass, 1};
  // A GLONASS-like state: radius 25,510 km, circular speed in the rotating frame.
  const double r = 25510e3;
  const double v = std::sqrt(kMuGlo_m3ps2 / r);
  g.pos_m[0] = r;
  g.vel_mps[1] = v - kOmegaEarthGlo_radps * r;  // inertial speed minus frame rotation
  g.vel_mps[2] = 0.0;
  g.toe = GnssTime::from_week_tow(2108, 0.0);
  const OrbitClock fwd = glonass_position(add_s(g.toe, 900.0), g);
  ASSERT_TRUE(fwd.ok);
  // J2 perturbs the radius by well under a kilometre over 15 minutes.
  EXPECT_NEAR(fwd.pos_ecef_m.norm(), r, 2000.0);
  g.taun_s = 1e-5;
  g.gamn = 1e-12;
  EXPECT_NEAR(glonass_clock(add_s(g.toe, 100.0), g), -1e-5 + 1e-12 * (100.0 + 1e-5), 1e-17);
  EXPECT_FALSE(glonass_position(add_s(g.toe, 1e7), g).ok);  // hostile toe: refused, no endless loop
}

}  // namespace
}  // namespace skyray
