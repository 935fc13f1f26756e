#include "hal/app/pose_record.hpp"

#include <cstring>

#include "hal/common/byte_reader.hpp"

namespace skyray::hal {

void encode_pose_record(const PoseRecord& rec, std::uint8_t* out) {
  std::memset(out, 0, kPoseRecordBytes);
  out[0] = 'S';
  out[1] = 'K';
  out[2] = 'P';
  out[3] = static_cast<std::uint8_t>(rec.kind);
  for (int i = 0; i < 8; ++i) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &rec.v[i], sizeof bits);
    for (int b = 0; b < 8; ++b) out[8 + 8 * i + b] = static_cast<std::uint8_t>(bits >> (8 * b));
  }
}

std::size_t PoseRecordDecoder::consume(const std::uint8_t* data, std::size_t n, PoseRecord* rec, bool* ready) {
  *ready = false;
  std::size_t used = 0;
  while (used < n && have_ < kPoseRecordBytes) buf_[have_++] = data[used++];
  if (have_ < kPoseRecordBytes) return used;
  have_ = 0;
  if (buf_[0] != 'S' || buf_[1] != 'K' || buf_[2] != 'P') {
    ++stats_.bad_magic;
    return used;
  }
  ByteReader r(buf_, kPoseRecordBytes, Endian::kLittle);
  r.skip(8);
  rec->kind = static_cast<char>(buf_[3]);
  for (double& v : rec->v) v = r.f64();
  ++stats_.records;
  *ready = true;
  return used;
}

}  // namespace skyray::hal
