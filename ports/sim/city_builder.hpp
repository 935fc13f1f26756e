// Seeded city generation for the presets (open, medium, deep, bus): a
// Manhattan grid of streets of random width around the route, blocks filled
// with rotated-box and chamfered (convex octagon) buildings, lamp poles,
// trees, sign gantries over the route and double-decker buses in the lanes.
#pragma once
#include <cstdint>
#include <string>

#include "ports/sim/scene.hpp"

namespace skyray::sim {

enum class RouteShape { kStraight, kLShape, kLoop };

struct PresetParams {
  std::string name;
  bool buildings = true;
  double height_min_m = 15.0, height_max_m = 60.0;
  double street_min_m = 20.0, street_max_m = 30.0;
  double block_min_m = 60.0, block_max_m = 110.0;
  double lot_min_m = 15.0, lot_max_m = 35.0;
  bool trees = true, poles = true, gantry = true;
  double buses_per_km = 6.0;      ///< free-running buses in the other lanes
  double follow_share = 0.0;      ///< share of the drive spent behind a bus in the ego lane
  RouteShape route = RouteShape::kLShape;
  double min_speed_mps = 3.0, max_speed_mps = 10.0;
  int stops = 0;  ///< standstills of 20 s (TrajectoryParams::stops; `skyray sim --stops N`)
};

/// Known names: open, medium, deep, bus. Returns false for an unknown name.
bool preset_by_name(const std::string& name, PresetParams* out);

/// Builds the scene (objects, buses, ego trajectory) for duration_s seconds.
Scene build_city(const PresetParams& preset, std::uint64_t seed, double duration_s);

}  // namespace skyray::sim
