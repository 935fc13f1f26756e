// WGS84 geodesy: ECEF <-> geodetic <-> local ENU, azimuth/elevation.
// Used for every constellation (datum differences of PZ-90/CGCS2000/GTRF are
// below a metre and ignored, as RTKLIB does; docs/algorithms.md section 0).
#pragma once
#include <Eigen/Core>

namespace skyray {

constexpr double kWgs84A_m = 6378137.0;
constexpr double kWgs84F = 1.0 / 298.257223563;
constexpr double kPi = 3.1415926535897932;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kRadToDeg = 180.0 / kPi;

struct Geodetic {
  double lat_rad = 0.0;
  double lon_rad = 0.0;
  double height_m = 0.0;  ///< ellipsoidal
};

struct AzEl {
  double az_rad = 0.0;  ///< [0, 2 pi), clockwise from north
  double el_rad = 0.0;  ///< [-pi/2, pi/2]
};

/// ECEF -> geodetic, iterating the latitude until |dz| < 1e-4 m (RTKLIB ecef2pos).
Geodetic ecef_to_geodetic(const Eigen::Vector3d& ecef_m);
Eigen::Vector3d geodetic_to_ecef(const Geodetic& g);
/// Rows E, N, U: enu = R * ecef_vector.
Eigen::Matrix3d ecef_to_enu_rotation(const Geodetic& origin);
Eigen::Vector3d ecef_to_enu(const Eigen::Vector3d& ecef_m, const Geodetic& origin);
Eigen::Vector3d enu_to_ecef(const Eigen::Vector3d& enu_m, const Geodetic& origin);
/// Azimuth/elevation of a unit line-of-sight vector (ECEF) seen from origin.
AzEl line_of_sight_az_el(const Geodetic& origin, const Eigen::Vector3d& los_unit_ecef);
/// ENU unit vector toward (az, el).
Eigen::Vector3d az_el_to_enu_unit(const AzEl& ae);

}  // namespace skyray
