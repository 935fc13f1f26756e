// Host-side owner of a SlidingWindowMap's memory, sized at start-up from the
// run's capacities (allocated once; the core never allocates).
#pragma once
#include <cstdint>
#include <vector>

#include "core/map/sliding_window_map.hpp"
#include "skyray/config.hpp"

namespace skyray::ports {

/// Defaults: the build's named configuration (skyray/config.hpp); a run's YAML may override them.
struct MapCapacity {
  std::uint32_t frames = config::kWindowFrames;             ///< N_sw
  std::uint32_t points_per_frame = config::kPointsPerFrame; ///< points of one frame the map takes
  std::uint32_t voxels_per_frame = config::kVoxelsPerFrame; ///< voxel records a window frame keeps
  std::uint32_t grid_slots = config::kGridSlots;            ///< power of two
  std::uint32_t brick_slots = config::kBrickSlots;          ///< power of two
};

class MapArena {
 public:
  explicit MapArena(const MapCapacity& c);
  MapStorageView view();
  std::size_t bytes() const;

 private:
  static std::uint32_t pow2(std::uint32_t x);
  MapCapacity cap_;
  std::vector<FrameRecord> frames_;
  std::vector<FrameVoxel> voxels_;
  std::vector<VoxelSlot> slots_;
  std::vector<std::uint32_t> bricks_;
  std::vector<BrickSlot> brick_slots_;
  std::vector<std::uint32_t> group_index_;
  std::vector<ScratchEntry> group_entries_;
};

}  // namespace skyray::ports
