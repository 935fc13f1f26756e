// Observations of one epoch, as a receiver reports them (RINEX or UBX RAWX).
#pragma once
#include <cstdint>

#include "core/gnss/sat_id.hpp"
#include "core/time/gnss_time.hpp"
#include "skyray/config.hpp"

namespace skyray {

/// Frequency slots per satellite: slot 0 is the single-frequency signal SPP uses
/// (GPS L1, GLO G1, GAL E1, BDS B1I, QZS L1), 1 and 2 the next bands (RTKLIB NFREQ=3).
constexpr int kNumFreqSlots = 3;
/// Build-time capacity: satellites in one epoch (libswiftnav MAX_CHANNELS style),
/// from the named configuration (SKYRAY_CONFIG, generated skyray/config.hpp).
constexpr int kMaxObsPerEpoch = config::kMaxObsPerEpoch;

/// RINEX 3 observation code without the type letter: band digit + attribute ("1C", "2I").
struct SignalCode {
  char band = 0;  ///< '1'..'9', 0 = none
  char attr = 0;  ///< 'C','P','W','I','Q','X',...
  bool empty() const { return band == 0; }
};

struct SignalObs {
  double pr_m = 0.0;      ///< pseudorange [m], 0 = missing
  double cp_cyc = 0.0;    ///< carrier phase [cycles], 0 = missing
  double dop_hz = 0.0;    ///< Doppler [Hz]
  double cn0_dbhz = 0.0;  ///< carrier-to-noise density [dB-Hz], 0 = missing
  SignalCode code;
  std::uint8_t lli = 0;
};

struct SatObs {
  SatId sat;
  SignalObs sig[kNumFreqSlots];
};

struct ObsEpoch {
  GnssTime time;  ///< receiver time of the epoch (GPST)
  int flag = 0;   ///< RINEX epoch flag (0 ok, 1 power failure before)
  int n = 0;
  SatObs sats[kMaxObsPerEpoch];
};

}  // namespace skyray
