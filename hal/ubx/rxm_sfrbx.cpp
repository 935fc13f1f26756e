#include "hal/ubx/rxm_sfrbx.hpp"

#include "hal/common/byte_reader.hpp"
#include "hal/ubx/ubx_writer.hpp"

namespace skyray::hal {

Status decode_rxm_sfrbx(const std::uint8_t* payload, std::size_t length, SfrbxMessage* out) {
  if (out == nullptr || (payload == nullptr && length > 0)) return Status::kInvalidArgument;
  if (length < kSfrbxHeaderBytes) return Status::kMalformed;
  ByteReader r(payload, length, Endian::kLittle);
  out->gnss_id = r.u8();
  out->sv_id = r.u8();
  out->sig_id = r.u8();
  out->freq_id = r.u8();
  out->num_words = r.u8();
  out->chn = r.u8();
  out->version = r.u8();
  r.skip(1);
  if (length < kSfrbxHeaderBytes + 4u * out->num_words) {
    out->num_words = 0;
    return Status::kMalformed;
  }
  if (out->num_words > kMaxSfrbxWords) {
    out->num_words = 0;
    return Status::kCapacityExceeded;
  }
  for (int i = 0; i < out->num_words; ++i) out->words[i] = r.u32();
  return r.ok() ? Status::kOk : Status::kMalformed;
}

Result<std::size_t> encode_rxm_sfrbx(const SfrbxMessage& msg, std::uint8_t* out, std::size_t capacity) {
  if (msg.num_words > kMaxSfrbxWords) return Status::kInvalidArgument;
  ByteWriter w(out, capacity);
  w.u8(msg.gnss_id);
  w.u8(msg.sv_id);
  w.u8(msg.sig_id);
  w.u8(msg.freq_id);
  w.u8(msg.num_words);
  w.u8(msg.chn);
  w.u8(msg.version);
  w.u8(0);
  for (int i = 0; i < msg.num_words; ++i) w.u32(msg.words[i]);
  if (!w.ok()) return Status::kCapacityExceeded;
  return w.size();
}

}  // namespace skyray::hal
