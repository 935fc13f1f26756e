// Voxel index and in-voxel offset of a frame's packed points, in integers.
//
// Why: a packed point is its frame's origin plus whole centimetres
// (PackedPoint), and the voxel edge is a whole number of centimetres
// (map_params_problem enforces it). So the point's voxel is
// floor((f + pp) / V) with f the origin's offset from its voxel's corner
// [cm] and V the edge [cm]: the fraction of f never moves an integer sum
// across a multiple of V. Per axis that is one add, one multiply-shift and
// one subtract, instead of the double floor() and round() (six
// float<->int conversions per point) that were a third of the insert's
// per-point pass in perf (session 20). The result is the same as the double
// arithmetic gives except where the origin sits within ~1e-11 cm of a
// boundary, and there the integer one is the exact one (tested).
#pragma once
#include <cstdint>

#include <Eigen/Core>

#include "core/common/always_inline.hpp"
#include "core/map/lidar_frame.hpp"
#include "core/map/voxel_key.hpp"

namespace skyray {

class CmVoxelLattice {
 public:
  /// Smallest and largest voxel edge [cm] (MapParams' [0.05, 2] m).
  static constexpr std::int32_t kMinVoxelCm = 5;
  static constexpr std::int32_t kMaxVoxelCm = 200;

  /// voxel_cm in [kMinVoxelCm, kMaxVoxelCm]; origin_key = floor(origin_m / voxel) per
  /// axis (the frame record's); origin_m finite (insert_frame validates both).
  void init(const Eigen::Vector3d& origin_m, const VoxelKey& origin_key, std::int32_t voxel_cm) {
    v_cm_ = voxel_cm;
    // ceil(2^32 / V): floor(u * m / 2^32) = floor(u / V) for every u < 2^17
    // (the error u (m - 2^32/V) / 2^32 < 2^-15 stays below 1/V).
    magic_ = ((std::uint64_t{1} << 32) + static_cast<std::uint64_t>(voxel_cm) - 1) / static_cast<std::uint64_t>(voxel_cm);
    // bias * V >= 2^15 + V: u = pp + F + bias * V is never negative (pp >= -2^15, F >= -1).
    const std::int32_t bias = (32768 + 2 * voxel_cm) / voxel_cm;
    const double origin_cm[3] = {origin_m.x() * 100.0, origin_m.y() * 100.0, origin_m.z() * 100.0};
    const std::int32_t key[3] = {origin_key.x, origin_key.y, origin_key.z};
    for (int a = 0; a < 3; ++a) {
      // Offset of the origin from its voxel's min corner [cm], in [0, V) up to rounding.
      const double f_cm = origin_cm[a] - static_cast<double>(key[a]) * voxel_cm;
      const std::int32_t whole = fast_floor(f_cm);
      base_[a] = whole + bias * voxel_cm;
      key0_[a] = key[a] - bias;
      // The offset is rounded half up from rem + frac: +1 exactly when frac >= 0.5.
      round_up_[a] = f_cm - whole >= 0.5 ? 1 : 0;
    }
  }

  /// Voxel of packed point pp and its offset from the voxel's min corner [cm],
  /// rounded to the nearest cm (in [0, V]).
  SKYRAY_ALWAYS_INLINE void locate(const PackedPoint& pp, VoxelKey* k, std::int32_t off_cm[3]) const {
    k->x = axis(0, pp.x_cm, &off_cm[0]);
    k->y = axis(1, pp.y_cm, &off_cm[1]);
    k->z = axis(2, pp.z_cm, &off_cm[2]);
  }

 private:
  SKYRAY_ALWAYS_INLINE std::int32_t axis(int a, std::int32_t c_cm, std::int32_t* off_cm) const {
    const auto u = static_cast<std::uint32_t>(c_cm + base_[a]);
    const auto q = static_cast<std::uint32_t>((std::uint64_t{u} * magic_) >> 32);
    *off_cm = static_cast<std::int32_t>(u - q * static_cast<std::uint32_t>(v_cm_)) + round_up_[a];
    return key0_[a] + static_cast<std::int32_t>(q);
  }

  std::int32_t v_cm_ = 50;
  std::uint64_t magic_ = 0;
  std::int32_t base_[3] = {0, 0, 0};
  std::int32_t key0_[3] = {0, 0, 0};
  std::int32_t round_up_[3] = {0, 0, 0};
};

/// The voxel edge as whole centimetres, or 0 when voxel_size_m is not one
/// (within 1e-9 cm) or outside [kMinVoxelCm, kMaxVoxelCm].
inline std::int32_t whole_voxel_cm(double voxel_size_m) {
  const double cm = voxel_size_m * 100.0;
  if (!(cm >= CmVoxelLattice::kMinVoxelCm - 1e-9 && cm <= CmVoxelLattice::kMaxVoxelCm + 1e-9)) return 0;
  const std::int32_t n = fast_round(cm);
  const double d = cm - n;
  return d < 1e-9 && d > -1e-9 ? n : 0;
}

}  // namespace skyray
