#include "hal/velodyne/position_packet.hpp"

#include "hal/common/byte_reader.hpp"

namespace skyray::hal {
namespace {

constexpr std::size_t kTimestampOffset = 0xC6;
constexpr std::size_t kPpsOffset = 0xCA;
constexpr std::size_t kNmeaOffset = 0xCE;

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

// NMEA 0183: XOR of every character between '$' and '*'.
bool nmea_checksum_ok(const char* s, std::size_t n) {
  if (n < 4 || s[0] != '$') return false;
  std::uint8_t x = 0;
  std::size_t i = 1;
  for (; i < n && s[i] != '*'; ++i) x = static_cast<std::uint8_t>(x ^ static_cast<std::uint8_t>(s[i]));
  if (i + 2 >= n) return false;  // need '*' and two hex digits
  const int hi = hex_value(s[i + 1]);
  const int lo = hex_value(s[i + 2]);
  return hi >= 0 && lo >= 0 && static_cast<std::uint8_t>(hi * 16 + lo) == x;
}

}  // namespace

Status decode_velodyne_position_packet(const std::uint8_t* payload, std::size_t size, VelodynePositionPacket& out) {
  out = VelodynePositionPacket{};
  if (payload == nullptr || size != kVelodynePositionPacketBytes) return Status::kMalformed;
  ByteReader r(payload, size, Endian::kLittle);
  r.seek(kTimestampOffset);
  out.timestamp_us_of_hour = r.u32();
  r.seek(kPpsOffset);
  const std::uint8_t pps = r.u8();
  out.pps = pps <= 3 ? static_cast<VelodynePpsStatus>(pps) : VelodynePpsStatus::kInvalid;
  r.seek(kNmeaOffset);
  std::size_t n = 0;
  while (n < kVelodyneNmeaMaxBytes && r.can_read(1)) {
    const std::uint8_t c = r.u8();
    if (c == 0) break;
    out.nmea[n++] = static_cast<char>(c);
  }
  // Strip the CR LF terminator if the sensor included it.
  while (n > 0 && (out.nmea[n - 1] == '\r' || out.nmea[n - 1] == '\n')) --n;
  out.nmea[n] = '\0';
  out.nmea_length = static_cast<std::uint8_t>(n);
  out.nmea_checksum_ok = nmea_checksum_ok(out.nmea, n);
  return r.ok() ? Status::kOk : Status::kMalformed;
}

}  // namespace skyray::hal
