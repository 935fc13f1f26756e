// MSB-first bit fields: hand-worked values, sign extension on joined pieces.
#include <gtest/gtest.h>

#include "hal/ubx/nav_bits.hpp"

namespace skyray::hal {
namespace {

TEST(NavBits, ReadsMsbFirst) {
  const std::uint8_t b[4] = {0xA5, 0x0F, 0xF0, 0x81};
  EXPECT_EQ(get_bits(b, 32, 0, 4), 0xAu);
  EXPECT_EQ(get_bits(b, 32, 4, 8), 0x50u);
  EXPECT_EQ(get_bits(b, 32, 12, 8), 0xFFu);
  EXPECT_EQ(get_bits(b, 32, 0, 32), 0xA50FF081u);
  EXPECT_EQ(get_bits(b, 32, 31, 1), 1u);
  // Out of bounds reads as 0 instead of touching memory.
  EXPECT_EQ(get_bits(b, 32, 30, 4), 0u);
  EXPECT_EQ(get_bits(b, 32, 0, 33), 0u);
}

TEST(NavBits, SignOfASplitFieldComesFromTheJoinedValue) {
  // Field of 4 + 8 bits: pieces 0b1111 and 0b00000001 -> 0xF01 as 12-bit two's complement = -255.
  std::uint8_t b[4] = {0xF0, 0x00, 0x01, 0x00};
  const BitField f = bits2(true, 0, 4, 16, 8);
  EXPECT_EQ(get_field(b, 32, f), -255);
  // The low piece alone read as signed would be +1: the high piece decides.
  EXPECT_EQ(get_field(b, 32, bits_s(16, 8)), 1);
  const BitField u = bits2(false, 0, 4, 16, 8);
  EXPECT_EQ(get_field(b, 32, u), 0xF01);
}

TEST(NavBits, WriteReadRoundTripAndSaturation) {
  std::uint8_t b[8] = {};
  const BitField f = bits3(true, 3, 5, 20, 9, 40, 10);  // 24-bit signed field in three pieces
  for (std::int64_t v : {0LL, 1LL, -1LL, 8388607LL, -8388608LL, 12345LL, -54321LL}) {
    set_field(b, 64, f, v);
    EXPECT_EQ(get_field(b, 64, f), v);
  }
  set_scaled(b, 64, f, 1e9, 1.0);  // saturates at the top of the range
  EXPECT_EQ(get_field(b, 64, f), 8388607);
  set_scaled(b, 64, f, -2.6, 1.0);  // nearest integer
  EXPECT_EQ(get_field(b, 64, f), -3);
  // Neighbouring bits are untouched.
  std::uint8_t c[2] = {0xFF, 0xFF};
  set_bits(c, 16, 4, 4, 0);
  EXPECT_EQ(c[0], 0xF0);
  EXPECT_EQ(c[1], 0xFF);
}

}  // namespace
}  // namespace skyray::hal
