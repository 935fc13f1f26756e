// UBX-RXM-RAWX (0x02 0x15): multi-GNSS raw measurements, every field as sent.
// Layout: docs/protocols.md 1.2 (u-blox F9/M8 interface description, RXM-RAWX).
#pragma once
#include <cstddef>
#include <cstdint>

#include "core/common/result.hpp"
#include "core/common/status.hpp"

namespace skyray::hal {

/// numMeas is a U1, so 255 blocks is the protocol maximum (payload 8 176 bytes).
constexpr int kMaxRawxMeas = 255;
constexpr std::size_t kRawxHeaderBytes = 16;
constexpr std::size_t kRawxMeasBytes = 32;

/// trkStat bits (RXM-RAWX repeated block, offset 30).
namespace rawx_trk {
constexpr std::uint8_t kPrValid = 0x01, kCpValid = 0x02, kHalfCyc = 0x04, kSubHalfCyc = 0x08;
}
/// recStat bits (header offset 12).
namespace rawx_rec {
constexpr std::uint8_t kLeapSec = 0x01, kClkReset = 0x02;
}

struct RawxMeas {
  double pr_m = 0.0;        ///< prMes, pseudorange [m]
  double cp_cyc = 0.0;      ///< cpMes, carrier phase [cycles]
  float dop_hz = 0.0f;      ///< doMes, Doppler [Hz]
  std::uint8_t gnss_id = 0;  ///< 0 GPS, 1 SBAS, 2 GAL, 3 BDS, 4 IMES, 5 QZSS, 6 GLO, 7 NavIC
  std::uint8_t sv_id = 0;
  std::uint8_t sig_id = 0;   ///< meaningful only for version >= 1
  std::uint8_t freq_id = 0;  ///< GLONASS frequency slot + 7
  std::uint16_t locktime_ms = 0;  ///< saturates at 64 500 ms
  std::uint8_t cno_dbhz = 0;
  std::uint8_t pr_stdev = 0;  ///< bits 0-3 n: sigma = 0.01 * 2^n m
  std::uint8_t cp_stdev = 0;  ///< bits 0-3 n: sigma = 0.004 * n cycles, 15 = invalid
  std::uint8_t do_stdev = 0;  ///< bits 0-3 n: sigma = 0.002 * 2^n Hz
  std::uint8_t trk_stat = 0;  ///< rawx_trk bits

  double pr_stdev_m() const { return 0.01 * static_cast<double>(1u << (pr_stdev & 0x0Fu)); }
  double cp_stdev_cyc() const { return 0.004 * static_cast<double>(cp_stdev & 0x0Fu); }
  double do_stdev_hz() const { return 0.002 * static_cast<double>(1u << (do_stdev & 0x0Fu)); }
};

struct RawxMessage {
  double rcv_tow_s = 0.0;   ///< receiver time of week [s], not rounded to the epoch
  std::uint16_t week = 0;   ///< GPS week (0 = receiver has no time yet)
  std::int8_t leap_s = 0;   ///< GPS - UTC [s], valid if rec_stat & kLeapSec
  std::uint8_t num_meas = 0;
  std::uint8_t rec_stat = 0;
  std::uint8_t version = 0;  ///< 0 on M8 (no sigId), >= 1 on F9
  RawxMeas meas[kMaxRawxMeas];
};

/// Decode a RAWX payload. kMalformed if the length is shorter than the header
/// or than 16 + 32 * numMeas (extra trailing bytes are tolerated, as RTKLIB does).
Status decode_rxm_rawx(const std::uint8_t* payload, std::size_t length, RawxMessage* out);

/// Encode `msg` (num_meas blocks) as a RAWX payload. Returns bytes written.
Result<std::size_t> encode_rxm_rawx(const RawxMessage& msg, std::uint8_t* out, std::size_t capacity);

}  // namespace skyray::hal
