#include "core/gnss/ionosphere.hpp"

#include <cmath>

#include "core/gnss/constants.hpp"

namespace skyray {
namespace {

constexpr KlobucharParams kDefaultGps = {{0.1118e-07, -0.7451e-08, -0.5961e-07, 0.1192e-06},
                                         {0.1167e+06, -0.2294e+06, -0.1311e+06, 0.1049e+07}};

}  // namespace

double klobuchar_gps_l1_m(const GnssTime& t, const KlobucharParams& ion_in, const Geodetic& rx,
                          const AzEl& ae) {
  if (rx.height_m < -1e3 || ae.el_rad <= 0.0) return 0.0;
  const KlobucharParams& ion = ion_in.valid() ? ion_in : kDefaultGps;
  // Earth-centred angle and ionospheric pierce point, in semicircles.
  const double psi = 0.0137 / (ae.el_rad / kPi + 0.11) - 0.022;
  double phi = rx.lat_rad / kPi + psi * std::cos(ae.az_rad);
  if (phi > 0.416) phi = 0.416;
  if (phi < -0.416) phi = -0.416;
  const double lam = rx.lon_rad / kPi + psi * std::sin(ae.az_rad) / std::cos(phi * kPi);
  phi += 0.064 * std::cos((lam - 1.617) * kPi);  // geomagnetic latitude
  double tt = 43200.0 * lam + t.tow_s();
  tt -= std::floor(tt / 86400.0) * 86400.0;
  const double f = 1.0 + 16.0 * std::pow(0.53 - ae.el_rad / kPi, 3.0);
  double amp = ion.alpha[0] + phi * (ion.alpha[1] + phi * (ion.alpha[2] + phi * ion.alpha[3]));
  double per = ion.beta[0] + phi * (ion.beta[1] + phi * (ion.beta[2] + phi * ion.beta[3]));
  if (amp < 0.0) amp = 0.0;
  if (per < 72000.0) per = 72000.0;
  const double x = 2.0 * kPi * (tt - 50400.0) / per;
  return kSpeedOfLight_mps * f *
         (std::fabs(x) < 1.57 ? 5e-9 + amp * (1.0 + x * x * (-0.5 + x * x / 24.0)) : 5e-9);
}

double klobuchar_bds_b1i_m(const GnssTime& t, const KlobucharParams& ion, const Geodetic& rx,
                           const AzEl& ae) {
  if (rx.height_m < -1e3 || ae.el_rad <= 0.0 || !ion.valid()) return 0.0;
  constexpr double kR_m = 6378e3, kH_m = 375e3;
  const double ratio = kR_m / (kR_m + kH_m) * std::cos(ae.el_rad);
  const double psi = kPi / 2.0 - ae.el_rad - std::asin(ratio);
  const double phi_m = std::asin(std::sin(rx.lat_rad) * std::cos(psi) +
                                 std::cos(rx.lat_rad) * std::sin(psi) * std::cos(ae.az_rad));
  const double lam_m = rx.lon_rad + std::asin(std::sin(psi) * std::sin(ae.az_rad) / std::cos(phi_m));
  double tt = gpst_to_bdt(t).tow_s() + lam_m * 43200.0 / kPi;
  tt -= std::floor(tt / 86400.0) * 86400.0;
  const double p = std::fabs(phi_m / kPi);
  double a2 = ion.alpha[0] + p * (ion.alpha[1] + p * (ion.alpha[2] + p * ion.alpha[3]));
  double a4 = ion.beta[0] + p * (ion.beta[1] + p * (ion.beta[2] + p * ion.beta[3]));
  if (a2 < 0.0) a2 = 0.0;
  if (a4 < 72000.0) a4 = 72000.0;
  if (a4 > 172800.0) a4 = 172800.0;
  const double iz = std::fabs(tt - 50400.0) < a4 / 4.0 ? 5e-9 + a2 * std::cos(2.0 * kPi * (tt - 50400.0) / a4) : 5e-9;
  return kSpeedOfLight_mps * iz / std::sqrt(1.0 - ratio * ratio);
}

}  // namespace skyray
