// Saastamoinen troposphere with the standard atmosphere, as RTKLIB tropmodel
// (relative humidity 0.7, no geoid: ellipsoidal height floored at 0).
#pragma once
#include "core/geo/wgs84.hpp"

namespace skyray {

constexpr double kStandardRelativeHumidity = 0.7;

/// Slant delay [m]; 0 outside -100 m..10 km height or at el <= 0.
double saastamoinen_delay_m(const Geodetic& rx, const AzEl& ae, double humidity = kStandardRelativeHumidity);

}  // namespace skyray
