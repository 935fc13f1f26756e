// Simulator speed, each engine against its peer in the same run:
//  - LiDAR ray casting: grid DDA (Scene::first_hit) vs clipping every object;
//  - GNSS signal tracing: grid + libccd (trace_signal) vs the brute-force oracle.
// Read the ratios, not the absolute times (shared 2-core machine).
#include <benchmark/benchmark.h>

#include <cmath>

#include "ports/sim/city_builder.hpp"
#include "ports/sim/pose_sensors.hpp"
#include "ports/sim/signal_path.hpp"
#include "ports/sim/sim_rng.hpp"
#include "tests/unit/sim/brute_force_visibility.hpp"

namespace skyray::sim {
namespace {

struct Fixture {
  Scene scene;
  std::vector<Eigen::Vector3d> origins, dirs, sats;
  std::vector<double> times;
  Fixture() {
    PresetParams p;
    preset_by_name("deep", &p);
    scene = build_city(p, 5, 120.0);
    SimRng rng(5);
    const VehicleRig rig = VehicleRig::standard();
    for (int k = 0; k < 4096; ++k) {
      const double t = rng.uniform(0.0, 120.0);
      times.push_back(t);
      origins.push_back(antenna_enu(scene.ego, rig, t));
      const double az = rng.uniform(0, 6.283), el = rng.uniform(-0.5, 0.2);
      dirs.emplace_back(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      const double sel = rng.uniform(0.1, 1.5);
      sats.push_back(origins.back() + 2.02e7 * Eigen::Vector3d(std::cos(sel) * std::cos(az), std::cos(sel) * std::sin(az), std::sin(sel)));
    }
  }
};
Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_RayGrid(benchmark::State& st) {
  Fixture& f = fixture();
  QueryScratch scratch;
  f.scene.make_scratch(&scratch);
  std::size_t k = 0;
  for (auto _ : st) {
    RayHit h;
    benchmark::DoNotOptimize(f.scene.first_hit(f.origins[k], f.dirs[k], 100.0, {}, &scratch, &h));
    k = (k + 1) % f.origins.size();
  }
}
void BM_RayAllObjects(benchmark::State& st) {
  Fixture& f = fixture();
  std::size_t k = 0;
  for (auto _ : st) {
    double best = 100.0;
    for (const ConvexPrism& p : f.scene.statics) {
      double t = 0;
      if (clip_ray(p, f.origins[k], f.dirs[k], 0.0, best, &t, nullptr) && t > 0) best = t;
    }
    benchmark::DoNotOptimize(best);
    k = (k + 1) % f.origins.size();
  }
}
void BM_TraceGridCcd(benchmark::State& st) {
  Fixture& f = fixture();
  QueryScratch scratch;
  f.scene.make_scratch(&scratch);
  std::size_t k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(trace_signal(f.scene, {}, f.origins[k], f.sats[k], SignalPathOptions{}, &scratch));
    k = (k + 1) % f.origins.size();
  }
}
void BM_TraceBruteForce(benchmark::State& st) {
  Fixture& f = fixture();
  std::size_t k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(test::brute_force_trace(f.scene.statics, {}, f.origins[k], f.sats[k], 300.0, 0.6));
    k = (k + 1) % f.origins.size();
  }
}
BENCHMARK(BM_RayGrid);
BENCHMARK(BM_RayAllObjects);
BENCHMARK(BM_TraceGridCcd);
BENCHMARK(BM_TraceBruteForce);

}  // namespace
}  // namespace skyray::sim

BENCHMARK_MAIN();
