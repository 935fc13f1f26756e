#include "core/gnss/ephemeris_select.hpp"

#include <cmath>

namespace skyray {

double max_ephemeris_age_s(GnssSystem sys) {
  switch (sys) {
    case GnssSystem::kGalileo: return 14400.0;
    case GnssSystem::kBeidou: return 21601.0;
    case GnssSystem::kGlonass: return 1800.0;
    case GnssSystem::kSbas: return 360.0;
    default: return 7201.0;  // GPS, QZSS, NavIC
  }
}

int select_kepler(const NavView& nav, const SatId& sat, const GnssTime& t, bool galileo_fnav) {
  const double tmax = max_ephemeris_age_s(sat.sys);
  double tmin = tmax + 1.0;
  int best = -1;
  for (std::size_t i = 0; i < nav.eph.size(); ++i) {
    const KeplerEphemeris& e = nav.eph[i];
    if (e.sat != sat) continue;
    if (sat.sys == GnssSystem::kGalileo) {
      // Data-source bits: 9 = clock for E5b/E1 (I/NAV), 8 = E5a/E1 (F/NAV).
      if (!galileo_fnav && !(e.code & (1 << 9))) continue;
      if (galileo_fnav && !(e.code & (1 << 8))) continue;
      if (diff_s(e.toe, t) >= 0.0) continue;  // age of data must be positive
    }
    const double dt = std::fabs(diff_s(e.toe, t));
    if (dt > tmax) continue;
    if (dt <= tmin) {
      best = static_cast<int>(i);
      tmin = dt;
    }
  }
  return best;
}

int select_glonass(const NavView& nav, const SatId& sat, const GnssTime& t) {
  const double tmax = max_ephemeris_age_s(GnssSystem::kGlonass);
  double tmin = tmax + 1.0;
  int best = -1;
  for (std::size_t i = 0; i < nav.geph.size(); ++i) {
    const GlonassEphemeris& g = nav.geph[i];
    if (g.sat != sat) continue;
    const double dt = std::fabs(diff_s(g.toe, t));
    if (dt > tmax) continue;
    if (dt <= tmin) {
      best = static_cast<int>(i);
      tmin = dt;
    }
  }
  return best;
}

}  // namespace skyray
