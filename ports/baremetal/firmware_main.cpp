// skyray ECU firmware (bare metal, no OS): feeds a byte stream into the HAL
// decoders and the positioning engine, prints positions through semihosting.
#include <cstdio>

#include "core/geo/wgs84.hpp"

int main(int argc, char** argv) {
  std::printf("skyray firmware: argc=%d input=%s\n", argc, argc > 1 ? argv[1] : "(none)");
  const skyray::Geodetic g = skyray::ecef_to_geodetic(Eigen::Vector3d(-3976219.5082, 3382372.5671, 3652512.9849));
  std::printf("geonet 0759: lat %.9f lon %.9f h %.4f\n", g.lat_rad * skyray::kRadToDeg, g.lon_rad * skyray::kRadToDeg,
              g.height_m);
  return 0;
}
