// Incremental framer of the Xsens Xbus protocol (MT binary communication
// protocol; docs/protocols.md 3.1, xsens-official xsmessage.h/.c):
//   0xFA | BID | MID | LEN | [LENH LENL if LEN == 0xFF] | data | CS
// The checksum makes the sum of BID..CS zero modulo 256 (preamble excluded,
// the extended-length bytes 0xFF, LENH, LENL included). Feed any chunk size.
// On a bad checksum or an oversize length the framer rescans from the byte
// after the rejected preamble, so a real frame starting inside a rejected
// one is not lost. Frames with more than MaxDataBytes of data are rejected
// (counted) - the capacity is the caller's choice (Xsens' own limit is 8185).
#pragma once
#include <cstddef>
#include <cstdint>

#include "core/common/status.hpp"
#include "hal/common/byte_reader.hpp"

namespace skyray::hal {

inline constexpr std::uint8_t kXbusPreamble = 0xFA;
inline constexpr std::uint8_t kXbusBusIdMaster = 0xFF;
inline constexpr std::uint8_t kXbusMidMtData2 = 0x36;
inline constexpr std::uint8_t kXbusExtendedLength = 0xFF;
inline constexpr std::size_t kXbusMaxDataBytes = 8192 - 7;  ///< XS_MAXDATALEN

struct XbusFrame {
  std::uint8_t bus_id = 0;
  std::uint8_t message_id = 0;
  const std::uint8_t* data = nullptr;  ///< valid until the next consume()
  std::size_t size = 0;
};

struct XbusCounters {
  std::uint32_t frames = 0;
  std::uint32_t bad_checksum = 0;
  std::uint32_t oversize = 0;         ///< declared length above the capacity
  std::uint32_t garbage_bytes = 0;    ///< bytes dropped while hunting for a preamble
};

/// Framing logic over a caller-given buffer of at least 7 bytes; the
/// largest frame it accepts holds buffer_size - 7 data bytes.
class XbusFramerCore {
 public:
  XbusFramerCore(std::uint8_t* buffer, std::size_t buffer_size) : buf_(buffer), cap_(buffer_size) {}

  /// Consume up to `size` bytes; stops right after a valid frame (then
  /// frame_ready is true and `out` refers into the internal buffer).
  /// Returns the number of bytes consumed.
  std::size_t consume(const std::uint8_t* data, std::size_t size, XbusFrame& out, bool& frame_ready);
  const XbusCounters& counters() const { return counters_; }
  void reset() { len_ = 0; drop_first_ = false; }

 private:
  enum class Verdict : std::uint8_t { kNeedMore, kFrame, kReject };
  Verdict examine(std::size_t& frame_bytes, std::size_t& data_offset, std::size_t& data_size);
  void rescan_after_reject();

  std::uint8_t* buf_;
  std::size_t cap_;
  std::size_t len_ = 0;        ///< bytes held, buf_[0] is a preamble when len_ > 0
  bool drop_first_ = false;    ///< previous call returned a frame occupying the buffer head
  std::size_t frame_bytes_ = 0;
  XbusCounters counters_;
};

template <std::size_t MaxDataBytes = 1024>
class XbusFramer : public XbusFramerCore {
  static_assert(MaxDataBytes >= 1 && MaxDataBytes <= kXbusMaxDataBytes, "Xbus data length out of range");

 public:
  XbusFramer() : XbusFramerCore(storage_, sizeof storage_) {}
  XbusFramer(const XbusFramer&) = delete;
  XbusFramer& operator=(const XbusFramer&) = delete;

 private:
  std::uint8_t storage_[MaxDataBytes + 7];  // 6-byte extended header + checksum
};

}  // namespace skyray::hal
