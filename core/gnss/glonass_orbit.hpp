// GLONASS satellite position by RK4 integration of the broadcast state vector
// (GLONASS ICD 5.1 A.3.1.2 with RTKLIB's correction), 60 s steps.
#pragma once
#include "core/gnss/ephemeris.hpp"
#include "core/gnss/kepler_orbit.hpp"

namespace skyray {

constexpr double kGlonassEphemerisVariance_m2 = 25.0;  // 5 m (RTKLIB ERREPH_GLO)

OrbitClock glonass_position(const GnssTime& t, const GlonassEphemeris& geph);
/// -tau_n + gamma_n (t - toe), two fixed-point passes.
double glonass_clock(const GnssTime& t, const GlonassEphemeris& geph);

}  // namespace skyray
