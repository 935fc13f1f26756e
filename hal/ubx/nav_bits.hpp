// MSB-first bit fields in a fixed navigation-message buffer (over-the-air bit
// order, as the ICDs number them). A field may be split into up to four
// pieces (BeiDou D1/D2 fields jump over parity bits and cross pages); the
// pieces are joined MSB first and the sign is taken from the joined value
// (docs/protocols.md 1.3, "sign extension must be done on the joined value").
// Every access is bounds-checked against the buffer size in bits: a piece that
// does not fit reads as 0 and is not written.
#pragma once
#include <cstddef>
#include <cstdint>

namespace skyray::hal {

struct BitPiece {
  std::uint16_t pos = 0;  ///< first bit, 0 = MSB of byte 0
  std::uint8_t len = 0;   ///< 1..32
};

struct BitField {
  BitPiece piece[4];
  std::uint8_t pieces = 0;
  bool is_signed = false;
  /// Total width in bits.
  int width() const;
};

constexpr BitField bits_u(std::uint16_t pos, std::uint8_t len) {
  return BitField{{BitPiece{pos, len}, BitPiece{}, BitPiece{}, BitPiece{}}, 1, false};
}
constexpr BitField bits_s(std::uint16_t pos, std::uint8_t len) {
  return BitField{{BitPiece{pos, len}, BitPiece{}, BitPiece{}, BitPiece{}}, 1, true};
}
constexpr BitField bits2(bool is_signed, std::uint16_t p1, std::uint8_t l1, std::uint16_t p2, std::uint8_t l2) {
  return BitField{{BitPiece{p1, l1}, BitPiece{p2, l2}, BitPiece{}, BitPiece{}}, 2, is_signed};
}
constexpr BitField bits3(bool is_signed, std::uint16_t p1, std::uint8_t l1, std::uint16_t p2, std::uint8_t l2,
                         std::uint16_t p3, std::uint8_t l3) {
  return BitField{{BitPiece{p1, l1}, BitPiece{p2, l2}, BitPiece{p3, l3}, BitPiece{}}, 3, is_signed};
}
constexpr BitField bits4(bool is_signed, std::uint16_t p1, std::uint8_t l1, std::uint16_t p2, std::uint8_t l2,
                         std::uint16_t p3, std::uint8_t l3, std::uint16_t p4, std::uint8_t l4) {
  return BitField{{BitPiece{p1, l1}, BitPiece{p2, l2}, BitPiece{p3, l3}, BitPiece{p4, l4}}, 4, is_signed};
}

/// Unsigned read of `len` (<= 32) bits at `pos`.
std::uint32_t get_bits(const std::uint8_t* buf, std::size_t buf_bits, std::size_t pos, std::size_t len);
/// Write the low `len` bits of `value` at `pos`.
void set_bits(std::uint8_t* buf, std::size_t buf_bits, std::size_t pos, std::size_t len, std::uint32_t value);

/// Raw integer of a field (two's complement if signed).
std::int64_t get_field(const std::uint8_t* buf, std::size_t buf_bits, const BitField& f);
/// Write a raw integer; the value is truncated to the field width.
void set_field(std::uint8_t* buf, std::size_t buf_bits, const BitField& f, std::int64_t raw);

/// Field value times its scale factor.
inline double get_scaled(const std::uint8_t* buf, std::size_t buf_bits, const BitField& f, double scale) {
  return static_cast<double>(get_field(buf, buf_bits, f)) * scale;
}
/// Quantise value / scale to the nearest integer, saturated to the field range,
/// and write it (the encoder side of a broadcast parameter).
void set_scaled(std::uint8_t* buf, std::size_t buf_bits, const BitField& f, double value, double scale);

}  // namespace skyray::hal
