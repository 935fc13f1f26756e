// Velodyne position / telemetry packet (512-byte UDP payload on port 8308).
// Offsets from valgur/velodyne_decoder telemetry_packet.cpp (protocols.md 2.4):
// us since top of hour U4 LE at 0xC6, PPS status at 0xCA, NMEA sentence at
// 0xCE (up to 128 bytes, NUL-terminated).
#pragma once
#include <cstddef>
#include <cstdint>

#include "core/common/status.hpp"
#include "hal/velodyne/velodyne_types.hpp"

namespace skyray::hal {

inline constexpr std::size_t kVelodyneNmeaMaxBytes = 128;

struct VelodynePositionPacket {
  std::uint32_t timestamp_us_of_hour = 0;
  VelodynePpsStatus pps = VelodynePpsStatus::kInvalid;
  std::uint8_t nmea_length = 0;             ///< bytes before the NUL (0 = no sentence)
  bool nmea_checksum_ok = false;            ///< "*hh" present and equal to the XOR of the body
  char nmea[kVelodyneNmeaMaxBytes + 1] = {};  ///< always NUL-terminated
};

/// kMalformed if the payload is not 512 bytes. A missing or bad NMEA
/// checksum is reported in the struct, not as an error (the sentence is
/// often empty when no GPS is attached).
Status decode_velodyne_position_packet(const std::uint8_t* payload, std::size_t size, VelodynePositionPacket& out);

}  // namespace skyray::hal
