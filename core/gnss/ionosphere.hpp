// Broadcast ionosphere models: GPS Klobuchar (IS-GPS-200 20.3.3.5.2.5, as
// RTKLIB ionmodel) and the BeiDou variant (BDS-SIS-ICD-B1I 5.2.4.7).
#pragma once
#include "core/geo/wgs84.hpp"
#include "core/gnss/ephemeris.hpp"

namespace skyray {

/// GPS Klobuchar L1 delay [m]; defaults (2004-01-01) if params are all zero.
/// 0 below -1 km height or at el <= 0.
double klobuchar_gps_l1_m(const GnssTime& t, const KlobucharParams& ion, const Geodetic& rx, const AzEl& ae);
/// BeiDou Klobuchar B1I delay [m] with the BDS coefficients; t in GPST.
double klobuchar_bds_b1i_m(const GnssTime& t, const KlobucharParams& ion, const Geodetic& rx, const AzEl& ae);

}  // namespace skyray
