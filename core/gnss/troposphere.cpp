#include "core/gnss/troposphere.hpp"

#include <cmath>

namespace skyray {

double saastamoinen_delay_m(const Geodetic& rx, const AzEl& ae, double humi) {
  if (rx.height_m < -100.0 || rx.height_m > 1e4 || ae.el_rad <= 0.0) return 0.0;
  const double h = rx.height_m < 0.0 ? 0.0 : rx.height_m;
  const double pres_hpa = 1013.25 * std::pow(1.0 - 2.2557e-5 * h, 5.2568);
  const double temp_k = 15.0 - 6.5e-3 * h + 273.16;
  const double e_hpa = 6.108 * humi * std::exp((17.15 * temp_k - 4684.0) / (temp_k - 38.45));
  const double z = kPi / 2.0 - ae.el_rad;
  const double dry = 0.0022768 * pres_hpa / (1.0 - 0.00266 * std::cos(2.0 * rx.lat_rad) - 0.00028 * h / 1e3) / std::cos(z);
  const double wet = 0.002277 * (1255.0 / temp_k + 0.05) * e_hpa / std::cos(z);
  return dry + wet;
}

}  // namespace skyray
