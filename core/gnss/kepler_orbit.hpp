// Satellite position and clock from Keplerian broadcast elements
// (GPS IS-GPS-200 20.3.3.4.3, Galileo OS-SIS-ICD 5.1.1, BDS-SIS-ICD 5.2.4.12
// including the GEO rotation), as RTKLIB eph2pos/eph2clk compute them.
#pragma once
#include <Eigen/Core>

#include "core/gnss/ephemeris.hpp"

namespace skyray {

struct OrbitClock {
  Eigen::Vector3d pos_ecef_m = Eigen::Vector3d::Zero();
  double clock_s = 0.0;     ///< satellite clock bias incl. relativistic term [s]
  double variance_m2 = 0.0; ///< URA/SISA variance of position+clock
  bool ok = false;
};

/// Position and clock at GPST time t. Fails (ok=false) on a non-positive
/// semi-major axis or when Kepler's equation does not converge in 30 steps.
OrbitClock kepler_position(const GnssTime& t, const KeplerEphemeris& eph);
/// Polynomial clock only (no relativistic term), two fixed-point passes on t - dts.
double kepler_clock(const GnssTime& t, const KeplerEphemeris& eph);
/// URA (GPS/BDS/QZS) or SISA (Galileo) index -> variance [m^2].
double ura_variance_m2(GnssSystem sys, int index);
/// URA value [m] -> index (smallest index whose nominal value >= ura_m).
int ura_index(double ura_m);
/// Galileo SISA value [m] -> index.
int sisa_index(double sisa_m);

}  // namespace skyray
