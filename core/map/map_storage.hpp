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

template <std::uint32_t kFrames, std::uint32_t kPointsPerFrame, std::uint32_t kGridSlots, bool kDownsample = false,
          std::uint32_t kBrickSlots = (kGridSlots / 8 < 64 ? 64 : kGridSlots / 8)>
struct StaticMapStorage {
  static_assert(kFrames > 0 && kPointsPerFrame > 0, "capacities must be positive");
  static_assert((kGridSlots & (kGridSlots - 1)) == 0 && kGridSlots >= 64, "grid slots: power of two >= 64");
  static constexpr std::uint32_t kScratch = next_pow2(2 * kPointsPerFrame);
  static constexpr std::uint32_t kDsScratch = kDownsample ? kScratch : 2;
  static constexpr std::uint32_t kDsUsed = kDownsample ? kPointsPerFrame : 1;

  std::array<FrameRecord, kFrames> frames;
  std::array<PackedPoint, std::size_t{kFrames} * kPointsPerFrame> points;
  std::array<VoxelSlot, kGridSlots> slots;
  std::array<std::uint32_t, kBrickCells> bricks;
  std::array<BrickSlot, kBrickSlots> brick_slots;
  std::array<ScratchEntry, kScratch> group_table;
  std::array<std::uint32_t, kPointsPerFrame> group_used;
  std::array<ScratchEntry, kDsScratch> ds_table;
  std::array<std::uint32_t, kDsUsed> ds_used;

  MapStorageView view() {
    MapStorageView v;
    v.frames = Span<FrameRecord>(frames.data(), frames.size());
    v.points = Span<PackedPoint>(points.data(), points.size());
    v.points_per_frame = kPointsPerFrame;
    v.slots = Span<VoxelSlot>(slots.data(), slots.size());
    v.bricks = Span<std::uint32_t>(bricks.data(), bricks.size());
    v.brick_slots = Span<BrickSlot>(brick_slots.data(), brick_slots.size());
    v.group_table = Span<ScratchEntry>(group_table.data(), group_table.size());
    v.group_used = Span<std::uint32_t>(group_used.data(), group_used.size());
    if (kDownsample) {
      v.downsample_table = Span<ScratchEntry>(ds_table.data(), ds_table.size());
      v.downsample_used = Span<std::uint32_t>(ds_used.data(), ds_used.size());
    }
    return v;
  }
  static constexpr std::size_t bytes() { return sizeof(StaticMapStorage); }
};

}  // namespace skyray
