// The map storage of the build's named configuration (SKYRAY_CONFIG,
// generated skyray/config.hpp): N_sw frames of kVoxelsPerFrame voxel records,
// the grouping table for kPointsPerFrame points, the hash grid and brick table. The firmware places one in its static arena.
#pragma once
#include "core/map/map_storage.hpp"
#include "skyray/config.hpp"

namespace skyray {

using ConfiguredMapStorage = StaticMapStorage<config::kWindowFrames, config::kPointsPerFrame, config::kGridSlots,
                                              /*kDownsample=*/false, config::kBrickSlots, config::kVoxelsPerFrame>;

}  // namespace skyray
