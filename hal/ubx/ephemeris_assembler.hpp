// Collects RXM-SFRBX subframes per satellite until a complete ephemeris set is
// there, then decodes it: GPS/QZSS LNAV subframes 1-3 (+ Klobuchar from
// subframe 4 page 18), BeiDou D1 subframes 1-3 and D2 subframe 1 pages 1-10,
// Galileo I/NAV word types 1-5. Fixed-size state indexed by satellite
// (RAM figure in docs/hal-ubx.md); an ephemeris is reported once per
// upload (a repeat with the same IODE/IODC/toe/toc is not reported again,
// RTKLIB decode_frame_eph rule).
#pragma once
#include <cstdint>

#include "core/common/status.hpp"
#include "core/gnss/ephemeris.hpp"
#include "hal/ubx/bds_dnav.hpp"
#include "hal/ubx/gal_inav.hpp"
#include "hal/ubx/gps_lnav.hpp"
#include "hal/ubx/rxm_sfrbx.hpp"

namespace skyray::hal {

struct AssemblerOutput {
  bool has_ephemeris = false;
  KeplerEphemeris eph;
  bool has_klobuchar = false;  ///< GPS LNAV subframe 4 page 18
  KlobucharParams ion_gps;
  bool has_klobuchar_bds = false;  ///< BDS D1 subframe 1
  KlobucharParams ion_bds;
};

struct AssemblerStats {
  std::uint32_t subframes = 0;       ///< SFRBX messages accepted for a supported signal
  std::uint32_t ignored = 0;         ///< unsupported system/signal (GLONASS strings, CNAV, E5b, ...)
  std::uint32_t bad_frames = 0;      ///< no preamble, bad CRC, wrong sizes, alert pages
  std::uint32_t inconsistent = 0;    ///< sets mixing uploads (IODE/IODnav/SOW mismatch)
  std::uint32_t ephemerides = 0;     ///< new ephemerides reported
};

class EphemerisAssembler {
 public:
  /// `reference_gps_week` resolves the GPS 10-bit week (set it from the
  /// RAWX week when known; 0 means "use the week of this build's era", 2048).
  explicit EphemerisAssembler(int reference_gps_week = 0) { set_reference_week(reference_gps_week); }
  void set_reference_week(int gps_week) { ref_week_ = gps_week > 0 ? gps_week : kDefaultReferenceWeek; }
  int reference_week() const { return ref_week_; }

  /// Add one SFRBX. Returns kOk (out says whether something new is ready) or
  /// the reason the message was not usable; state is never left half-updated.
  Status add(const SfrbxMessage& msg, AssemblerOutput* out);
  void reset();
  const AssemblerStats& stats() const { return stats_; }

  static constexpr int kDefaultReferenceWeek = 2048;  // 2019-04-07, the last GPS week rollover

 private:
  struct Issue {
    std::int32_t iode = -1, iodc = -1;
    double toes = -1.0;
    std::int64_t toc_s = -1;
  };
  struct LnavState {
    LnavSubframe sf[3];
    std::uint8_t have = 0;
    Issue last;
  };
  struct BdsD1State {
    BdsSubframe sf[3];
    std::uint8_t have = 0;
    Issue last;
  };
  struct BdsD2State {
    BdsSubframe page[kBdsD2Pages];
    std::uint16_t have = 0;
    Issue last;
  };
  struct InavState {
    InavWord word[5];
    std::uint8_t have = 0;
    Issue last;
  };
  static constexpr int kGeoSlots = 10;  // BDS PRN 1-5 and 59-63

  Status add_lnav(const SfrbxMessage& msg, SatId sat, LnavState* st, AssemblerOutput* out);
  Status add_bds(const SfrbxMessage& msg, SatId sat, AssemblerOutput* out);
  Status add_inav(const SfrbxMessage& msg, SatId sat, AssemblerOutput* out);
  Status report(const KeplerEphemeris& eph, Issue* last, AssemblerOutput* out);

  int ref_week_ = kDefaultReferenceWeek;
  LnavState gps_[kMaxSatGps];
  LnavState qzs_[kMaxSatQzs];
  BdsD1State bds_d1_[kMaxSatBds];
  BdsD2State bds_d2_[kGeoSlots];
  InavState gal_[kMaxSatGal];
  AssemblerStats stats_;
};

}  // namespace skyray::hal
