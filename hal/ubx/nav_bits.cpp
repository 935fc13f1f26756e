#include "hal/ubx/nav_bits.hpp"

#include <cmath>

namespace skyray::hal {

int BitField::width() const {
  int w = 0;
  for (int i = 0; i < pieces && i < 4; ++i) w += piece[i].len;
  return w;
}

std::uint32_t get_bits(const std::uint8_t* buf, std::size_t buf_bits, std::size_t pos, std::size_t len) {
  if (len == 0 || len > 32 || pos > buf_bits || len > buf_bits - pos) return 0;
  std::uint32_t v = 0;
  for (std::size_t i = pos; i < pos + len; ++i) {
    v = (v << 1) | ((buf[i >> 3] >> (7u - (i & 7u))) & 1u);
  }
  return v;
}

void set_bits(std::uint8_t* buf, std::size_t buf_bits, std::size_t pos, std::size_t len, std::uint32_t value) {
  if (len == 0 || len > 32 || pos > buf_bits || len > buf_bits - pos) return;
  for (std::size_t k = 0; k < len; ++k) {
    const std::size_t i = pos + k;
    const std::uint32_t bit = (value >> (len - 1 - k)) & 1u;
    const auto mask = static_cast<std::uint8_t>(1u << (7u - (i & 7u)));
    buf[i >> 3] = static_cast<std::uint8_t>(bit ? (buf[i >> 3] | mask) : (buf[i >> 3] & ~mask));
  }
}

std::int64_t get_field(const std::uint8_t* buf, std::size_t buf_bits, const BitField& f) {
  std::uint64_t v = 0;
  int width = 0;
  for (int i = 0; i < f.pieces && i < 4; ++i) {
    v = (v << f.piece[i].len) | get_bits(buf, buf_bits, f.piece[i].pos, f.piece[i].len);
    width += f.piece[i].len;
  }
  if (width <= 0 || width > 63) return 0;
  if (f.is_signed && ((v >> (width - 1)) & 1u)) {
    return static_cast<std::int64_t>(v) - (static_cast<std::int64_t>(1) << width);
  }
  return static_cast<std::int64_t>(v);
}

void set_field(std::uint8_t* buf, std::size_t buf_bits, const BitField& f, std::int64_t raw) {
  const int width = f.width();
  if (width <= 0 || width > 63) return;
  const std::uint64_t v = static_cast<std::uint64_t>(raw) & ((static_cast<std::uint64_t>(1) << width) - 1u);
  int shift = width;
  for (int i = 0; i < f.pieces && i < 4; ++i) {
    shift -= f.piece[i].len;
    const std::uint64_t part = (v >> shift) & ((static_cast<std::uint64_t>(1) << f.piece[i].len) - 1u);
    set_bits(buf, buf_bits, f.piece[i].pos, f.piece[i].len, static_cast<std::uint32_t>(part));
  }
}

void set_scaled(std::uint8_t* buf, std::size_t buf_bits, const BitField& f, double value, double scale) {
  const int width = f.width();
  if (width <= 0 || width > 63 || !(scale > 0.0) || !std::isfinite(value)) return;
  const double q = std::nearbyint(value / scale);
  const double lo = f.is_signed ? -std::ldexp(1.0, width - 1) : 0.0;
  const double hi = f.is_signed ? std::ldexp(1.0, width - 1) - 1.0 : std::ldexp(1.0, width) - 1.0;
  const double c = q < lo ? lo : (q > hi ? hi : q);
  set_field(buf, buf_bits, f, static_cast<std::int64_t>(c));
}

}  // namespace skyray::hal
