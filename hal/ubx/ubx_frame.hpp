// One UBX frame as the framer hands it out, and the UBX Fletcher checksum.
// u-blox frame (u-blox 8 / F9 interface description, "UBX protocol"):
//   0xB5 0x62 | class U1 | id U1 | length U2 LE | payload | CK_A CK_B
// The checksum is the 8-bit Fletcher sum over class, id, length and payload
// (not the sync bytes), docs/protocols.md section 1.1.
#pragma once
#include <cstddef>
#include <cstdint>

namespace skyray::hal {

constexpr std::uint8_t kUbxSync1 = 0xB5;
constexpr std::uint8_t kUbxSync2 = 0x62;
/// Sync (2) + class/id (2) + length (2) + checksum (2).
constexpr std::size_t kUbxOverheadBytes = 8;

/// Message class/id pairs decoded by hal/ubx.
namespace ubx_msg {
constexpr std::uint8_t kClassNav = 0x01, kClassRxm = 0x02;
constexpr std::uint8_t kIdNavPvt = 0x07;
constexpr std::uint8_t kIdRxmSfrbx = 0x13, kIdRxmRawx = 0x15;
}  // namespace ubx_msg

/// A checked frame. `payload` points into the framer's buffer and is valid
/// only during the callback that receives it.
struct UbxFrame {
  std::uint8_t msg_class = 0;
  std::uint8_t msg_id = 0;
  std::uint16_t length = 0;  ///< payload bytes
  const std::uint8_t* payload = nullptr;
};

struct UbxChecksum {
  std::uint8_t ck_a = 0;
  std::uint8_t ck_b = 0;
};

/// Fletcher-8 over `n` bytes (class .. end of payload).
inline UbxChecksum ubx_checksum(const std::uint8_t* bytes, std::size_t n) {
  unsigned a = 0, b = 0;
  for (std::size_t i = 0; i < n; ++i) {
    a += bytes[i];
    b += a;
  }
  return UbxChecksum{static_cast<std::uint8_t>(a & 0xFFu), static_cast<std::uint8_t>(b & 0xFFu)};
}

}  // namespace skyray::hal
