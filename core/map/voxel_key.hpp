// Integer voxel coordinates, their 64-bit packing and hash (KISS-ICP VoxelUtils
// idea: floor(p / v) per axis), without the signed->unsigned reinterpret cast.
#pragma once
#include <cmath>
#include <cstdint>

namespace skyray {

struct VoxelKey {
  std::int32_t x = 0, y = 0, z = 0;
  friend bool operator==(const VoxelKey& a, const VoxelKey& b) { return a.x == b.x && a.y == b.y && a.z == b.z; }
  friend bool operator!=(const VoxelKey& a, const VoxelKey& b) { return !(a == b); }
};

/// Each axis is packed in 21 bits: |index| <= 2^20 - 2 (about +-524 km at 0.5 m).
constexpr std::int32_t kVoxelIndexLimit = (1 << 20) - 2;
constexpr std::uint64_t kEmptyVoxelWord = ~std::uint64_t{0};

constexpr bool voxel_key_in_range(const VoxelKey& k) {
  return k.x >= -kVoxelIndexLimit && k.x <= kVoxelIndexLimit && k.y >= -kVoxelIndexLimit &&
         k.y <= kVoxelIndexLimit && k.z >= -kVoxelIndexLimit && k.z <= kVoxelIndexLimit;
}

constexpr std::uint64_t pack_voxel_key(const VoxelKey& k) {
  constexpr std::int64_t kBias = std::int64_t{1} << 20;
  const auto ux = static_cast<std::uint64_t>(std::int64_t{k.x} + kBias);
  const auto uy = static_cast<std::uint64_t>(std::int64_t{k.y} + kBias);
  const auto uz = static_cast<std::uint64_t>(std::int64_t{k.z} + kBias);
  return ux | (uy << 21) | (uz << 42);
}

constexpr VoxelKey unpack_voxel_key(std::uint64_t w) {
  constexpr std::int64_t kBias = std::int64_t{1} << 20;
  constexpr std::uint64_t kMask = (std::uint64_t{1} << 21) - 1;
  VoxelKey k;
  k.x = static_cast<std::int32_t>(static_cast<std::int64_t>(w & kMask) - kBias);
  k.y = static_cast<std::int32_t>(static_cast<std::int64_t>((w >> 21) & kMask) - kBias);
  k.z = static_cast<std::int32_t>(static_cast<std::int64_t>((w >> 42) & kMask) - kBias);
  return k;
}

/// 64-bit finaliser (splitmix64): linear probing needs neighbouring voxels to
/// land far apart, which the plain prime-XOR hash does not guarantee.
constexpr std::uint64_t hash_voxel_word(std::uint64_t w) {
  w ^= w >> 30;
  w *= 0xbf58476d1ce4e5b9ULL;
  w ^= w >> 27;
  w *= 0x94d049bb133111ebULL;
  w ^= w >> 31;
  return w;
}

/// floor() as truncation plus fix-up: std::floor is a library call on targets
/// without SSE4.1 / FPv5 rounding instructions, and this sits in every inner loop.
/// Caller ensures |x| < 2^31 and finiteness (all callers validate ranges first).
inline std::int32_t fast_floor(double x) {
  const auto i = static_cast<std::int32_t>(x);
  return i - static_cast<std::int32_t>(x < static_cast<double>(i));
}
/// Round half away from zero (same as std::lround) for |x| < 2^31.
inline std::int32_t fast_round(double x) { return static_cast<std::int32_t>(x + (x >= 0.0 ? 0.5 : -0.5)); }

/// Voxel holding coordinate c [m] (floor, so -0.1 m is voxel -1). Caller ensures finiteness.
inline std::int32_t voxel_index(double c_m, double inv_voxel_m) { return fast_floor(c_m * inv_voxel_m); }

}  // namespace skyray
