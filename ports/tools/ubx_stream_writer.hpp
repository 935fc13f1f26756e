// Host-side builder of a recorded u-blox stream: RXM-SFRBX subframes for
// broadcast ephemerides and Klobuchar coefficients, RXM-RAWX per epoch.
// Uses the hal/ubx encoders, so the bytes are exactly what hal/ubx decodes.
#pragma once
#include <cstdint>
#include <vector>

#include "core/gnss/ephemeris.hpp"
#include "core/gnss/observation.hpp"
#include "core/gnss/sat_id.hpp"
#include "core/common/status.hpp"

namespace skyray::tools {

class UbxStreamWriter {
 public:
  /// SFRBX frames for one ephemeris: GPS/QZSS LNAV SF1-3, BDS D1 SF1-3 or D2
  /// SF1 pages 1-10, Galileo I/NAV word types 1-5 (E1-B). kUnsupported otherwise.
  Status add_ephemeris(const KeplerEphemeris& eph);
  /// GPS LNAV subframe 4 page 18, from satellite `prn`, HOW time `how_tow_s`.
  void add_gps_klobuchar(const KlobucharParams& ion, int prn, double how_tow_s);
  /// RXM-RAWX (version 1) of an epoch; `leap_s` < 0 means unknown.
  /// Returns the number of measurement blocks written.
  int add_rawx(const ObsEpoch& epoch, int leap_s);

  const std::vector<std::uint8_t>& bytes() const { return out_; }
  int frames() const { return frames_; }

 private:
  void sfrbx(std::uint8_t gnss_id, std::uint8_t sv_id, std::uint8_t sig_id, const std::uint32_t* words, int n);
  void frame(std::uint8_t cls, std::uint8_t id, const std::uint8_t* payload, std::size_t len);

  std::vector<std::uint8_t> out_;
  int frames_ = 0;
  // RAWX locktime per satellite index and frequency slot: grows with time, restarts on a slip.
  struct Lock {
    double since_s = -1.0;
  };
  std::vector<Lock> lock_ = std::vector<Lock>(static_cast<std::size_t>(kMaxSatellites * kNumFreqSlots));
};

}  // namespace skyray::tools
