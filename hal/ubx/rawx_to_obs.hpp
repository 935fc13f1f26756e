// RXM-RAWX -> skyray::ObsEpoch, with the validity and loss-of-lock rules of
// RTKLIB's UBX decoder (src/rcv/ublox.c decode_rxmrawx, docs/protocols.md 1.2),
// so the result equals what RTKLIB convbin writes to RINEX:
//  * pseudorange kept only if trkStat.prValid;
//  * phase kept only if trkStat.cpValid, cpMes != -0.5 and cpStdev <= 5;
//  * BeiDou GEO phase (PRN <= 5 or >= 59) shifted by +0.5 cycle;
//  * LLI bit 0 (slip) if locktime is 0, went down, or subHalfCyc flipped
//    (and on recStat.clkReset, which RTKLIB ignores); LLI bit 1 if the
//    half-cycle ambiguity is not resolved (trkStat.halfCyc clear).
// One SatObs per satellite; each signal goes to core frequency_slot(); when two
// signals share a slot the higher core code_priority() wins (RTKLIB order).
#pragma once
#include <cstdint>

#include "core/common/status.hpp"
#include "core/gnss/observation.hpp"
#include "hal/ubx/rxm_rawx.hpp"

namespace skyray::hal {

/// Phase standard-deviation index above which RTKLIB discards the phase (CPSTD_VALID).
constexpr std::uint8_t kRawxCpStdevValidMax = 5;

struct RawxConvertStats {
  std::uint32_t unknown_satellite = 0;  ///< gnssId/svId with no SatId (IMES, GLO slot 255, ...)
  std::uint32_t unknown_signal = 0;     ///< sigId without a code or a frequency slot
  std::uint32_t dropped_capacity = 0;   ///< satellites beyond kMaxObsPerEpoch
};

class RawxObsConverter {
 public:
  RawxObsConverter() { reset(); }
  /// Fill `out` from `msg`. kInvalidArgument if week == 0 (receiver has no
  /// time yet; RTKLIB drops such epochs too), kCapacityExceeded if satellites
  /// were dropped (the rest is still filled).
  Status convert(const RawxMessage& msg, ObsEpoch* out);
  void reset();
  const RawxConvertStats& stats() const { return stats_; }
  /// GLONASS frequency channel k (-7..6) of a slot (1..27) as last seen in
  /// RAWX freqId (freqId - 7), or kUnknownGlonassFcn. core signal_frequency_hz()
  /// needs it when no GLONASS ephemeris is there (RTKLIB keeps nav.glo_fcn the same way).
  int glonass_fcn(int slot) const;
  static constexpr int kUnknownGlonassFcn = -128;

 private:
  struct LockState {
    std::uint16_t locktime_ms = 0;
    std::uint8_t sub_half_cyc = 0;
  };
  LockState lock_[kMaxSatellites][kNumFreqSlots];
  std::int8_t glo_fcn_[kMaxSatGlo];
  RawxConvertStats stats_;
};

}  // namespace skyray::hal
