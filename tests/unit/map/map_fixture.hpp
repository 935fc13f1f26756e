// Test helper: a heap-held StaticMapStorage plus an initialised map.
#pragma once
#include <memory>

#include "core/map/map_storage.hpp"
#include "core/map/ray_frame.hpp"
#include "core/map/ray_marcher.hpp"
#include "core/map/reflector_search.hpp"
#include "tests/unit/map/analytic_scene.hpp"

namespace skyray::test {

template <std::uint32_t F, std::uint32_t P, std::uint32_t S, bool D = false>
struct MapFixture {
  using Storage = StaticMapStorage<F, P, S, D>;
  std::unique_ptr<Storage> storage = std::make_unique<Storage>();
  SlidingWindowMap map;
  explicit MapFixture(const MapParams& p = MapParams()) { status = map.init(p, storage->view()); }
  Status status = Status::kOk;
  InsertReport insert(const ScanFrame& f) { return map.insert_frame(f.input()); }
};

/// Scene sampled densely as one frame seen from `sensor` (world = map frame).
template <typename Fx>
InsertReport insert_faces(Fx& fx, const Scene& s, const Eigen::Vector3d& sensor, double spacing_m = 0.1) {
  return fx.insert(frame_from_world(s.sample_faces(sensor, spacing_m), sensor));
}

}  // namespace skyray::test
