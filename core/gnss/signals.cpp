#include "core/gnss/signals.hpp"

#include "core/gnss/constants.hpp"

namespace skyray {
namespace {

// Code priority strings per band, highest first (RTKLIB b34 rtkcmn.c codepris).
const char* priority_string(GnssSystem sys, char band) {
  switch (sys) {
    case GnssSystem::kGps:
      return band == '1' ? "CPYWMNSL" : band == '2' ? "PYWCMNDLSX" : band == '5' ? "IQX" : "";
    case GnssSystem::kGlonass:
      return band == '1' ? "CP" : band == '2' ? "PC" : band == '3' ? "IQX" : "";
    case GnssSystem::kGalileo:
      return band == '1' ? "CABXZ" : (band == '5' || band == '7' || band == '8') ? "IQX" : band == '6' ? "ABCXZ" : "";
    case GnssSystem::kQzss:
      return band == '1' ? "CLSXZ" : band == '2' ? "LSX" : band == '5' ? "IQXDPZ" : band == '6' ? "LSXEZ" : "";
    case GnssSystem::kBeidou:
      return (band == '2' || band == '7' || band == '6') ? "IQX" : (band == '1' || band == '5') ? "DPX" : "";
    case GnssSystem::kSbas:
      return band == '1' ? "C" : band == '5' ? "IQX" : "";
    case GnssSystem::kNavic:
      return (band == '5' || band == '9') ? "ABCX" : "";
    case GnssSystem::kNone:
      break;
  }
  return "";
}

}  // namespace

int frequency_slot(GnssSystem sys, char band) {
  switch (sys) {
    case GnssSystem::kGps:
    case GnssSystem::kQzss:
      return band == '1' ? 0 : band == '2' ? 1 : band == '5' ? 2 : -1;
    case GnssSystem::kGlonass:
      return band == '1' ? 0 : band == '2' ? 1 : band == '3' ? 2 : -1;
    case GnssSystem::kGalileo:
      return band == '1' ? 0 : band == '7' ? 1 : band == '5' ? 2 : -1;
    case GnssSystem::kBeidou:
      return band == '2' ? 0 : band == '7' ? 1 : band == '5' ? 2 : -1;
    case GnssSystem::kSbas:
      return band == '1' ? 0 : band == '5' ? 2 : -1;
    case GnssSystem::kNavic:
      return band == '5' ? 0 : band == '9' ? 1 : -1;
    case GnssSystem::kNone:
      break;
  }
  return -1;
}

int code_priority(GnssSystem sys, SignalCode code) {
  const char* p = priority_string(sys, code.band);
  for (int i = 0; p[i] != '\0'; ++i) {
    if (p[i] == code.attr) return 16 - i;
  }
  return 0;
}

double signal_frequency_hz(GnssSystem sys, SignalCode code, int fcn) {
  const char b = code.band;
  switch (sys) {
    case GnssSystem::kGps:
    case GnssSystem::kQzss:
    case GnssSystem::kSbas:
      return b == '1' ? kFreqL1_hz : b == '2' ? kFreqL2_hz : b == '5' ? kFreqL5_hz : b == '6' ? kFreqE6_hz : 0.0;
    case GnssSystem::kGlonass:
      if (fcn < -7 || fcn > 6) return 0.0;
      return b == '1' ? kFreqG1_hz + kFreqG1Step_hz * fcn
             : b == '2' ? kFreqG2_hz + kFreqG2Step_hz * fcn
             : b == '3' ? kFreqG3_hz : 0.0;
    case GnssSystem::kGalileo:
      return b == '1' ? kFreqL1_hz : b == '5' ? kFreqL5_hz : b == '7' ? kFreqE5b_hz : b == '8' ? kFreqE5ab_hz
             : b == '6' ? kFreqE6_hz : 0.0;
    case GnssSystem::kBeidou:
      return b == '2' ? kFreqB1I_hz : b == '1' ? kFreqL1_hz : b == '7' ? kFreqE5b_hz : b == '5' ? kFreqL5_hz
             : b == '6' ? kFreqB3_hz : b == '8' ? kFreqE5ab_hz : 0.0;
    case GnssSystem::kNavic:
      return b == '5' ? kFreqL5_hz : b == '9' ? kFreqS_hz : 0.0;
    case GnssSystem::kNone:
      break;
  }
  return 0.0;
}

double signal_frequency_hz(const SatId& sat, SignalCode code, const NavView& nav) {
  if (sat.sys != GnssSystem::kGlonass) return signal_frequency_hz(sat.sys, code, 0);
  for (const GlonassEphemeris& g : nav.geph) {
    if (g.sat == sat) return signal_frequency_hz(sat.sys, code, g.frq);
  }
  return 0.0;
}

}  // namespace skyray
