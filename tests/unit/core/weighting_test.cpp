#include <gtest/gtest.h>

#include <cmath>

#include "core/geo/wgs84.hpp"
#include "core/solver/spp_solver.hpp"
#include "core/solver/weighting.hpp"

namespace skyray {
namespace {

TEST(Weighting, GoGpsSnrFactorWorkedValues) {
  // docs/algorithms.md section 2.1, SNR part only (el = 90 deg): goGPS defaults.
  const GoGpsParams p = GoGpsParams::paper();
  const double zen = kPi / 2;
  EXPECT_NEAR(gogps_cofactor(p, zen, 50.0), 1.0, 1e-12);
  EXPECT_NEAR(gogps_cofactor(p, zen, 10.0), 30.0, 1e-9);  // = A at S = F
  EXPECT_NEAR(gogps_cofactor(p, zen, 45.0), 1.54, 0.01);
  EXPECT_NEAR(gogps_cofactor(p, zen, 40.0), 2.37, 0.01);
  EXPECT_NEAR(gogps_cofactor(p, zen, 30.0), 5.55, 0.01);
  EXPECT_NEAR(gogps_cofactor(p, zen, 20.0), 12.9, 0.05);
  EXPECT_NEAR(gogps_cofactor(p, zen, 15.0), 19.7, 0.05);
  EXPECT_NEAR(gogps_cofactor(p, zen, 60.0), 0.42, 0.01);  // Wen's code: no clamp
  GoGpsParams clamp = p;
  clamp.clamp_above_threshold = true;
  EXPECT_DOUBLE_EQ(gogps_cofactor(clamp, 30.0 * kDegToRad, 55.0), 1.0);  // goGPS overwrites the whole q
  // Elevation factor 1/sin^2(el).
  EXPECT_NEAR(gogps_cofactor(p, 30.0 * kDegToRad, 50.0), 4.0, 1e-9);
  // Wen's R-WLS set (50, 30, 20, 35).
  const GoGpsParams r = GoGpsParams::wen_rwls();
  EXPECT_NEAR(gogps_cofactor(r, zen, 20.0), 306.0, 1.0);
  EXPECT_NEAR(gogps_cofactor(r, zen, 30.0), 67.8, 0.1);
  EXPECT_NEAR(gogps_cofactor(r, zen, 35.0), 30.0, 1e-9);
  EXPECT_NEAR(gogps_cofactor(r, zen, 40.0), 12.3, 0.05);
  EXPECT_NEAR(gogps_cofactor(r, zen, 45.0), 4.35, 0.01);
  // Hostile C/N0 never gives a non-positive cofactor.
  EXPECT_GT(gogps_cofactor(p, zen, 400.0), 0.0);
}

TEST(Weighting, RtklibVariance) {
  const RtklibErrorModel m;
  // 100^2 (0.003^2 + 0.003^2 / sin el): 0.18 m^2 at the zenith, sin el not sin^2 el.
  EXPECT_NEAR(rtklib_measurement_variance_m2(m, kPi / 2, GnssSystem::kGps), 0.18, 1e-12);
  EXPECT_NEAR(rtklib_measurement_variance_m2(m, 30.0 * kDegToRad, GnssSystem::kBeidou), 0.09 + 0.18, 1e-12);
  EXPECT_NEAR(rtklib_measurement_variance_m2(m, kPi / 2, GnssSystem::kGlonass), 0.18 * 2.25, 1e-12);
  // Floored at 5 deg.
  EXPECT_DOUBLE_EQ(rtklib_measurement_variance_m2(m, 0.0, GnssSystem::kGps),
                   rtklib_measurement_variance_m2(m, 5.0 * kDegToRad, GnssSystem::kGps));
}

TEST(Weighting, ChiSquareTable) {
  // Chi-square quantiles at alpha = 0.001 (RTKLIB table, standard statistical values).
  EXPECT_DOUBLE_EQ(chi_square_threshold(1), 10.8);
  EXPECT_DOUBLE_EQ(chi_square_threshold(5), 20.5);
  EXPECT_DOUBLE_EQ(chi_square_threshold(10), 29.6);
  EXPECT_DOUBLE_EQ(chi_square_threshold(30), 59.7);
  EXPECT_DOUBLE_EQ(chi_square_threshold(0), 0.0);
}

}  // namespace
}  // namespace skyray
