// Which broadcast ephemeris to use at a given time (RTKLIB seleph/selgeph rules).
#pragma once
#include "core/gnss/ephemeris.hpp"

namespace skyray {

/// Largest |toe - t| accepted [s] per system (RTKLIB MAXDTOE*, plus its 1 s slack).
double max_ephemeris_age_s(GnssSystem sys);
/// Index into nav.eph of the ephemeris with toe nearest to t (ties: the later
/// entry), or -1. Galileo: I/NAV records unless fnav, and never a toe after t.
int select_kepler(const NavView& nav, const SatId& sat, const GnssTime& t, bool galileo_fnav);
/// Index into nav.geph of the GLONASS ephemeris with toe nearest to t within 1800 s, or -1.
int select_glonass(const NavView& nav, const SatId& sat, const GnssTime& t);

}  // namespace skyray
