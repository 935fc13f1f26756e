#include <gtest/gtest.h>

#include <cmath>

#include "core/geo/wgs84.hpp"

namespace skyray {
namespace {

TEST(Geodesy, ClosedFormPoints) {
  // Equator/prime meridian: (a, 0, 0); pole: (0, 0, b) with b = a (1 - f).
  Eigen::Vector3d r = geodetic_to_ecef({0.0, 0.0, 0.0});
  EXPECT_NEAR(r.x(), kWgs84A_m, 1e-9);
  EXPECT_NEAR(r.y(), 0.0, 1e-9);
  r = geodetic_to_ecef({kPi / 2, 0.0, 100.0});
  EXPECT_NEAR(r.z(), kWgs84A_m * (1.0 - kWgs84F) + 100.0, 1e-6);
  EXPECT_NEAR(r.x(), 0.0, 1e-6);
  const Geodetic g = ecef_to_geodetic(Eigen::Vector3d(0.0, kWgs84A_m + 10.0, 0.0));
  EXPECT_NEAR(g.lat_rad, 0.0, 1e-12);
  EXPECT_NEAR(g.lon_rad, kPi / 2, 1e-12);
  EXPECT_NEAR(g.height_m, 10.0, 1e-6);
}

TEST(Geodesy, RoundTripGeonet0759) {
  // GSI GEONET 0759 published ECEF (RINEX header, cm accuracy).
  const Eigen::Vector3d r(-3976219.5082, 3382372.5671, 3652512.9849);
  const Geodetic g = ecef_to_geodetic(r);
  EXPECT_NEAR(g.lat_rad * kRadToDeg, 35.16087, 1e-4);  // Kanagawa, Japan
  EXPECT_NEAR(g.lon_rad * kRadToDeg, 139.61383, 1e-4);
  EXPECT_NEAR((geodetic_to_ecef(g) - r).norm(), 0.0, 1e-4);
}

TEST(Geodesy, EnuAndAzimuthElevation) {
  const Geodetic o{22.3 * kDegToRad, 114.17 * kDegToRad, 10.0};
  const Eigen::Matrix3d rot = ecef_to_enu_rotation(o);
  EXPECT_NEAR((rot * rot.transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  // A point 100 m north and 50 m up.
  const Eigen::Vector3d p = enu_to_ecef(Eigen::Vector3d(0.0, 100.0, 50.0), o);
  const Eigen::Vector3d back = ecef_to_enu(p, o);
  EXPECT_NEAR(back.y(), 100.0, 1e-6);
  EXPECT_NEAR(back.z(), 50.0, 1e-6);
  const Eigen::Vector3d los = (p - geodetic_to_ecef(o)).normalized();
  const AzEl ae = line_of_sight_az_el(o, los);
  EXPECT_NEAR(ae.az_rad, 0.0, 1e-9);
  EXPECT_NEAR(ae.el_rad, std::atan2(50.0, 100.0), 1e-9);
  // East at 30 deg elevation -> azimuth 90 deg.
  const Eigen::Vector3d e_enu = az_el_to_enu_unit({kPi / 2, kPi / 6});
  const AzEl ae2 = line_of_sight_az_el(o, rot.transpose() * e_enu);
  EXPECT_NEAR(ae2.az_rad, kPi / 2, 1e-12);
  EXPECT_NEAR(ae2.el_rad, kPi / 6, 1e-12);
  // Receiver at the Earth's centre (RTKLIB start): every satellite at the zenith.
  EXPECT_NEAR(line_of_sight_az_el(ecef_to_geodetic(Eigen::Vector3d::Zero()), los).el_rad, kPi / 2, 1e-12);
}

}  // namespace
}  // namespace skyray

#include "core/gnss/ionosphere.hpp"

namespace skyray {
namespace {

TEST(Ionosphere, BdsKlobucharClosedFormAtZenith) {
  // At the zenith psi = 0, the pierce point is the receiver and the slant factor is 1:
  // I = c (5e-9 + a0 cos(2 pi (t - 50400) / A4)) with A2 = a0, A4 = b0 (BDS ICD 5.2.4.7).
  KlobucharParams p;
  p.alpha[0] = 2e-8;
  p.beta[0] = 100000.0;
  const Geodetic rx{0.3, 0.0, 10.0};  // longitude 0: local time = BDT seconds of day
  const AzEl zen{0.0, kPi / 2};
  // BDT 14:00 (50400 s of day) = GPST 14:00:14.
  const GnssTime t = bdt_to_gpst(from_calendar(2019, 4, 28, 14, 0, 0.0));
  EXPECT_NEAR(klobuchar_bds_b1i_m(t, p, rx, zen), 299792458.0 * (5e-9 + 2e-8), 1e-6);
  const GnssTime t2 = bdt_to_gpst(from_calendar(2019, 4, 28, 18, 0, 0.0));  // 14400 s later, < A4/4
  EXPECT_NEAR(klobuchar_bds_b1i_m(t2, p, rx, zen), 299792458.0 * (5e-9 + 2e-8 * std::cos(2 * kPi * 14400.0 / 100000.0)), 1e-6);
  const GnssTime night = bdt_to_gpst(from_calendar(2019, 4, 28, 2, 0, 0.0));
  EXPECT_NEAR(klobuchar_bds_b1i_m(night, p, rx, zen), 299792458.0 * 5e-9, 1e-6);
  EXPECT_EQ(klobuchar_bds_b1i_m(t, KlobucharParams{}, rx, zen), 0.0);  // no coefficients: no model
  EXPECT_EQ(klobuchar_bds_b1i_m(t, p, rx, AzEl{0.0, -0.1}), 0.0);
}

}  // namespace
}  // namespace skyray
