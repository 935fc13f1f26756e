// One whole NlosPipeline epoch (issue 5, Done-when 3): 30 satellites against
// an N_sw = 200 frame map of the simulator's `medium` street (real HDL-32E
// density, 100 m range), carving on, in the host's `hdl32-full` capacities.
// A GNSS epoch at 1 Hz with a 10 Hz LiDAR costs 10 frame inserts (pose
// interpolation, eviction of the oldest frame, carving) plus process_epoch
// (approximate WLS, 30 marches and reflector searches, three more solves).
// Peer in the same run: the plain WLS solve of the same epoch (what the
// pipeline adds on top of a GNSS-only receiver). Times are thread CPU time
// (manual timing): the machine is shared, wall time would time the neighbours.
// The satellites come from a 1 s `open` simulation (every satellite tracked,
// broadcast ephemerides of ../shared/data); their rays are marched from the
// street's ego pose, so the sky is the real one and the map the canyon's.
// Bench code: allocates, reads and writes files.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>
#include <string>
#include <unistd.h>
#include <vector>

#include "core/pipeline/nlos_pipeline.hpp"
#include "ports/lidar_io/map_arena.hpp"
#include "ports/rinex/rinex_nav_reader.hpp"
#include "ports/rinex/rinex_obs_reader.hpp"
#include "ports/sim/sim_runner.hpp"
#include "tests/bench/map/sim_street.hpp"
#include "tests/common/test_data.hpp"

namespace skyray::test {
namespace {

constexpr int kWindow = 200;              // N_sw of the hdl32-full configuration
constexpr int kFramesPerEpoch = 10;       // 10 Hz LiDAR, 1 Hz GNSS
constexpr int kEpochs = 10;               // steady-state epochs after the window is full
constexpr int kFrames = kWindow + kFramesPerEpoch * kEpochs;
constexpr int kSats = 30;
constexpr double kFramePeriodS = 0.1;

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct World {
  SimStreet street;
  ObsEpoch epoch;
  ports::NavData nav;
  std::unique_ptr<ports::MapArena> arena;
  std::unique_ptr<NlosPipeline> pipeline = std::make_unique<NlosPipeline>();
  std::unique_ptr<EpochOutput> out = std::make_unique<EpochOutput>();
  PipelineParams params = PipelineParams::skyray_mode();
  /// Track of epoch e (0 = the window fill): frame k at t_epoch + (k - last_e) * 0.1 s,
  /// so that the epoch's own time meets its newest frame as in `skyray run`.
  std::vector<std::vector<TimedPose>> odometry, attitude;
  int next_frame = 0;
  int compensated = 0;  ///< inserted sweeps the map de-skewed (all of them, unless the odometry has no motion)

  static int last_frame_of(int e) { return kWindow - 1 + kFramesPerEpoch * e; }

  World() {
    const auto t0 = std::chrono::steady_clock::now();
    // Raw sweeps (each point as fired, with its time): the insert de-skews them
    // as `skyray run` does with the simulator's PCD frames.
    street = simulate_street("medium", 1, kFrames, 2, 1.0, false, true);
    load_epoch();
    const double t_epoch_s = epoch.time.to_seconds();
    odometry.resize(kEpochs + 1);
    attitude.resize(kEpochs + 1);
    for (int e = 0; e <= kEpochs; ++e) {
      for (int k = 0; k < kFrames; ++k) {
        const RawSweep& f = street.raw[static_cast<std::size_t>(k)];
        TimedPose p;
        p.t_s = t_epoch_s + (k - last_frame_of(e)) * kFramePeriodS;
        p.q = f.q;  // map = ENU, body = the level LiDAR frame of the street, at the sweep start
        p.t_m = f.t;
        odometry[static_cast<std::size_t>(e)].push_back(p);
        p.t_m.setZero();
        attitude[static_cast<std::size_t>(e)].push_back(p);
      }
    }
    PipelineSensors sensors;
    const ScanFrame& last = street.frames[static_cast<std::size_t>(last_frame_of(0))];
    sensors.antenna_in_body_m = last.q.inverse() * (street.antennas[static_cast<std::size_t>(last_frame_of(0))] - last.t);
    params.map.lidar_height_m = street.lidar_height_m;
    arena = std::make_unique<ports::MapArena>(ports::MapCapacity());
    if (pipeline->init(params, arena->view(), sensors) != Status::kOk) std::abort();
    set_epoch_tracks(0);
    for (int k = 0; k < kWindow; ++k) insert_next(0);
    std::fprintf(stderr, "bench_pipeline_epoch: %d frames, %d satellites, set up in %.1f s\n", kFrames, epoch.n,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }

  void load_epoch() {
    const std::string dir = "/tmp/skyray_bench_pipeline_" + std::to_string(getpid());
    sim::SimOptions so;
    so.preset = "open";
    so.duration_s = 1.0;
    so.lidar = false;
    so.out_dir = dir;
    so.shared_data_dir = shared_data_dir();
    sim::SimSummary ss;
    std::string err;
    if (!sim::run_sim(so, &ss, &err)) {
      std::fprintf(stderr, "bench_pipeline_epoch: %s\n", err.c_str());
      std::abort();
    }
    ports::ParseError pe;
    for (const auto& e : std::filesystem::directory_iterator(dir + "/gnss"))
      if (e.path().extension() != ".rnx" && !ports::read_rinex_nav(e.path().string(), &nav, &pe)) std::abort();
    nav.finalize();
    ports::RinexObsReader reader;
    if (!reader.open(dir + "/gnss/obs.rnx", &pe) || !reader.next(&epoch, &pe)) std::abort();
    std::filesystem::remove_all(dir);
    if (epoch.n < kSats) std::fprintf(stderr, "bench_pipeline_epoch: only %d satellites in the epoch\n", epoch.n);
    if (epoch.n > kSats) epoch.n = kSats;
  }

  std::size_t window_points() const {
    std::size_t n = 0;
    for (int k = next_frame - kWindow; k < next_frame; ++k) n += street.frames[static_cast<std::size_t>(k)].points.size();
    return n;
  }
  void set_epoch_tracks(int e) {
    const auto& o = odometry[static_cast<std::size_t>(e)];
    const auto& a = attitude[static_cast<std::size_t>(e)];
    pipeline->set_tracks(Span<const TimedPose>(o.data(), o.size()), Span<const TimedPose>(a.data(), a.size()));
  }
  void insert_next(int e) {
    const RawSweep& f = street.raw[static_cast<std::size_t>(next_frame)];
    const double t_s = odometry[static_cast<std::size_t>(e)][static_cast<std::size_t>(next_frame)].t_s;
    ++next_frame;
    const InsertReport r = pipeline->insert_frame(t_s, Span<const LidarPoint>(f.points.data(), f.points.size()), nullptr,
                                                  Span<const float>(f.times_s.data(), f.times_s.size()));
    compensated += r.motion_compensated ? 1 : 0;
  }
};

World& world() {
  static World w;
  return w;
}

// The whole epoch: 10 sweeps in (window full: each evicts the oldest), then
// process_epoch. Iteration e uses frames 200 + 10 (e-1) ... + 9.
void BM_PipelineWholeEpoch(benchmark::State& st) {
  World& w = world();
  int e = 0;
  long long nlos = 0, marched = 0;
  double insert_s = 0.0, process_s = 0.0;
  for (auto _ : st) {
    ++e;
    w.set_epoch_tracks(e);
    const double t0 = thread_cpu_s();
    for (int k = 0; k < kFramesPerEpoch; ++k) w.insert_next(e);
    const double t1 = thread_cpu_s();
    w.pipeline->process_epoch(w.epoch, w.nav.view(), Span<const OracleLabel>(), w.out.get());
    const double t2 = thread_cpu_s();
    st.SetIterationTime(t2 - t0);
    insert_s += t1 - t0;
    process_s += t2 - t1;
    nlos += w.out->n_nlos;
    for (int i = 0; i < w.out->n; ++i) {
      const SatClass c = w.out->sats[i].cls;
      marched += (c == SatClass::kLos || is_nlos(c)) ? 1 : 0;
    }
    if (w.out->faults.map_stale || w.out->faults.track_gap) std::abort();  // the epoch must really classify
  }
  // Where the epoch's time goes: the 10 inserts (map: voxelise, evict, carve) vs process_epoch.
  st.counters["insert_ms_per_frame"] = 1e3 * insert_s / (kFramesPerEpoch * static_cast<double>(e));
  st.counters["process_epoch_ms"] = 1e3 * process_s / static_cast<double>(e);
  st.counters["points_per_frame"] = static_cast<double>(w.window_points()) / w.pipeline->map().ring().size();
  st.counters["sats"] = w.epoch.n;
  st.counters["marched_per_epoch"] = static_cast<double>(marched) / static_cast<double>(e);
  st.counters["nlos_per_epoch"] = static_cast<double>(nlos) / static_cast<double>(e);
  st.counters["window_frames"] = w.pipeline->map().ring().size();
  st.counters["motion_compensated_share"] = static_cast<double>(w.compensated) / w.next_frame;
  if (w.compensated != w.next_frame) std::abort();  // the product's path: every sweep de-skewed
}
BENCHMARK(BM_PipelineWholeEpoch)->Iterations(kEpochs)->UseManualTime()->Unit(benchmark::kMillisecond);

// process_epoch alone on the full window (classification + four solves).
void BM_PipelineProcessEpoch(benchmark::State& st) {
  World& w = world();
  for (auto _ : st) {
    const double t0 = thread_cpu_s();
    w.pipeline->process_epoch(w.epoch, w.nav.view(), Span<const OracleLabel>(), w.out.get());
    st.SetIterationTime(thread_cpu_s() - t0);
  }
}
BENCHMARK(BM_PipelineProcessEpoch)->Iterations(50)->UseManualTime()->Unit(benchmark::kMillisecond);

// Peer: the plain WLS solve of the same epoch (goGPS weights, the pipeline's SppOptions).
void BM_WlsSolveSameEpoch(benchmark::State& st) {
  World& w = world();
  SppSolver solver(w.params.spp);
  SppSolution sol;
  for (auto _ : st) {
    const double t0 = thread_cpu_s();
    solver.solve(w.epoch, w.nav.view(), Span<const MeasurementAdjust>(), &sol);
    st.SetIterationTime(thread_cpu_s() - t0);
  }
  if (!sol.converged) std::abort();
}
BENCHMARK(BM_WlsSolveSameEpoch)->Iterations(500)->UseManualTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace skyray::test

BENCHMARK_MAIN();
