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
  voxels_.resize(std::size_t{cap_.frames} * cap_.voxels_per_frame);
  slots_.resize(cap_.grid_slots);
  bricks_.resize(kBrickCells);
  brick_slots_.resize(cap_.brick_slots);
  group_index_.resize(pow2(2 * cap_.voxels_per_frame));  // one entry per kept voxel (map_storage.hpp)
  group_entries_.resize(cap_.voxels_per_frame);
}

MapStorageView MapArena::view() {
  MapStorageView v;
  v.frames = Span<FrameRecord>(frames_.data(), frames_.size());
  v.voxels = Span<FrameVoxel>(voxels_.data(), voxels_.size());
  v.voxels_per_frame = cap_.voxels_per_frame;
  v.points_per_frame = cap_.points_per_frame;
  v.slots = Span<VoxelSlot>(slots_.data(), slots_.size());
  v.bricks = Span<std::uint32_t>(bricks_.data(), bricks_.size());
  v.brick_slots = Span<BrickSlot>(brick_slots_.data(), brick_slots_.size());
  v.group_index = Span<std::uint32_t>(group_index_.data(), group_index_.size());
  v.group_entries = Span<ScratchEntry>(group_entries_.data(), group_entries_.size());
  return v;
}

std::size_t MapArena::bytes() const {
  return frames_.size() * sizeof(FrameRecord) + voxels_.size() * sizeof(FrameVoxel) +
         slots_.size() * sizeof(VoxelSlot) + bricks_.size() * sizeof(std::uint32_t) +
         brick_slots_.size() * sizeof(BrickSlot) + group_index_.size() * sizeof(std::uint32_t) +
         group_entries_.size() * sizeof(ScratchEntry);
}

}  // namespace skyray::ports
