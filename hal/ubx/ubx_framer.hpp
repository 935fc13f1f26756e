// Incremental UBX framer: feed any chunk size (down to 1 byte), get checked
// frames through a handler. Allocation-free: the frame buffer lives in the
// object (UbxFramer<N>) or is given by the caller (UbxFramerBase).
//
// Resync policy (docs/protocols.md 1.1 "Pitfall"): when a candidate frame is
// rejected (bad checksum, length above capacity) the framer rescans from the
// byte after the rejected sync, so a real frame that starts inside the
// rejected one is still found. RTKLIB and ArduPilot skip the whole bad frame.
#pragma once
#include <cstddef>
#include <cstdint>

#include "hal/ubx/ubx_frame.hpp"

namespace skyray::hal {

/// Receives checked frames. Not owned by the framer.
class UbxFrameHandler {
 public:
  virtual void on_ubx_frame(const UbxFrame& frame) = 0;

 protected:
  ~UbxFrameHandler() = default;
};

struct UbxFramerStats {
  std::uint32_t frames_ok = 0;
  std::uint32_t bad_checksum = 0;
  std::uint32_t oversize = 0;       ///< length field above the payload capacity
  std::uint64_t bytes_skipped = 0;  ///< bytes that were not part of a good frame
};

class UbxFramerBase {
 public:
  /// `buffer` must hold `capacity` bytes; the largest payload accepted is
  /// capacity - kUbxOverheadBytes.
  UbxFramerBase(std::uint8_t* buffer, std::size_t capacity, UbxFrameHandler* handler)
      : buf_(buffer), cap_(capacity), handler_(handler) {}
  UbxFramerBase(const UbxFramerBase&) = delete;
  UbxFramerBase& operator=(const UbxFramerBase&) = delete;

  void feed(const std::uint8_t* data, std::size_t n);
  /// End of input (file replay): a pending candidate can never complete, so
  /// reject it and rescan what it had swallowed; frames found there are emitted.
  void flush();
  /// Drop any partial frame (e.g. after a port reopen); counters are kept.
  void reset();

  const UbxFramerStats& stats() const { return stats_; }
  std::size_t max_payload() const { return cap_ > kUbxOverheadBytes ? cap_ - kUbxOverheadBytes : 0; }
  std::size_t buffered() const { return end_ - head_; }
  void set_handler(UbxFrameHandler* handler) { handler_ = handler; }

 private:
  /// Consume as many complete frames / garbage bytes from [head_, end_) as possible.
  void parse_buffer();
  /// Bytes still needed before parse_buffer() can decide about the candidate at head_.
  std::size_t bytes_wanted() const;
  void drop(std::size_t n);

  std::uint8_t* buf_;
  std::size_t cap_;
  UbxFrameHandler* handler_;
  std::size_t head_ = 0;  ///< first unconsumed byte in buf_
  std::size_t end_ = 0;   ///< one past the last buffered byte
  std::size_t wanted_ = 0;  ///< bytes the candidate still needs (0 = recompute)
  UbxFramerStats stats_;
};

/// Framer with in-object storage. Default: 8 184 bytes, enough for the largest
/// possible RXM-RAWX (16 + 32 * 255 = 8 176 payload bytes).
template <std::size_t MaxPayload = 8176>
class UbxFramer : public UbxFramerBase {
 public:
  static_assert(MaxPayload > 0 && MaxPayload <= 65535, "UBX length field is 16 bits");
  explicit UbxFramer(UbxFrameHandler* handler = nullptr) : UbxFramerBase(storage_, sizeof storage_, handler) {}

 private:
  std::uint8_t storage_[MaxPayload + kUbxOverheadBytes] = {};
};

}  // namespace skyray::hal
