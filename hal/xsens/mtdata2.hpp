// Decoder of an Xsens MTData2 payload (MID 0x36; docs/protocols.md 3.2,
// xsens-official xsdataidentifier.h, ethzasl mtdevice.py parse_MTData2):
// a run of `XDI U2 | size U1 | size bytes` items, all big-endian. The two low
// bits of a float item's XDI select the precision (float32, fp12.20,
// fp16.32, float64), bits 2-3 the coordinate frame. Unknown XDIs are skipped
// by size. Output: one plain struct with presence flags, SI units.
#pragma once
#include <cstddef>
#include <cstdint>

#include "core/common/status.hpp"

namespace skyray::hal {

enum class XsensPrecision : std::uint8_t { kFloat32 = 0, kFp1220 = 1, kFp1632 = 2, kFloat64 = 3 };
enum class XsensCoordinates : std::uint8_t { kEnu = 0, kNed = 1, kNwu = 2, kReserved = 3 };

/// Presence bits of MtData2::present.
enum XsensField : std::uint32_t {
  kXsPacketCounter = 1u << 0,
  kXsSampleTimeFine = 1u << 1,
  kXsSampleTimeCoarse = 1u << 2,
  kXsQuaternion = 1u << 3,
  kXsRotationMatrix = 1u << 4,
  kXsEulerAngles = 1u << 5,
  kXsAcceleration = 1u << 6,
  kXsFreeAcceleration = 1u << 7,
  kXsRateOfTurn = 1u << 8,
  kXsDeltaQ = 1u << 9,
  kXsDeltaV = 1u << 10,
  kXsMagneticField = 1u << 11,
  kXsStatusWord = 1u << 12,
  kXsStatusByte = 1u << 13,
  kXsBaroPressure = 1u << 14,
  kXsTemperature = 1u << 15,
  kXsUtcTime = 1u << 16,
};

/// UtcTime item (XDI 0x1010): the device's UTC clock, as its GNSS receiver or
/// an external sync gave it. flags: 0x01 time of week valid, 0x02 week number
/// valid, 0x04 UTC valid (leap seconds known) - the u-blox NAV-TIMEUTC bits
/// an MTi passes on.
struct XsensUtcTime {
  std::uint32_t nanosecond = 0;  ///< within the second, < 1e9
  std::uint16_t year = 0;
  std::uint8_t month = 0, day = 0, hour = 0, minute = 0, second = 0;
  std::uint8_t flags = 0;
};
inline constexpr std::uint8_t kXsensUtcValid = 0x04;

struct MtData2 {
  std::uint32_t present = 0;          ///< XsensField bits
  std::uint16_t packet_counter = 0;   ///< wraps at 65536
  std::uint32_t sample_time_fine = 0; ///< 10 kHz ticks (100 us)
  std::uint32_t sample_time_coarse_s = 0;
  double quaternion[4] = {};          ///< q0 (scalar) q1 q2 q3, sensor to frame
  double rotation_matrix[9] = {};     ///< in transmit order
  double euler_rad[3] = {};           ///< roll, pitch, yaw; the device sends degrees
  double acceleration_mps2[3] = {};
  double free_acceleration_mps2[3] = {};
  double rate_of_turn_radps[3] = {};
  double delta_q[4] = {};             ///< orientation increment over one sample (scalar first)
  double delta_v_mps[3] = {};
  double magnetic_field_au[3] = {};   ///< arbitrary units (normalised to the calibration field)
  double temperature_degc = 0.0;
  std::uint32_t baro_pressure_pa = 0;
  std::uint32_t status_word = 0;
  std::uint8_t status_byte = 0;
  XsensUtcTime utc;                   ///< kXsUtcTime
  XsensCoordinates orientation_frame = XsensCoordinates::kEnu;  ///< of the last orientation item
  std::uint16_t unknown_items = 0;    ///< skipped by size
};

/// kMalformed if an item runs past the payload or a known item has a size
/// that does not match its element count x element size; fields decoded
/// before the error stay set (their bits in `present`).
Status decode_mtdata2(const std::uint8_t* payload, std::size_t size, MtData2& out);

/// 64-bit sample time in 100 us ticks, combined as xsens-official
/// XsDataPacket_sampleTime64 does: coarse x 10000 + fine mod 10000 when both
/// are present, the fine counter alone otherwise.
constexpr std::uint64_t xsens_sample_time_ticks(const MtData2& m) {
  if ((m.present & kXsSampleTimeCoarse) == 0) return m.sample_time_fine;
  return static_cast<std::uint64_t>(m.sample_time_coarse_s) * 10000u + (m.sample_time_fine % 10000u);
}

}  // namespace skyray::hal
