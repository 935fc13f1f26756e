#include "hal/ubx/ubx_framer.hpp"

#include <cstring>

#include "hal/common/byte_reader.hpp"

namespace skyray::hal {

void UbxFramerBase::reset() {
  stats_.bytes_skipped += end_ - head_;
  head_ = end_ = 0;
  wanted_ = 0;
}

void UbxFramerBase::flush() {
  wanted_ = 0;
  while (head_ != end_) {
    ++stats_.bytes_skipped;
    drop(1);
    parse_buffer();
  }
}

std::size_t UbxFramerBase::bytes_wanted() const {
  const std::size_t have = end_ - head_;
  if (have < 6) return 6 - have;
  ByteReader r(buf_ + head_ + 4, 2, Endian::kLittle);
  const std::size_t total = static_cast<std::size_t>(r.u16()) + kUbxOverheadBytes;
  // An oversize length is decided by parse_buffer() without more bytes.
  if (total > cap_) return 0;
  return total > have ? total - have : 0;
}

void UbxFramerBase::drop(std::size_t n) {
  head_ += n;
  if (head_ == end_) head_ = end_ = 0;
}

void UbxFramerBase::parse_buffer() {
  while (head_ < end_) {
    const std::size_t have = end_ - head_;
    const std::uint8_t* p = buf_ + head_;
    if (p[0] != kUbxSync1) {
      // Skip to the next candidate sync byte in what is buffered.
      const void* next = std::memchr(p + 1, kUbxSync1, have - 1);
      const std::size_t skip = next ? static_cast<std::size_t>(static_cast<const std::uint8_t*>(next) - p) : have;
      stats_.bytes_skipped += skip;
      drop(skip);
      continue;
    }
    if (have < 2) return;
    if (p[1] != kUbxSync2) {
      ++stats_.bytes_skipped;
      drop(1);
      continue;
    }
    if (have < 6) return;
    ByteReader r(p + 4, 2, Endian::kLittle);
    const std::size_t length = r.u16();
    const std::size_t total = length + kUbxOverheadBytes;
    if (total > cap_) {
      ++stats_.oversize;
      ++stats_.bytes_skipped;
      drop(1);  // rescan from the byte after the rejected sync
      continue;
    }
    if (have < total) return;
    const UbxChecksum ck = ubx_checksum(p + 2, length + 4);
    if (ck.ck_a != p[total - 2] || ck.ck_b != p[total - 1]) {
      ++stats_.bad_checksum;
      ++stats_.bytes_skipped;
      drop(1);
      continue;
    }
    ++stats_.frames_ok;
    if (handler_ != nullptr) {
      UbxFrame f;
      f.msg_class = p[2];
      f.msg_id = p[3];
      f.length = static_cast<std::uint16_t>(length);
      f.payload = p + 6;
      handler_->on_ubx_frame(f);
    }
    drop(total);
  }
}

void UbxFramerBase::feed(const std::uint8_t* data, std::size_t n) {
  if (buf_ == nullptr || cap_ < kUbxOverheadBytes) {
    stats_.bytes_skipped += n;
    return;
  }
  while (n > 0) {
    // Fast path: with nothing buffered, skip garbage in place up to a sync byte.
    if (head_ == end_) {
      const void* s = std::memchr(data, kUbxSync1, n);
      const std::size_t skip = s ? static_cast<std::size_t>(static_cast<const std::uint8_t*>(s) - data) : n;
      stats_.bytes_skipped += skip;
      data += skip;
      n -= skip;
      if (n == 0) return;
    }
    // Copy only what the current candidate needs, so the buffer holds at most
    // one candidate frame (plus bytes replayed after a rejection).
    // wanted_ caches what the candidate still needs from an earlier call.
    std::size_t want = wanted_ != 0 ? wanted_ : bytes_wanted();
    if (want == 0) want = 1;
    if (end_ + want > cap_) {
      // Compact: the candidate starts at head_; its total fits cap_ by construction.
      std::memmove(buf_, buf_ + head_, end_ - head_);
      end_ -= head_;
      head_ = 0;
    }
    const std::size_t room = cap_ - end_;
    std::size_t take = want < n ? want : n;
    if (take > room) take = room;
    std::memcpy(buf_ + end_, data, take);
    end_ += take;
    data += take;
    n -= take;
    // Nothing to decide before the candidate has all the bytes it asked for
    // (keeps 1-byte feeding cheap; the result is the same either way).
    if (take < want) {
      wanted_ = want - take;
      return;
    }
    wanted_ = 0;
    parse_buffer();
  }
}

}  // namespace skyray::hal
