// bench_registration: built-in scan-to-map registration per HDL-32E-density
// sweep (32 beams x 2170 azimuths, 0.166 deg, ~60 k returns in a synthetic
// street), in steady state (local map full), against its peer in the same run:
// core/map's sliding-window insert of the same sweep (the work every frame
// costs anyway). Issue 8 goal: <= 30 ms per frame on one core.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "core/map/map_storage.hpp"
#include "core/map/sliding_window_map.hpp"
#include "core/registration/registration_storage.hpp"
#include "tests/unit/registration/synthetic_scan.hpp"

namespace skyray::test {
namespace {

constexpr int kSweeps = 160;       // 16 s at 10 m/s: > the 100-sweep local map
constexpr int kWarmup = 110;       // registered before timing starts
constexpr double kAzimuthStep = 360.0 / 2170.0;

struct Drive {
  std::vector<Sweep> sweeps;
  Drive() {
    const Scene street = structured_street();
    for (int k = 0; k < kSweeps; ++k)
      sweeps.push_back(cast_sweep(street, Eigen::Matrix3d::Identity(), Eigen::Vector3d(1.0 * k, 0.0, 1.83),
                                  Eigen::Vector3d(10.0, 0.0, 0.0), 0.0, kAzimuthStep));
  }
};
const Drive& drive() {
  static const Drive d;
  return d;
}

RegistrationInput input_of(int k) {
  const Sweep& s = drive().sweeps[static_cast<std::size_t>(k)];
  RegistrationInput in;
  in.t_s = 0.1 * k;
  in.points = Span<const LidarPoint>(s.points.data(), s.points.size());
  in.point_time_s = Span<const float>(s.time_s.data(), s.time_s.size());
  in.have_attitude = true;
  in.have_rate = true;
  return in;
}

void BM_RegisterSweep(benchmark::State& state) {
  auto storage = std::make_unique<DefaultRegistrationStorage>();
  ScanToMapRegistration reg;
  if (reg.init(RegistrationParams(), storage->view(), Eigen::Quaterniond::Identity()) != Status::kOk) {
    state.SkipWithError("init");
    return;
  }
  int k = 0;
  for (; k < kWarmup; ++k) reg.register_frame(input_of(k));
  std::size_t points = 0;
  for (auto _ : state) {
    if (k == kSweeps) {
      state.PauseTiming();
      reg.reset();
      for (k = 0; k < kWarmup; ++k) reg.register_frame(input_of(k));
      state.ResumeTiming();
    }
    const RegistrationResult r = reg.register_frame(input_of(k));
    benchmark::DoNotOptimize(r.t_map_lidar_m);
    points += r.input_points;
    ++k;
  }
  state.counters["points_per_sweep"] = static_cast<double>(points) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_RegisterSweep)->Unit(benchmark::kMillisecond)->Iterations(40);

using MapStorage = StaticMapStorage<100, 80000, 1u << 19>;

void BM_MapInsertSameSweep(benchmark::State& state) {
  auto storage = std::make_unique<MapStorage>();
  SlidingWindowMap map;
  if (map.init(MapParams(), storage->view()) != Status::kOk) {
    state.SkipWithError("init");
    return;
  }
  auto insert = [&](int i) {
    const Sweep& s = drive().sweeps[static_cast<std::size_t>(i)];
    LidarFrameInput in;
    in.points = Span<const LidarPoint>(s.points.data(), s.points.size());
    in.t_map_lidar_m = Eigen::Vector3d(1.0 * i, 0.0, 1.83);
    return map.insert_frame(in);
  };
  int k = 0;
  for (; k < kWarmup; ++k) insert(k);
  for (auto _ : state) {
    if (k == kSweeps) {
      state.PauseTiming();
      map.clear();
      for (k = 0; k < kWarmup; ++k) insert(k);
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(insert(k).stored_points);
    ++k;
  }
}
BENCHMARK(BM_MapInsertSameSweep)->Unit(benchmark::kMillisecond)->Iterations(40);

}  // namespace
}  // namespace skyray::test

BENCHMARK_MAIN();
