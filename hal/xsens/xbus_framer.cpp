#include "hal/xsens/xbus_framer.hpp"

#include <cstring>

namespace skyray::hal {

XbusFramerCore::Verdict XbusFramerCore::examine(std::size_t& frame_bytes, std::size_t& data_offset,
                                                std::size_t& data_size) {
  if (len_ < 4) return Verdict::kNeedMore;
  ByteReader r(buf_, len_, Endian::kBig);
  r.skip(3);  // preamble, BID, MID
  const std::uint8_t len = r.u8();
  std::size_t header = 4;
  std::size_t n = len;
  if (len == kXbusExtendedLength) {
    if (len_ < 6) return Verdict::kNeedMore;
    n = r.u16();
    header = 6;
    if (n > kXbusMaxDataBytes) {
      ++counters_.oversize;
      return Verdict::kReject;
    }
  }
  if (header + n + 1 > cap_) {
    ++counters_.oversize;
    return Verdict::kReject;
  }
  if (len_ < header + n + 1) return Verdict::kNeedMore;
  // Sum of BID .. CS must be 0 mod 256 (XsMessage_isChecksumOk).
  ByteReader s(buf_, header + n + 1, Endian::kBig);
  s.skip(1);
  std::uint8_t sum = 0;
  for (std::size_t i = 1; i < header + n + 1; ++i) sum = static_cast<std::uint8_t>(sum + s.u8());
  if (sum != 0) {
    ++counters_.bad_checksum;
    return Verdict::kReject;
  }
  frame_bytes = header + n + 1;
  data_offset = header;
  data_size = n;
  return Verdict::kFrame;
}

// Drop the rejected preamble and restart at the next 0xFA already buffered.
void XbusFramerCore::rescan_after_reject() {
  ByteReader r(buf_, len_, Endian::kBig);
  r.skip(1);
  std::size_t next = 1;
  while (r.can_read(1) && r.u8() != kXbusPreamble) ++next;
  counters_.garbage_bytes += static_cast<std::uint32_t>(next);
  if (next < len_) std::memmove(buf_, buf_ + next, len_ - next);
  len_ = next < len_ ? len_ - next : 0;
}

std::size_t XbusFramerCore::consume(const std::uint8_t* data, std::size_t size, XbusFrame& out, bool& frame_ready) {
  frame_ready = false;
  if (data == nullptr) size = 0;
  if (cap_ < 7 || buf_ == nullptr) return size;
  if (drop_first_) {
    drop_first_ = false;
    const std::size_t rest = len_ - frame_bytes_;
    if (rest > 0) std::memmove(buf_, buf_ + frame_bytes_, rest);
    len_ = rest;
    ByteReader head(buf_, len_, Endian::kBig);
    if (len_ > 0 && head.u8() != kXbusPreamble) {
      // Left-over bytes after a frame that do not start a new one: drop up
      // to the next preamble (the same scan as after a rejected frame).
      rescan_after_reject();
    }
  }
  ByteReader in(data, size, Endian::kBig);
  for (;;) {
    if (len_ > 0) {
      std::size_t frame_bytes = 0, data_offset = 0, data_size = 0;
      const Verdict v = examine(frame_bytes, data_offset, data_size);
      if (v == Verdict::kFrame) {
        ByteReader h(buf_, len_, Endian::kBig);
        h.skip(1);
        out.bus_id = h.u8();
        out.message_id = h.u8();
        out.data = buf_ + data_offset;
        out.size = data_size;
        frame_bytes_ = frame_bytes;
        drop_first_ = true;
        ++counters_.frames;
        frame_ready = true;
        return in.offset();
      }
      if (v == Verdict::kReject) {
        rescan_after_reject();
        continue;
      }
    }
    if (in.remaining() == 0) return in.offset();
    const std::uint8_t b = in.u8();
    if (len_ == 0 && b != kXbusPreamble) {
      ++counters_.garbage_bytes;
      continue;
    }
    buf_[len_++] = b;
  }
}

}  // namespace skyray::hal
