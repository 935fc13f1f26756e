// StaticMapStorage: every buffer of a SlidingWindowMap with its capacity in
// the type (ETL style). On the ECU it lives in a static section; tests and
// host tools may put it on the heap once, at init. Nothing grows afterwards.
#pragma once
#include <array>
#include <cstdint>

#include "core/map/sliding_window_map.hpp"

namespace skyray {

constexpr std::uint32_t next_pow2(std::uint32_t x) {
  std::uint32_t p = 1;
  while (p < x) p <<= 1;
  return p;
}

/// Voxel records a frame slot holds unless the configuration says otherwise: a
/// 0.5 m voxel of an HDL-32E sweep holds 4-6 of its points on average (300 s
/// simulated drives: at most 10.2 k voxels for 65.5 k points), so a quarter of
/// the point capacity, and every point for small frames.
constexpr std::uint32_t default_voxels_per_frame(std::uint32_t points_per_frame) {
  return points_per_frame <= 4096u ? points_per_frame : (points_per_frame / 4u < 4096u ? 4096u : points_per_frame / 4u);
}

template <std::uint32_t kFrames, std::uint32_t kPointsPerFrame, std::uint32_t kGridSlots, bool kDownsample = false,
          std::uint32_t kBrickSlots = (kGridSlots / 8 < 64 ? 64 : kGridSlots / 8),
          std::uint32_t kVoxelsPerFrame = default_voxels_per_frame(kPointsPerFrame)>
struct StaticMapStorage {
  static_assert(kFrames > 0 && kPointsPerFrame > 0 && kVoxelsPerFrame > 0, "capacities must be positive");
  static_assert((kGridSlots & (kGridSlots - 1)) == 0 && kGridSlots >= 64, "grid slots: power of two >= 64");
  /// The grouping table holds a frame's distinct voxels (at most kVoxelsPerFrame
  /// are kept): 128 KB of index and 512 KB of entries for the HDL-32E
  /// configuration. Sized by points it was 512 KB + 2 MB, for entries no frame
  /// slot could keep (session 23; docs/map.md).
  static constexpr std::uint32_t kScratch = next_pow2(2 * kVoxelsPerFrame);
  static constexpr std::uint32_t kDsIndex = kDownsample ? next_pow2(2 * kPointsPerFrame) : 2;
  static constexpr std::uint32_t kDsEntries = kDownsample ? kPointsPerFrame : 1;

  std::array<FrameRecord, kFrames> frames;
  std::array<FrameVoxel, std::size_t{kFrames} * kVoxelsPerFrame> voxels;
  std::array<VoxelSlot, kGridSlots> slots;
  std::array<std::uint32_t, kBrickCells> bricks;
  std::array<BrickSlot, kBrickSlots> brick_slots;
  std::array<std::uint32_t, kScratch> group_index;
  std::array<ScratchEntry, kVoxelsPerFrame> group_entries;
  std::array<std::uint32_t, kDsIndex> ds_index;
  std::array<ScratchEntry, kDsEntries> ds_entries;

  MapStorageView view() {
    MapStorageView v;
    v.frames = Span<FrameRecord>(frames.data(), frames.size());
    v.voxels = Span<FrameVoxel>(voxels.data(), voxels.size());
    v.voxels_per_frame = kVoxelsPerFrame;
    v.points_per_frame = kPointsPerFrame;
    v.slots = Span<VoxelSlot>(slots.data(), slots.size());
    v.bricks = Span<std::uint32_t>(bricks.data(), bricks.size());
    v.brick_slots = Span<BrickSlot>(brick_slots.data(), brick_slots.size());
    v.group_index = Span<std::uint32_t>(group_index.data(), group_index.size());
    v.group_entries = Span<ScratchEntry>(group_entries.data(), group_entries.size());
    if (kDownsample) {
      v.downsample_index = Span<std::uint32_t>(ds_index.data(), ds_index.size());
      v.downsample_entries = Span<ScratchEntry>(ds_entries.data(), ds_entries.size());
    }
    return v;
  }
  static constexpr std::size_t bytes() { return sizeof(StaticMapStorage); }
};

}  // namespace skyray
