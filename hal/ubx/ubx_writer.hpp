// UBX frame writer: wraps a payload in sync, class/id, length and checksum.
// Used by the encoders (round-trip tests, fuzz seeds, receiver configuration).
#pragma once
#include <cstddef>
#include <cstdint>

#include "core/common/result.hpp"

namespace skyray::hal {

/// Write a complete frame into out[0 .. payload_len + 8). Returns the frame
/// size, or kCapacityExceeded if `out_capacity` is too small or the payload
/// does not fit the 16-bit length field.
Result<std::size_t> write_ubx_frame(std::uint8_t msg_class, std::uint8_t msg_id, const std::uint8_t* payload,
                                    std::size_t payload_len, std::uint8_t* out, std::size_t out_capacity);

/// Little-endian byte sink over a caller buffer (the writing twin of ByteReader).
/// A write past the end is dropped and remembered in ok().
class ByteWriter {
 public:
  ByteWriter(std::uint8_t* out, std::size_t capacity) : out_(out), cap_(capacity) {}
  std::size_t size() const { return pos_; }
  bool ok() const { return ok_; }
  void u8(std::uint8_t v) { put(v, 1); }
  void i8(std::int8_t v) { put(static_cast<std::uint8_t>(v), 1); }
  void u16(std::uint16_t v) { put(v, 2); }
  void i16(std::int16_t v) { put(static_cast<std::uint16_t>(v), 2); }
  void u32(std::uint32_t v) { put(v, 4); }
  void i32(std::int32_t v) { put(static_cast<std::uint32_t>(v), 4); }
  void f32(float v);
  void f64(double v);
  void zeros(std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) put(0, 1);
  }

 private:
  void put(std::uint64_t v, std::size_t n);
  std::uint8_t* out_;
  std::size_t cap_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace skyray::hal
