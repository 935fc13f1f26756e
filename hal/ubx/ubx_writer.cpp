#include "hal/ubx/ubx_writer.hpp"

#include <cstring>

#include "hal/ubx/ubx_frame.hpp"

namespace skyray::hal {

Result<std::size_t> write_ubx_frame(std::uint8_t msg_class, std::uint8_t msg_id, const std::uint8_t* payload,
                                    std::size_t payload_len, std::uint8_t* out, std::size_t out_capacity) {
  if (payload_len > 0xFFFFu) return Status::kCapacityExceeded;
  const std::size_t total = payload_len + kUbxOverheadBytes;
  if (out == nullptr || out_capacity < total) return Status::kCapacityExceeded;
  if (payload_len > 0 && payload == nullptr) return Status::kInvalidArgument;
  out[0] = kUbxSync1;
  out[1] = kUbxSync2;
  out[2] = msg_class;
  out[3] = msg_id;
  out[4] = static_cast<std::uint8_t>(payload_len & 0xFFu);
  out[5] = static_cast<std::uint8_t>(payload_len >> 8);
  if (payload_len > 0) std::memmove(out + 6, payload, payload_len);
  const UbxChecksum ck = ubx_checksum(out + 2, payload_len + 4);
  out[total - 2] = ck.ck_a;
  out[total - 1] = ck.ck_b;
  return total;
}

void ByteWriter::put(std::uint64_t v, std::size_t n) {
  if (!ok_ || n > cap_ - pos_) {
    ok_ = false;
    return;
  }
  for (std::size_t i = 0; i < n; ++i) out_[pos_ + i] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xFFu);
  pos_ += n;
}

void ByteWriter::f32(float v) {
  std::uint32_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  u32(bits);
}

void ByteWriter::f64(double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  put(bits, 8);
}

}  // namespace skyray::hal
