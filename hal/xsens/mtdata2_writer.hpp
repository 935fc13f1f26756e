// Encoder twin of mtdata2.hpp / xbus_framer.hpp: builds MTData2 payloads item
// by item (big-endian, `XDI U2 | size U1 | data`) and wraps them in an Xbus
// frame with its checksum. Used by the simulator to write an Xsens stream
// (ahrs/mt.bin) and by tests for round trips. No heap: the caller owns the
// buffers; a write past the end is dropped and remembered in ok().
#pragma once
#include <cstddef>
#include <cstdint>

#include "core/common/result.hpp"
#include "hal/xsens/mtdata2.hpp"

namespace skyray::hal {

class MtData2Writer {
 public:
  MtData2Writer(std::uint8_t* out, std::size_t capacity) : out_(out), cap_(capacity) {}

  void packet_counter(std::uint16_t counter);
  void sample_time_fine(std::uint32_t ticks_10khz);
  void utc_time(const XsensUtcTime& utc);
  /// Scalar first (q0 q1 q2 q3), in float32 or float64 (the fixed-point
  /// precisions are decode-only here), rotation sensor -> `frame`.
  void quaternion(const double q[4], XsensPrecision precision, XsensCoordinates frame);
  void status_word(std::uint32_t word);

  std::size_t size() const { return pos_; }
  bool ok() const { return ok_; }

 private:
  void header(std::uint16_t xdi, std::size_t size);
  void u8(std::uint8_t v);
  void u16(std::uint16_t v);
  void u32(std::uint32_t v);
  void u64(std::uint64_t v);

  std::uint8_t* out_;
  std::size_t cap_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

/// `FA | BID | MID | LEN [| LENH LENL] | data | CS`, the extended length form
/// for 255 data bytes and more. Returns the frame size, kCapacityExceeded if
/// `out` is too small or the data longer than kXbusMaxDataBytes.
Result<std::size_t> write_xbus_frame(std::uint8_t bus_id, std::uint8_t message_id, const std::uint8_t* data,
                                     std::size_t size, std::uint8_t* out, std::size_t capacity);

}  // namespace skyray::hal
