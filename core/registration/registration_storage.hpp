// StaticRegistrationStorage: every buffer of a ScanToMapRegistration with its
// capacity in the type (ETL style). Hosts may put it on the heap once at init;
// nothing grows afterwards.
#pragma once
#include <array>
#include <cstdint>

#include "core/registration/scan_to_map_registration.hpp"

namespace skyray {

/// kFrames: sweeps in the local map; kMapPointsPerFrame: downsampled points a
/// sweep leaves in it; kSourcePoints: points registered per sweep;
/// kInputPoints: raw points per sweep (sizes the downsampling table);
/// kSlots: plane voxels (power of two).
template <std::uint32_t kFrames, std::uint32_t kMapPointsPerFrame, std::uint32_t kSourcePoints,
          std::uint32_t kInputPoints, std::uint32_t kSlots>
struct StaticRegistrationStorage {
  static_assert(kFrames > 0 && kMapPointsPerFrame > 0 && kSourcePoints > 0, "capacities must be positive");
  static_assert((kSlots & (kSlots - 1)) == 0 && kSlots >= 64, "slots: power of two >= 64");
  static constexpr std::uint32_t pow2_at_least(std::uint32_t x) {
    std::uint32_t p = 64;
    while (p < x) p <<= 1;
    return p;
  }
  static constexpr std::uint32_t kTable = pow2_at_least(2 * kInputPoints);

  std::array<PlaneVoxel, kSlots> slots;
  std::array<PlaneMapFrame, kFrames> frames;
  std::array<MapPointCm, std::size_t{kFrames} * kMapPointsPerFrame> points;
  std::array<DownsampleEntry, kTable> table;
  std::array<std::uint32_t, kMapPointsPerFrame> map_idx;
  std::array<std::uint32_t, kSourcePoints> source_idx;
  std::array<Eigen::Vector3d, kMapPointsPerFrame> map_points;
  std::array<Eigen::Vector3d, kSourcePoints> source_points;
  std::array<std::uint8_t, kSourcePoints> source_is_ground;
  std::array<float, kMapPointsPerFrame> map_frac;
  std::array<float, kSourcePoints> source_frac;

  RegistrationStorageView view() {
    RegistrationStorageView v;
    v.map.slots = Span<PlaneVoxel>(slots.data(), slots.size());
    v.map.frames = Span<PlaneMapFrame>(frames.data(), frames.size());
    v.map.points = Span<MapPointCm>(points.data(), points.size());
    v.map.points_per_frame = kMapPointsPerFrame;
    v.downsample_table = Span<DownsampleEntry>(table.data(), table.size());
    v.map_idx = Span<std::uint32_t>(map_idx.data(), map_idx.size());
    v.source_idx = Span<std::uint32_t>(source_idx.data(), source_idx.size());
    v.map_points = Span<Eigen::Vector3d>(map_points.data(), map_points.size());
    v.source_points = Span<Eigen::Vector3d>(source_points.data(), source_points.size());
    v.source_is_ground = Span<std::uint8_t>(source_is_ground.data(), source_is_ground.size());
    v.map_frac = Span<float>(map_frac.data(), map_frac.size());
    v.source_frac = Span<float>(source_frac.data(), source_frac.size());
    return v;
  }
};

/// Host default: 100 sweeps (10 s at 10 Hz), 24 k map points and 12 k
/// registered points per sweep, HDL-32E sweeps up to 80 k points, 2^18 voxels.
using DefaultRegistrationStorage = StaticRegistrationStorage<100, 24576, 12288, 81920, 262144>;

}  // namespace skyray
