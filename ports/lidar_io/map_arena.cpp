#include "ports/lidar_io/map_arena.hpp"

namespace skyray::ports {

std::uint32_t MapArena::pow2(std::uint32_t x) {
  std::uint32_t p = 64;
  while (p < x) p <<= 1;
  return p;
}

MapArena::MapArena(const MapCapacity& c) : cap_(c) {
  cap_.grid_slots = pow2(c.grid_slots);
  cap_.brick_slots = pow2(c.brick_slots);
  frames_.resize(cap_.frames);
  points_.resize(std::size_t{cap_.frames} * cap_.points_per_frame);
  slots_.resize(cap_.grid_slots);
  bricks_.resize(kBrickCells);
  brick_slots_.resize(cap_.brick_slots);
  group_table_.resize(pow2(2 * cap_.points_per_frame));
  group_used_.resize(cap_.points_per_frame);
}

MapStorageView MapArena::view() {
  MapStorageView v;
  v.frames = Span<FrameRecord>(frames_.data(), frames_.size());
  v.points = Span<PackedPoint>(points_.data(), points_.size());
  v.points_per_frame = cap_.points_per_frame;
  v.slots = Span<VoxelSlot>(slots_.data(), slots_.size());
  v.bricks = Span<std::uint32_t>(bricks_.data(), bricks_.size());
  v.brick_slots = Span<BrickSlot>(brick_slots_.data(), brick_slots_.size());
  v.group_table = Span<ScratchEntry>(group_table_.data(), group_table_.size());
  v.group_used = Span<std::uint32_t>(group_used_.data(), group_used_.size());
  return v;
}

std::size_t MapArena::bytes() const {
  return frames_.size() * sizeof(FrameRecord) + points_.size() * sizeof(PackedPoint) +
         slots_.size() * sizeof(VoxelSlot) + bricks_.size() * sizeof(std::uint32_t) +
         brick_slots_.size() * sizeof(BrickSlot) + group_table_.size() * sizeof(ScratchEntry) +
         group_used_.size() * sizeof(std::uint32_t);
}

}  // namespace skyray::ports
