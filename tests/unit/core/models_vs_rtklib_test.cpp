// Klobuchar, Saastamoinen and ECEF->geodetic against RTKLIB 2.4.3 b34's own
// functions (libRTKLib.so from Debian) on many random inputs.
#include <gtest/gtest.h>

#include <ctime>
#include <random>

#include "core/geo/wgs84.hpp"
#include "core/gnss/ionosphere.hpp"
#include "core/gnss/troposphere.hpp"

extern "C" {
struct rtk_gtime_t {
  std::time_t time;
  double sec;
};
rtk_gtime_t epoch2time(const double* ep);
double ionmodel(rtk_gtime_t t, const double* ion, const double* pos, const double* azel);
double tropmodel(rtk_gtime_t t, const double* pos, const double* azel, double humi);
void ecef2pos(const double* r, double* pos);
// Call-backs libRTKLib expects its host program to provide.
int showmsg(const char*, ...) { return 0; }
void settspan(rtk_gtime_t, rtk_gtime_t) {}
void settime(rtk_gtime_t) {}
}

namespace skyray {
namespace {

TEST(ModelsVsRtklib, KlobucharMatchesIonmodel) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double ion[8] = {1.118e-08, 7.451e-09, -5.961e-08, -1.192e-07, 8.806e+04, 4.915e+04, -1.311e+05, -3.277e+05};
  KlobucharParams p;
  for (int i = 0; i < 4; ++i) {
    p.alpha[i] = ion[i];
    p.beta[i] = ion[4 + i];
  }
  for (int k = 0; k < 2000; ++k) {
    const double ep[6] = {2019, 4, 28, std::floor(u(rng) * 24), std::floor(u(rng) * 60), std::floor(u(rng) * 60)};
    const rtk_gtime_t rt = epoch2time(ep);
    const GnssTime t = from_calendar(2019, 4, 28, static_cast<int>(ep[3]), static_cast<int>(ep[4]), ep[5]);
    const double pos[3] = {(u(rng) - 0.5) * 3.0, (u(rng) - 0.5) * 6.2, u(rng) * 2000.0 - 100.0};
    const double azel[2] = {u(rng) * 6.283, u(rng) * 1.5707 + 0.001};
    const double ref = ionmodel(rt, ion, pos, azel);
    const double got = klobuchar_gps_l1_m(t, p, Geodetic{pos[0], pos[1], pos[2]}, AzEl{azel[0], azel[1]});
    ASSERT_NEAR(got, ref, 1e-9) << "case " << k;
  }
  // All-zero coefficients select the default set in both.
  const double zero[8] = {};
  const double ep[6] = {2019, 4, 28, 12, 0, 0};
  const double pos[3] = {0.39, 1.99, 10.0}, azel[2] = {1.0, 0.5};
  EXPECT_NEAR(klobuchar_gps_l1_m(from_calendar(2019, 4, 28, 12, 0, 0), KlobucharParams{}, Geodetic{pos[0], pos[1], pos[2]},
                                 AzEl{azel[0], azel[1]}),
              ionmodel(epoch2time(ep), zero, pos, azel), 1e-9);
}

TEST(ModelsVsRtklib, SaastamoinenMatchesTropmodel) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double ep[6] = {2020, 6, 3, 3, 0, 0};
  for (int k = 0; k < 2000; ++k) {
    const double pos[3] = {(u(rng) - 0.5) * 3.1, (u(rng) - 0.5) * 6.2, u(rng) * 11000.0 - 500.0};
    const double azel[2] = {u(rng) * 6.283, (u(rng) - 0.05) * 1.5707};
    const double ref = tropmodel(epoch2time(ep), pos, azel, 0.7);
    const double got = saastamoinen_delay_m(Geodetic{pos[0], pos[1], pos[2]}, AzEl{azel[0], azel[1]});
    ASSERT_NEAR(got, ref, 1e-9) << "case " << k;
  }
}

TEST(ModelsVsRtklib, EcefToGeodeticMatchesEcef2pos) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 2000; ++k) {
    const double r[3] = {u(rng) * 7e6, u(rng) * 7e6, u(rng) * 7e6};
    double ref[3];
    ecef2pos(r, ref);
    const Geodetic g = ecef_to_geodetic(Eigen::Vector3d(r[0], r[1], r[2]));
    ASSERT_NEAR(g.lat_rad, ref[0], 1e-12);
    ASSERT_NEAR(g.lon_rad, ref[1], 1e-12);
    ASSERT_NEAR(g.height_m, ref[2], 1e-6);
  }
}

}  // namespace
}  // namespace skyray
