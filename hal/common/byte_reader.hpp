// The only way hal/ decoders touch bytes: a bounded, endian-aware reader
// (nanopb pb_istream_t / ETL byte_stream lesson). A read past the end never
// touches memory: it returns 0, and the reader remembers the failure in ok().
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace skyray::hal {

enum class Endian : std::uint8_t { kLittle, kBig };

class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size, Endian endian)
      : data_(data), size_(size), endian_(endian) {}

  std::size_t size() const { return size_; }
  std::size_t offset() const { return pos_; }
  std::size_t remaining() const { return ok_ ? size_ - pos_ : 0; }
  bool ok() const { return ok_; }
  bool can_read(std::size_t n) const { return ok_ && n <= size_ - pos_; }

  bool skip(std::size_t n) {
    if (!can_read(n)) return fail();
    pos_ += n;
    return true;
  }
  bool seek(std::size_t offset) {
    if (!ok_ || offset > size_) return fail();
    pos_ = offset;
    return true;
  }
  std::uint8_t u8() { return static_cast<std::uint8_t>(read_uint(1)); }
  std::int8_t i8() { return static_cast<std::int8_t>(u8()); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(read_uint(2)); }
  std::int16_t i16() { return static_cast<std::int16_t>(u16()); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(read_uint(4)); }
  std::int32_t i32() { return static_cast<std::int32_t>(u32()); }
  std::uint64_t u64() { return read_uint(8); }
  std::int64_t i64() { return static_cast<std::int64_t>(u64()); }
  float f32() {
    const std::uint32_t bits = u32();
    float f;
    std::memcpy(&f, &bits, sizeof f);
    return f;
  }
  double f64() {
    const std::uint64_t bits = u64();
    double d;
    std::memcpy(&d, &bits, sizeof d);
    return d;
  }
  /// Copy n bytes out; on failure the destination is zero-filled.
  bool bytes(std::uint8_t* out, std::size_t n) {
    if (!can_read(n)) {
      std::memset(out, 0, n);
      return fail();
    }
    std::memcpy(out, data_ + pos_, n);
    pos_ += n;
    return true;
  }

 private:
  bool fail() {
    ok_ = false;
    return false;
  }
  std::uint64_t read_uint(std::size_t n) {
    if (!can_read(n)) {
      fail();
      return 0;
    }
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint64_t b = data_[pos_ + i];
      v |= endian_ == Endian::kLittle ? b << (8 * i) : b << (8 * (n - 1 - i));
    }
    pos_ += n;
    return v;
  }

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  Endian endian_;
  bool ok_ = true;
};

}  // namespace skyray::hal
