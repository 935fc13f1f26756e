#include "core/geo/wgs84.hpp"

#include <cmath>

namespace skyray {

Geodetic ecef_to_geodetic(const Eigen::Vector3d& r) {
  const double e2 = kWgs84F * (2.0 - kWgs84F);
  const double r2 = r.x() * r.x() + r.y() * r.y();
  double z = r.z();
  double zk = 0.0;
  double v = kWgs84A_m;
  for (int i = 0; i < 100 && std::fabs(z - zk) >= 1e-4; ++i) {
    zk = z;
    const double sinp = z / std::sqrt(r2 + z * z);
    v = kWgs84A_m / std::sqrt(1.0 - e2 * sinp * sinp);
    z = r.z() + v * e2 * sinp;
  }
  Geodetic g;
  g.lat_rad = r2 > 1e-12 ? std::atan(z / std::sqrt(r2)) : (r.z() > 0.0 ? kPi / 2.0 : -kPi / 2.0);
  g.lon_rad = r2 > 1e-12 ? std::atan2(r.y(), r.x()) : 0.0;
  g.height_m = std::sqrt(r2 + z * z) - v;
  return g;
}

Eigen::Vector3d geodetic_to_ecef(const Geodetic& g) {
  const double e2 = kWgs84F * (2.0 - kWgs84F);
  const double sinp = std::sin(g.lat_rad), cosp = std::cos(g.lat_rad);
  const double sinl = std::sin(g.lon_rad), cosl = std::cos(g.lon_rad);
  const double v = kWgs84A_m / std::sqrt(1.0 - e2 * sinp * sinp);
  return {(v + g.height_m) * cosp * cosl, (v + g.height_m) * cosp * sinl,
          (v * (1.0 - e2) + g.height_m) * sinp};
}

Eigen::Matrix3d ecef_to_enu_rotation(const Geodetic& o) {
  const double sinp = std::sin(o.lat_rad), cosp = std::cos(o.lat_rad);
  const double sinl = std::sin(o.lon_rad), cosl = std::cos(o.lon_rad);
  Eigen::Matrix3d e;
  e << -sinl, cosl, 0.0,                      //
      -sinp * cosl, -sinp * sinl, cosp,       //
      cosp * cosl, cosp * sinl, sinp;
  return e;
}

Eigen::Vector3d ecef_to_enu(const Eigen::Vector3d& ecef_m, const Geodetic& origin) {
  return ecef_to_enu_rotation(origin) * (ecef_m - geodetic_to_ecef(origin));
}

Eigen::Vector3d enu_to_ecef(const Eigen::Vector3d& enu_m, const Geodetic& origin) {
  return geodetic_to_ecef(origin) + ecef_to_enu_rotation(origin).transpose() * enu_m;
}

AzEl line_of_sight_az_el(const Geodetic& origin, const Eigen::Vector3d& los) {
  AzEl ae;
  // RTKLIB satazel: below -1 km of height the receiver is taken at the zenith.
  if (origin.height_m <= -kWgs84A_m) {
    ae.el_rad = kPi / 2.0;
    return ae;
  }
  const Eigen::Vector3d enu = ecef_to_enu_rotation(origin) * los;
  const double horiz2 = enu.x() * enu.x() + enu.y() * enu.y();
  ae.az_rad = horiz2 < 1e-12 ? 0.0 : std::atan2(enu.x(), enu.y());
  if (ae.az_rad < 0.0) ae.az_rad += 2.0 * kPi;
  ae.el_rad = std::asin(std::fmax(-1.0, std::fmin(1.0, enu.z())));
  return ae;
}

Eigen::Vector3d az_el_to_enu_unit(const AzEl& ae) {
  const double ce = std::cos(ae.el_rad);
  return {ce * std::sin(ae.az_rad), ce * std::cos(ae.az_rad), std::sin(ae.el_rad)};
}

}  // namespace skyray
