// Dilution of precision from azimuth/elevation (RTKLIB dops: one clock column).
#pragma once
#include "core/geo/wgs84.hpp"

namespace skyray {

struct Dops {
  double gdop = 0.0, pdop = 0.0, hdop = 0.0, vdop = 0.0;  ///< all 0 when fewer than 4 satellites
};

/// Satellites below elmin_rad (or at el <= 0) are left out.
Dops compute_dops(const AzEl* azel, int n, double elmin_rad);

}  // namespace skyray
