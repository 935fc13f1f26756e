// Satellite position, velocity and clock at signal transmission time
// (RTKLIB satposs): t_tx = t_rx - P/c - dts(t_tx), no further light-time
// iteration; Earth rotation during the flight is the Sagnac term of the range.
#pragma once
#include <Eigen/Core>

#include "core/gnss/ephemeris.hpp"

namespace skyray {

struct SatelliteState {
  Eigen::Vector3d pos_ecef_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d vel_ecef_mps = Eigen::Vector3d::Zero();
  double clock_s = 0.0;        ///< satellite clock bias incl. relativity [s]
  double clock_drift_sps = 0.0;
  double variance_m2 = 0.0;    ///< ephemeris (URA/SISA) variance
  int svh = -1;                ///< health; -1 = no ephemeris
  bool ok = false;
};

/// pr_m: any pseudorange of the satellite in this epoch (to get the flight time).
/// rx_time: the epoch time, also used to select the ephemeris.
SatelliteState compute_satellite_state(const GnssTime& rx_time, double pr_m, const SatId& sat,
                                       const NavView& nav, bool galileo_fnav);

/// Geometric range with the Sagnac correction, and the unit vector receiver->satellite.
/// Returns a negative value when the satellite position is not plausible (|rs| < Earth radius).
double geometric_range_m(const Eigen::Vector3d& sat_ecef_m, const Eigen::Vector3d& rx_ecef_m,
                         Eigen::Vector3d* los_unit);

}  // namespace skyray
