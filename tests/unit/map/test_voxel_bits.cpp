// The brick column helpers of core/map/voxel_grid.hpp that the unobserved-space
// column walk (ray march) and the carving marks use instead of per-voxel
// brick_has() tests: checked exhaustively against brick_has() and plain loops.
#include <gtest/gtest.h>

#include <random>

#include "core/map/voxel_grid.hpp"

namespace skyray {
namespace {

TEST(VoxelBits, ColumnBitsEqualBrickHasForEveryVoxelOfTheColumn) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    BrickSlot b;
    for (std::uint64_t& w : b.bits) w = rng() & rng();  // ~1/4 of the voxels occupied
    // Keys in bricks on both sides of 0 (negative indices use the same low bits).
    const std::int32_t base_x = trial % 2 == 0 ? 16 : -24, base_y = trial % 3 == 0 ? -8 : 40;
    const std::int32_t base_z = trial % 5 == 0 ? -16 : 8;
    for (std::int32_t y = 0; y < 8; ++y) {
      for (std::int32_t x = 0; x < 8; ++x) {
        for (std::int32_t zq = 0; zq < 8; ++zq) {  // any voxel of the column gives the same bits
          const std::uint32_t col = column_bits(b, VoxelKey{base_x + x, base_y + y, base_z + zq});
          ASSERT_LT(col, 256u);
          for (int i = 0; i < 8; ++i) {
            ASSERT_EQ(((col >> i) & 1u) != 0, brick_has(b, VoxelKey{base_x + x, base_y + y, base_z + i}))
                << "x " << x << " y " << y << " bit " << i;
          }
        }
      }
    }
  }
}

TEST(VoxelBits, BitRangeSetsExactlyLoToHi) {
  for (int lo = 0; lo <= 8; ++lo) {
    for (int hi = -1; hi <= 7; ++hi) {
      std::uint32_t want = 0;
      for (int i = lo; i <= hi; ++i) want |= 1u << i;
      EXPECT_EQ(bit_range(lo, hi), want) << lo << ".." << hi;
    }
  }
}

TEST(VoxelBits, HighestBitOfEveryByte) {
  for (std::uint32_t x = 1; x < 256; ++x) {
    int want = 0;
    for (int i = 0; i < 8; ++i)
      if ((x >> i) & 1u) want = i;
    EXPECT_EQ(highest_bit(x), want) << x;
  }
}

TEST(VoxelBits, BrickLevelMaskWrapsTheTorusLevels) {
  // Against a plain loop over the levels, with ranges across 0 and across the
  // 32-level period, empty ranges and ranges of a full period or more.
  for (std::int32_t lo = -70; lo <= 70; ++lo) {
    for (std::int32_t len = -2; len <= 40; ++len) {
      const std::int32_t hi = lo + len - 1;
      std::uint32_t want = 0;
      for (std::int32_t l = lo; l <= hi; ++l) want |= 1u << (static_cast<std::uint32_t>(l) & 31u);
      ASSERT_EQ(brick_level_mask(lo, hi), want) << "levels " << lo << ".." << hi;
    }
  }
}

}  // namespace
}  // namespace skyray
