// Signal bookkeeping: which frequency slot an observation code goes to, which
// code wins when several share a band, and the carrier frequency of a code.
#pragma once
#include "core/gnss/ephemeris.hpp"
#include "core/gnss/observation.hpp"

namespace skyray {

/// Frequency slot [0, kNumFreqSlots) of a band for a system, -1 if not kept.
/// GPS/QZS L1,L2,L5; GLO G1,G2,G3; GAL E1,E5b,E5a; BDS B1I,B2I/B2b,B2a.
int frequency_slot(GnssSystem sys, char band);
/// Priority of a code within its band (higher wins, 0 = unknown), RTKLIB order.
int code_priority(GnssSystem sys, SignalCode code);
/// Carrier frequency [Hz] of a code; GLONASS needs the channel number. 0 if unknown.
double signal_frequency_hz(GnssSystem sys, SignalCode code, int glonass_fcn);
/// Carrier frequency of a code for a satellite, looking up the GLONASS channel
/// in the navigation data (first ephemeris of that satellite, as RTKLIB). 0 if unknown.
double signal_frequency_hz(const SatId& sat, SignalCode code, const NavView& nav);

}  // namespace skyray
