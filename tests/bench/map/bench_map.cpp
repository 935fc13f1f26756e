// bench_map: the hash-grid map engine against the paper's kd-tree method
// (nanoflann, rebuilt every epoch) and nanoflann's dynamic incremental index,
// all in the same run on the same 200-frame HDL-32E-like street scan: by
// default the scenario simulator's `medium` city (ports/sim, sim_street.hpp,
// ~9 M points in the window); SKYRAY_BENCH_MAP_SCENE=<preset> picks another
// sim preset, =analytic the map tests' own box street.
// Measured per engine: frame insert+evict, LOS test per ray, 360-degree
// reflector sweep per satellite, whole epoch (30 satellites, 10 NLOS), memory.
// Timing goals are judged as ratios to the kd-tree in this run, never in unit
// tests. A summary (docs/cli.md "Benchmarks" format) is written to the path in
// $SKYRAY_BENCH_SUMMARY or --summary=<path> (default: summary_map.json).
#include <benchmark/benchmark.h>
#include <nanoflann.hpp>

#include <array>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "core/map/map_storage.hpp"
#include "core/map/ray_marcher.hpp"
#include "core/map/reflector_search.hpp"
#include "tests/bench/map/sim_street.hpp"
#include "tests/unit/map/analytic_scene.hpp"

namespace skyray::test {
namespace {

constexpr std::uint32_t kWindow = 200;
constexpr std::uint32_t kPointsPerFrame = 65536;
constexpr std::uint32_t kGridSlots = 1u << 18;
constexpr int kExtraFrames = 80;  // steady-state inserts after the window is full
constexpr int kSats = 30, kNlosSats = 10;
using Storage = StaticMapStorage<kWindow, kPointsPerFrame, kGridSlots>;

// Thread CPU time: the build machine is shared, wall time would measure the neighbours.
struct Clock {
  using time_point = double;
  static double now() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
  }
};
double ms_since(double t0_ms) { return Clock::now() - t0_ms; }

// ---- kd-tree baseline (paper Alg. 2/3 with a radius search) ------------------
struct Cloud {
  std::vector<std::array<float, 3>> pts;
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  float kdtree_get_pt(std::size_t i, std::size_t d) const { return pts[i][d]; }
  template <class B>
  bool kdtree_get_bbox(B&) const { return false; }
};
using StaticTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Cloud>, Cloud, 3>;
using DynamicTree = nanoflann::KDTreeSingleIndexDynamicAdaptor<nanoflann::L2_Simple_Adaptor<float, Cloud>, Cloud, 3>;

/// Counts neighbours within the radius; stops the search once the count exceeds the limit.
struct CountingResultSet {
  using DistanceType = float;
  using IndexType = std::size_t;
  float radius2;
  std::size_t limit;
  std::size_t count = 0;
  std::size_t size() const { return count; }
  bool full() const { return true; }
  bool addPoint(float dist2, std::size_t) {
    if (dist2 < radius2) ++count;
    return count <= limit;
  }
  float worstDist() const { return radius2; }
};

struct KdParams {
  double step_m = 0.5, radius_m = 0.5, max_m = 250.0, start_m = 0.5;
  std::size_t n_thres = 3;
};

/// Alg. 2 on a kd-tree: returns the first blocked step distance, or -1 (LOS).
template <class Tree>
double kd_march(const Tree& tree, double top_z, const Eigen::Vector3d& o, const Eigen::Vector3d& u,
                const KdParams& kp) {
  const nanoflann::SearchParams sp(32, 0.0f, false);
  for (double d = kp.start_m; d <= kp.max_m; d += kp.step_m) {
    const Eigen::Vector3d p = o + d * u;
    if (u.z() >= 0.0 && p.z() > top_z + kp.radius_m) return -1.0;
    const float q[3] = {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
    CountingResultSet rs{static_cast<float>(kp.radius_m * kp.radius_m), kp.n_thres};
    tree.findNeighbors(rs, q, sp);
    if (rs.count > kp.n_thres) return d;
  }
  return -1.0;
}

/// Alg. 3 on a kd-tree (closest-candidate rule, facing half-space as in the grid's default).
template <class Tree>
bool kd_sweep(const Tree& tree, double top_z, const Eigen::Vector3d& o, double az, double el, const KdParams& kp,
              double* delay) {
  const Eigen::Vector3d u = enu_dir(az, el);
  double best = 1e300;
  for (int i = 0; i < 360; ++i) {
    const double a = deg(i);
    if (std::cos(a - az) > 0.0) continue;
    const Eigen::Vector3d dir = enu_dir(a, el);
    const double d = kd_march(tree, top_z, o, dir, kp);
    if (d < 0.0) continue;
    const Eigen::Vector3d p = o + d * dir;
    KdParams up = kp;
    up.start_m = 0.0;
    if (kd_march(tree, top_z, p + 1.0 * u, u, up) >= 0.0) continue;
    if (d < best) {
      best = d;
      *delay = (p - o).norm() - (p - o).dot(u);
    }
  }
  return best < 1e299;
}

// ---- the shared world -----------------------------------------------------------
/// Which street: a ports/sim preset (default "medium"), or "analytic" for the
/// map library's own box street; $SKYRAY_BENCH_MAP_SCENE.
std::string scene_name() {
  const char* e = std::getenv("SKYRAY_BENCH_MAP_SCENE");
  return e != nullptr && e[0] != '\0' ? std::string(e) : std::string("medium");
}

struct World {
  std::string scene_id = scene_name();
  std::vector<ScanFrame> frames;  // kWindow + kExtraFrames
  std::vector<Eigen::Vector3d> antennas;  // per frame
  std::unique_ptr<Storage> storage = std::make_unique<Storage>();
  SlidingWindowMap map;
  int next_frame = 0;  // next frame to insert into the grid
  std::vector<Eigen::Vector3d> sat_dirs;
  std::vector<std::pair<double, double>> sat_azel;
  std::size_t raw_points = 0;

  World() {
    const auto t0 = std::chrono::steady_clock::now();
    const int n_frames = static_cast<int>(kWindow) + kExtraFrames;
    MapParams prm;      // skyray defaults
    if (scene_id == "analytic") {
      const Scene scene = benchmark_street(42, 700.0);
      BeamPattern bp;
      // 0.08 deg: 4500 columns x 32 lasers = 144k beams per frame, about twice a
      // real HDL-32E at 10 Hz, so that 200 ground-free frames make the paper's ~10 M point SWM.
      bp.az_step_deg = 0.08;
      for (int i = 0; i < n_frames; ++i) {
        const Eigen::Vector3d pos(-2.0, -250.0 + 1.0 * i, 1.9);  // 10 m/s at 10 Hz
        frames.push_back(scan(scene.near(pos, 110.0), pos, deg(90), bp, 0.05 * i));
        antennas.push_back(pos + Eigen::Vector3d(0, 0, 0.1));
      }
    } else {
      SimStreet s = simulate_street(scene_id, 1, n_frames, 2, 2.0);
      frames = std::move(s.frames);
      antennas = std::move(s.antennas);
      prm.lidar_height_m = s.lidar_height_m;
    }
    std::fprintf(stderr, "bench_map: scene %s, generated %zu frames in %.1f s\n", scene_id.c_str(),
                 frames.size(), std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    prm.carving = false;  // insert_frame() then leaves the beams to carve_frame(), timed on its own
    if (map.init(prm, storage->view()) != Status::kOk) std::abort();
    for (std::uint32_t i = 0; i < kWindow; ++i) insert_next();
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> az(0.0, 2 * kPiD), el(deg(5), deg(85));
    for (int s = 0; s < kSats; ++s) {
      sat_azel.emplace_back(az(rng), el(rng));
      sat_dirs.push_back(enu_dir(sat_azel.back().first, sat_azel.back().second));
    }
  }
  double carve_ms = 0.0;
  int carved = 0;
  std::uint64_t carve_visits = 0;
  /// Inserts the next frame (timed into *insert_ms if given) and carves with its beams (timed into carve_ms).
  InsertReport insert_next(double* insert_ms = nullptr) {
    const ScanFrame& f = frames[static_cast<std::size_t>(next_frame % static_cast<int>(frames.size()))];
    ++next_frame;
    raw_points += f.points.size() + f.no_returns.size();
    const double t0 = Clock::now();
    InsertReport r = map.insert_frame(f.input());
    const double t1 = Clock::now();
    if (insert_ms != nullptr) *insert_ms += t1 - t0;
    if (r.seq % map.params().carve_frame_stride == 0) map.carve_frame(f.input(), r.seq, &r);
    carve_ms += Clock::now() - t1;
    carve_visits += r.carve_voxel_visits;
    ++carved;  // per inserted frame: the carving cost amortised over the frames
    return r;
  }
  /// Frames currently in the grid's window (indices into frames).
  std::pair<int, int> window() const { return {next_frame - static_cast<int>(map.ring().size()), next_frame}; }
  Eigen::Vector3d antenna() const { return antennas[static_cast<std::size_t>(next_frame - 1)]; }
  double top_z() const { return (map.grid().top_z_index() + 1) * map.voxel_size_m(); }
  std::size_t window_points() const {
    std::size_t n = 0;
    for (std::uint32_t i = 0; i < map.ring().size(); ++i) n += map.ring().frame(i).point_count;
    return n;
  }
  /// Appends window frame i's points in the map frame, as floats (what a
  /// kd-tree indexes). The window keeps voxels, not points: the frame's input
  /// goes through the insert's own filters again (SlidingWindowMap::filter_points),
  /// and must give the point count the map took from it.
  void append_frame_points(std::uint32_t i, Cloud* c) const {
    const int idx = next_frame - static_cast<int>(map.ring().size()) + static_cast<int>(i);
    const ScanFrame& f = frames[static_cast<std::size_t>(idx % static_cast<int>(frames.size()))];
    packed.resize(kPointsPerFrame);
    const std::uint32_t n = map.filter_points(f.input(), Span<PackedPoint>(packed.data(), packed.size()));
    const FrameRecord& rec = map.ring().frame(i);
    if (n != rec.point_count) {
      std::fprintf(stderr, "bench_map: frame %d: %u filtered points, the map took %u (refused?)\n", idx, n,
                   rec.point_count);
      std::abort();
    }
    for (std::uint32_t j = 0; j < n; ++j) {
      const Eigen::Vector3d p = SlidingWindowMap::unpack(rec, packed[j]);
      c->pts.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
    }
  }
  void fill_cloud(Cloud* c) const {
    c->pts.clear();
    c->pts.reserve(window_points());
    for (std::uint32_t i = 0; i < map.ring().size(); ++i) append_frame_points(i, c);
  }
  mutable std::vector<PackedPoint> packed;
};

World& world() {
  static World w;
  return w;
}

std::map<std::string, std::map<std::string, double>> g_summary;

// ---- grid engine ------------------------------------------------------------------
void BM_Grid_InsertEvict(benchmark::State& st) {
  World& w = world();
  double total_ms = 0;
  int n = 0;
  for (auto _ : st) {
    if (w.next_frame >= static_cast<int>(w.frames.size())) break;
    const InsertReport r = w.insert_next(&total_ms);
    ++n;
    benchmark::DoNotOptimize(r.stored_points);
  }
  if (n > 0) g_summary["grid"]["insert_evict_ms"] = total_ms / n;
  g_summary["grid"]["carve_frame_ms"] = w.carve_ms / w.carved;
  // 10 LiDAR frames per 1 Hz GNSS epoch (every carve_frame_stride-th frame carved, every carve_beam_stride-th beam).
  g_summary["grid"]["carve_epoch_ms"] = 10.0 * w.carve_ms / w.carved;
  st.counters["carve_ms_per_inserted_frame"] = w.carve_ms / w.carved;
  st.counters["carve_voxel_visits_per_frame"] = static_cast<double>(w.carve_visits) / w.carved;
  st.counters["points_per_frame"] = static_cast<double>(w.window_points()) / w.map.ring().size();
}
BENCHMARK(BM_Grid_InsertEvict)->Iterations(60)->Unit(benchmark::kMillisecond);

/// The insert's per-point pass (filters, rotation, cm packing: filter_points)
/// over one frame, rigid and motion-compensated (firing times spread over
/// 0.1 s, a 0.3 rad/s turn at 8 m/s): their in-run ratio is what motion
/// compensation adds per point (docs/map.md "Motion compensation").
void grid_filter_pass(benchmark::State& st, bool timed) {
  World& w = world();
  const ScanFrame& f = w.frames[0];
  std::vector<float> times(f.points.size());
  for (std::size_t i = 0; i < times.size(); ++i)
    times[i] = 0.1f * static_cast<float>(i) / static_cast<float>(times.size());
  LidarFrameInput in = f.input();
  if (timed) {
    in.point_time_s = Span<const float>(times.data(), times.size());
    in.motion.omega_rad_s = Eigen::Vector3d(0.0, 0.0, 0.3);
    in.motion.velocity_m_s = Eigen::Vector3d(8.0, 0.0, 0.0);
  }
  std::vector<PackedPoint> out(kPointsPerFrame);
  std::uint64_t kept = 0;
  for (auto _ : st) {
    kept += w.map.filter_points(in, Span<PackedPoint>(out.data(), out.size()));
    benchmark::ClobberMemory();
  }
  st.counters["points_per_frame"] = static_cast<double>(f.points.size());
  st.counters["kept_per_frame"] = static_cast<double>(kept) / static_cast<double>(st.iterations());
}
void BM_Grid_FilterPass_Rigid(benchmark::State& st) { grid_filter_pass(st, false); }
void BM_Grid_FilterPass_Timed(benchmark::State& st) { grid_filter_pass(st, true); }
BENCHMARK(BM_Grid_FilterPass_Rigid)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Grid_FilterPass_Timed)->Unit(benchmark::kMillisecond);

void grid_los(benchmark::State& st, const MapParams& qp, const char* key) {
  World& w = world();
  RayMarcher m(w.map, qp);
  const Eigen::Vector3d a = w.antenna();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> az(0.0, 2 * kPiD), el(deg(5), deg(85));
  std::vector<Eigen::Vector3d> dirs;
  for (int i = 0; i < 1000; ++i) dirs.push_back(enu_dir(az(rng), el(rng)));
  double total_ms = 0;
  std::size_t rays = 0, nlos = 0, steps = 0;
  for (auto _ : st) {
    const auto t0 = Clock::now();
    for (const auto& d : dirs) {
      const MarchResult r = m.march(a, d);
      nlos += r.outcome != RayOutcome::kLos;
      steps += r.steps;
    }
    total_ms += ms_since(t0);
    rays += dirs.size();
  }
  st.counters["steps_per_ray"] = static_cast<double>(steps) / static_cast<double>(rays);
  g_summary["grid"][key] = 1000.0 * total_ms / static_cast<double>(rays);
  st.counters["nlos_fraction"] = static_cast<double>(nlos) / static_cast<double>(rays);
  st.counters["us_per_ray"] = 1000.0 * total_ms / static_cast<double>(rays);
}
void BM_Grid_Los(benchmark::State& st) { grid_los(st, world().map.params(), "los_us"); }
BENCHMARK(BM_Grid_Los)->Unit(benchmark::kMillisecond);
void BM_Grid_Los_PaperMode(benchmark::State& st) { grid_los(st, MapParams::paper(), "los_us_paper_mode"); }
BENCHMARK(BM_Grid_Los_PaperMode)->Unit(benchmark::kMillisecond);
void BM_Grid_Los_Dda(benchmark::State& st) {
  MapParams p = world().map.params();
  p.march_mode = MarchMode::kVoxelDda;
  grid_los(st, p, "los_us_dda");
}
BENCHMARK(BM_Grid_Los_Dda)->Unit(benchmark::kMillisecond);

void BM_Grid_Sweep(benchmark::State& st) {
  World& w = world();
  RayMarcher m(w.map);
  const Eigen::Vector3d a = w.antenna();
  double total_ms = 0;
  int n = 0, found = 0;
  for (auto _ : st) {
    const auto& ae = w.sat_azel[static_cast<std::size_t>(n % kSats)];
    const auto t0 = Clock::now();
    const ReflectorResult r = search_reflector(m, w.map, a, Eigen::Matrix3d::Identity(), ae.first, ae.second);
    total_ms += ms_since(t0);
    found += r.found;
    ++n;
  }
  g_summary["grid"]["sweep_ms"] = total_ms / n;
  st.counters["found_fraction"] = static_cast<double>(found) / n;
}
BENCHMARK(BM_Grid_Sweep)->Unit(benchmark::kMillisecond);

void BM_Grid_Epoch(benchmark::State& st) {
  World& w = world();
  RayMarcher m(w.map);
  const Eigen::Vector3d a = w.antenna();
  double total_ms = 0;
  int n = 0;
  for (auto _ : st) {
    const auto t0 = Clock::now();
    int swept = 0;
    for (int s = 0; s < kSats; ++s) {
      const MarchResult r = m.march(a, w.sat_dirs[static_cast<std::size_t>(s)]);
      // Every blocked satellite gets a sweep; pad to exactly 10 sweeps so all engines do the same work.
      if (r.outcome != RayOutcome::kLos || s >= kSats - (kNlosSats - swept)) {
        if (swept < kNlosSats) {
          const auto& ae = w.sat_azel[static_cast<std::size_t>(s)];
          benchmark::DoNotOptimize(search_reflector(m, w.map, a, Eigen::Matrix3d::Identity(), ae.first, ae.second));
          ++swept;
        }
      }
    }
    total_ms += ms_since(t0);
    ++n;
  }
  g_summary["grid"]["epoch_ms"] = total_ms / n;
}
BENCHMARK(BM_Grid_Epoch)->Unit(benchmark::kMillisecond);

// ---- nanoflann, rebuilt each epoch (the paper's method) ---------------------------------
struct Rebuilt {
  Cloud cloud;
  std::unique_ptr<StaticTree> tree;
  void build(const World& w) {
    w.fill_cloud(&cloud);
    tree = std::make_unique<StaticTree>(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
    tree->buildIndex();
  }
};
Rebuilt& rebuilt() {
  static Rebuilt r;
  return r;
}

void BM_KdRebuild_Build(benchmark::State& st) {
  World& w = world();
  double total_ms = 0;
  int n = 0;
  for (auto _ : st) {
    const auto t0 = Clock::now();
    rebuilt().build(w);
    total_ms += ms_since(t0);
    ++n;
  }
  Rebuilt& r = rebuilt();
  g_summary["nanoflann_rebuild"]["insert_evict_ms"] = total_ms / n;  // its "update" is the rebuild
  g_summary["nanoflann_rebuild"]["memory_mb"] =
      (static_cast<double>(r.cloud.pts.capacity() * sizeof(r.cloud.pts[0])) + static_cast<double>(r.tree->usedMemory(*r.tree))) / 1048576.0;
  st.counters["points"] = static_cast<double>(r.cloud.pts.size());
}
BENCHMARK(BM_KdRebuild_Build)->Iterations(2)->Unit(benchmark::kMillisecond);

template <class Tree>
void kd_los(benchmark::State& st, const Tree& tree, const char* engine) {
  World& w = world();
  const Eigen::Vector3d a = w.antenna();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> az(0.0, 2 * kPiD), el(deg(5), deg(85));
  std::vector<Eigen::Vector3d> dirs;
  for (int i = 0; i < 200; ++i) dirs.push_back(enu_dir(az(rng), el(rng)));
  double total_ms = 0;
  std::size_t rays = 0, nlos = 0;
  const KdParams kp;
  const double top = w.top_z();
  for (auto _ : st) {
    const auto t0 = Clock::now();
    for (const auto& d : dirs) nlos += kd_march(tree, top, a, d, kp) >= 0.0;
    total_ms += ms_since(t0);
    rays += dirs.size();
  }
  g_summary[engine]["los_us"] = 1000.0 * total_ms / static_cast<double>(rays);
  st.counters["nlos_fraction"] = static_cast<double>(nlos) / static_cast<double>(rays);
}

template <class Tree>
void kd_sweep_bm(benchmark::State& st, const Tree& tree, const char* engine) {
  World& w = world();
  const Eigen::Vector3d a = w.antenna();
  double total_ms = 0;
  int n = 0;
  const double top = w.top_z();
  for (auto _ : st) {
    const auto& ae = w.sat_azel[static_cast<std::size_t>(n % kSats)];
    double delay = 0;
    const auto t0 = Clock::now();
    benchmark::DoNotOptimize(kd_sweep(tree, top, a, ae.first, ae.second, KdParams(), &delay));
    total_ms += ms_since(t0);
    ++n;
  }
  g_summary[engine]["sweep_ms"] = total_ms / n;
}

template <class Tree>
double kd_epoch_queries_ms(const Tree& tree) {
  World& w = world();
  const Eigen::Vector3d a = w.antenna();
  const double top = w.top_z();
  const auto t0 = Clock::now();
  int swept = 0;
  for (int s = 0; s < kSats; ++s) {
    const bool blocked = kd_march(tree, top, a, w.sat_dirs[static_cast<std::size_t>(s)], KdParams()) >= 0.0;
    if ((blocked || s >= kSats - (kNlosSats - swept)) && swept < kNlosSats) {
      double delay = 0;
      const auto& ae = w.sat_azel[static_cast<std::size_t>(s)];
      benchmark::DoNotOptimize(kd_sweep(tree, top, a, ae.first, ae.second, KdParams(), &delay));
      ++swept;
    }
  }
  return ms_since(t0);
}

void BM_KdRebuild_Los(benchmark::State& st) { kd_los(st, *rebuilt().tree, "nanoflann_rebuild"); }
BENCHMARK(BM_KdRebuild_Los)->Iterations(3)->Unit(benchmark::kMillisecond);
void BM_KdRebuild_Sweep(benchmark::State& st) { kd_sweep_bm(st, *rebuilt().tree, "nanoflann_rebuild"); }
BENCHMARK(BM_KdRebuild_Sweep)->Iterations(5)->Unit(benchmark::kMillisecond);
void BM_KdRebuild_Epoch(benchmark::State& st) {
  World& w = world();
  double total_ms = 0;
  int n = 0;
  for (auto _ : st) {
    const auto t0 = Clock::now();
    rebuilt().build(w);  // the paper transforms the SWM into a kd-tree every epoch (Alg. 2 step 1)
    total_ms += ms_since(t0);
    total_ms += kd_epoch_queries_ms(*rebuilt().tree);
    ++n;
  }
  g_summary["nanoflann_rebuild"]["epoch_ms"] = total_ms / n;
}
BENCHMARK(BM_KdRebuild_Epoch)->Iterations(1)->Unit(benchmark::kMillisecond);

// ---- nanoflann dynamic (incremental) index ----------------------------------------
struct Dynamic {
  Cloud cloud;  // grows: removed points stay in the dataset (nanoflann's design)
  std::unique_ptr<DynamicTree> tree;
  std::vector<std::pair<std::size_t, std::size_t>> frame_ranges;  // [begin, end) per window frame
  std::size_t live = 0;
  void add_frame(const World& w, std::uint32_t ring_index) {
    const std::size_t b = cloud.pts.size();
    w.append_frame_points(ring_index, &cloud);
    if (cloud.pts.size() > b) tree->addPoints(static_cast<unsigned>(b), static_cast<unsigned>(cloud.pts.size() - 1));
    frame_ranges.emplace_back(b, cloud.pts.size());
    live += cloud.pts.size() - b;
  }
  void evict_frame() {
    const auto r = frame_ranges.front();
    for (std::size_t i = r.first; i < r.second; ++i) tree->removePoint(i);
    live -= r.second - r.first;
    frame_ranges.erase(frame_ranges.begin());
  }
  double memory_mb() const {
    double bytes = static_cast<double>(cloud.pts.capacity() * sizeof(cloud.pts[0]));
    for (const auto& idx : tree->getAllIndices()) bytes += static_cast<double>(idx.pool.usedMemory + idx.pool.wastedMemory + idx.vAcc.capacity() * sizeof(std::size_t));
    bytes += static_cast<double>(cloud.pts.size()) * (sizeof(int) + 48.0);  // treeIndex + removed-set nodes (estimate)
    return bytes / 1048576.0;
  }
};
Dynamic& dynamic_index() {
  static Dynamic d;
  return d;
}

void BM_KdDynamic_InsertEvict(benchmark::State& st) {
  World& w = world();
  Dynamic& d = dynamic_index();
  if (!d.tree) {
    d.cloud.pts.reserve(std::size_t{w.window_points()} * 3);
    d.tree = std::make_unique<DynamicTree>(3, d.cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10), 1u << 26);
    for (std::uint32_t i = 0; i < w.map.ring().size(); ++i) d.add_frame(w, i);
  }
  // Steady state: the grid moves on one frame; the dynamic index follows.
  double total_ms = 0;
  int n = 0;
  for (auto _ : st) {
    if (w.next_frame >= static_cast<int>(w.frames.size())) break;
    st.PauseTiming();
    w.insert_next();
    st.ResumeTiming();
    const auto t0 = Clock::now();
    d.evict_frame();
    d.add_frame(w, w.map.ring().size() - 1);
    total_ms += ms_since(t0);
    ++n;
  }
  if (n > 0) g_summary["nanoflann_dynamic"]["insert_evict_ms"] = total_ms / n;
  g_summary["nanoflann_dynamic"]["memory_mb"] = d.memory_mb();
}
BENCHMARK(BM_KdDynamic_InsertEvict)->Iterations(10)->Unit(benchmark::kMillisecond);
void BM_KdDynamic_Los(benchmark::State& st) { kd_los(st, *dynamic_index().tree, "nanoflann_dynamic"); }
BENCHMARK(BM_KdDynamic_Los)->Iterations(2)->Unit(benchmark::kMillisecond);
void BM_KdDynamic_Sweep(benchmark::State& st) { kd_sweep_bm(st, *dynamic_index().tree, "nanoflann_dynamic"); }
BENCHMARK(BM_KdDynamic_Sweep)->Iterations(3)->Unit(benchmark::kMillisecond);
void BM_KdDynamic_Epoch(benchmark::State& st) {
  double total_ms = 0;
  int n = 0;
  for (auto _ : st) {
    total_ms += kd_epoch_queries_ms(*dynamic_index().tree) + g_summary["nanoflann_dynamic"]["insert_evict_ms"] * 10.0;
    ++n;
  }
  g_summary["nanoflann_dynamic"]["epoch_ms"] = total_ms / n;
}
BENCHMARK(BM_KdDynamic_Epoch)->Iterations(1)->Unit(benchmark::kMillisecond);


void write_summary(const std::string& path) {
  World& w = world();
  g_summary["grid"]["memory_mb"] = static_cast<double>(Storage::bytes()) / 1048576.0;
  FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) {
    std::fprintf(stderr, "bench_map: cannot write %s\n", path.c_str());
    return;
  }
  std::fprintf(f, "{\n");
  bool first_engine = true;
  for (const auto& [engine, vals] : g_summary) {
    std::fprintf(f, "%s  \"%s\": {", first_engine ? "" : ",\n", engine.c_str());
    first_engine = false;
    for (const auto& [k, v] : vals) std::fprintf(f, "\"%s\": %.6g, ", k.c_str(), v);
    std::fprintf(f, "\"points\": %zu, \"frames\": %u, \"scene\": \"%s\"}", w.window_points(), w.map.ring().size(),
                 w.scene_id.c_str());
  }
  // Grid figure / peer figure, same run: < 1 means the grid is faster (smaller).
  const char* keys[] = {"epoch_ms", "los_us", "sweep_ms", "insert_evict_ms", "memory_mb"};
  for (const char* peer : {"nanoflann_rebuild", "nanoflann_dynamic"}) {
    std::fprintf(f, ",\n  \"ratios_vs_%s\": {", peer);
    bool first = true;
    for (const char* k : keys) {
      const double g = g_summary["grid"][k], r = g_summary[peer][k];
      if (r > 0) {
        std::fprintf(f, "%s\"%s\": %.6g", first ? "" : ", ", k, g / r);
        first = false;
      }
    }
    std::fprintf(f, "}");
  }
  std::fprintf(f, ",\n  \"raw_points_inserted\": %zu, \"grid_voxels\": %u, \"grid_slots\": %u, \"grid_longest_probe\": %u\n}\n",
               w.raw_points, w.map.grid().stats().occupied_voxels, w.map.grid().capacity(), w.map.grid().stats().longest_probe);
  std::fclose(f);
  std::fprintf(stderr, "bench_map: summary written to %s\n", path.c_str());
}

}  // namespace
}  // namespace skyray::test

int main(int argc, char** argv) {
  std::string summary = "summary_map.json";
  if (const char* e = std::getenv("SKYRAY_BENCH_SUMMARY"); e != nullptr && e[0] != '\0') summary = e;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--summary=", 10) == 0) {
      summary = argv[i] + 10;
    } else {
      args.push_back(argv[i]);
    }
  }
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  skyray::test::write_summary(summary);
  return 0;
}
