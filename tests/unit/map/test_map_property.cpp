// Done-when 2: thousands of random insert/evict steps keep the incremental
// grid equal to a grid rebuilt from scratch (std::map, test code) from the
// last N_sw frames' filtered points, computed independently here; and each
// window frame's voxel records are exactly those points per voxel.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <random>
#include <tuple>
#include <vector>

#include "tests/unit/map/map_fixture.hpp"

namespace skyray::test {
namespace {

struct Cell {
  std::uint64_t count = 0;
  std::int64_t sum[3] = {0, 0, 0};
};
using Key = std::tuple<std::int32_t, std::int32_t, std::int32_t>;

struct ExpectedFrame {
  Eigen::Vector3d t;
  std::vector<PackedPoint> pts;
};

Key key_of_point(const Eigen::Vector3d& origin, const PackedPoint& pp, double v) {
  const Eigen::Vector3d p = origin + 0.01 * Eigen::Vector3d(pp.x_cm, pp.y_cm, pp.z_cm);
  return Key{static_cast<std::int32_t>(std::floor(p.x() / v)), static_cast<std::int32_t>(std::floor(p.y() / v)),
             static_cast<std::int32_t>(std::floor(p.z() / v))};
}

/// Per voxel: count and offset sums of one frame's points.
void add_frame(const ExpectedFrame& f, double v, std::map<Key, Cell>* g) {
  for (const PackedPoint& pp : f.pts) {
    const Eigen::Vector3d p = f.t + 0.01 * Eigen::Vector3d(pp.x_cm, pp.y_cm, pp.z_cm);
    const Key k = key_of_point(f.t, pp, v);
    Cell& c = (*g)[k];
    ++c.count;
    c.sum[0] += std::lround((p.x() - std::get<0>(k) * v) * 100.0);
    c.sum[1] += std::lround((p.y() - std::get<1>(k) * v) * 100.0);
    c.sum[2] += std::lround((p.z() - std::get<2>(k) * v) * 100.0);
  }
}

std::map<Key, Cell> rebuild(const std::deque<ExpectedFrame>& window, double v) {
  std::map<Key, Cell> g;
  for (const ExpectedFrame& f : window) add_frame(f, v, &g);
  return g;
}

/// The records of window frame i summed per voxel.
std::map<Key, Cell> records_of(const SlidingWindowMap& map, std::uint32_t i) {
  std::map<Key, Cell> g;
  const FrameRecord& rec = map.ring().frame(i);
  for (const FrameVoxel& fv : map.ring().frame_voxels(i)) {
    const VoxelKey k = FrameRing::key_of(rec, fv);
    Cell& c = g[Key{k.x, k.y, k.z}];
    c.count += fv.count;
    for (int a = 0; a < 3; ++a) c.sum[a] += fv.sum_cm[a];
  }
  return g;
}

bool same_cells(const std::map<Key, Cell>& a, const std::map<Key, Cell>& b) {
  if (a.size() != b.size()) return false;
  for (auto ia = a.begin(), ib = b.begin(); ia != a.end(); ++ia, ++ib) {
    if (ia->first != ib->first || ia->second.count != ib->second.count) return false;
    for (int k = 0; k < 3; ++k)
      if (ia->second.sum[k] != ib->second.sum[k]) return false;
  }
  return true;
}

/// Compares the live table with the rebuilt one; returns the number of differences.
int compare(const SlidingWindowMap& map, const std::map<Key, Cell>& ref) {
  int diff = 0;
  std::size_t live = 0;
  std::int32_t top = INT32_MIN;
  for (const VoxelSlot& s : map.grid().slots()) {
    if (s.key == kEmptyVoxelWord) continue;
    ++live;
    const VoxelKey k = unpack_voxel_key(s.key);
    top = std::max(top, k.z);
    // The brick bitmask must mark every live voxel...
    if (!map.grid().voxel_occupied(k)) ++diff;
    const auto it = ref.find(Key{k.x, k.y, k.z});
    if (it == ref.end() || it->second.count != s.count || it->second.sum[0] != s.sum_cm[0] ||
        it->second.sum[1] != s.sum_cm[1] || it->second.sum[2] != s.sum_cm[2]) {
      ++diff;
    }
    // Every live slot must be reachable by lookup (backward-shift deletion kept the probe chains).
    if (map.grid().find(k) != &s) ++diff;
    // The brick's nibble mirrors the effective (carving-aware) count, saturated.
    const BrickSlot* b = map.grid().find_brick(k);
    const std::uint32_t eff = VoxelGrid::effective_count(s);
    if (b == nullptr || brick_nibble(*b, k) != std::min(eff, kNibbleSaturated)) ++diff;
  }
  if (live != ref.size() || live != map.grid().stats().occupied_voxels) ++diff;
  if (!ref.empty() && map.grid().top_z_index() != top) ++diff;
  // ... and no other: the bits set across all bricks equal the live voxels.
  std::size_t bits = 0;
  for (const VoxelSlot& s : map.grid().slots()) {
    if (s.key == kEmptyVoxelWord) continue;
    if (!map.grid().brick_occupied(unpack_voxel_key(s.key))) ++diff;  // torus cell (its column word)
  }
  for (const auto& [key, cell] : ref) {
    (void)cell;
    const VoxelKey k{std::get<0>(key), std::get<1>(key), std::get<2>(key)};
    for (int dz = -1; dz <= 1; dz += 2) {  // neighbours not in the window must read as empty
      const VoxelKey n{k.x, k.y, k.z + dz};
      if (map.grid().voxel_occupied(n) != (ref.count(Key{n.x, n.y, n.z}) == 1)) ++diff;
      const BrickSlot* nb = map.grid().find_brick(n);
      if (ref.count(Key{n.x, n.y, n.z}) == 0 && nb != nullptr && brick_nibble(*nb, n) != 0) ++diff;
    }
    ++bits;
  }
  if (bits != live) ++diff;
  // The per-column brick levels (the march's local-top exit) mirror the torus
  // cells the window's voxels occupy: every level bit set has a voxel, and
  // every voxel's level bit is set.
  std::vector<std::uint32_t> want_levels(kBrickDimX * kBrickDimY, 0u);
  for (const auto& [key, cell] : ref) {
    (void)cell;
    const VoxelKey k{std::get<0>(key), std::get<1>(key), std::get<2>(key)};
    const std::uint32_t col = VoxelGrid::brick_index(k) % (kBrickDimX * kBrickDimY);
    want_levels[col] |= 1u << (VoxelGrid::brick_index(k) / (kBrickDimX * kBrickDimY));
  }
  for (std::uint32_t by = 0; by < kBrickDimY; ++by)
    for (std::uint32_t bx = 0; bx < kBrickDimX; ++bx)
      if (map.grid().column_levels(static_cast<std::int32_t>(bx), static_cast<std::int32_t>(by)) !=
          want_levels[bx + kBrickDimX * by])
        ++diff;
  return diff;
}

TEST(MapProperty, IncrementalGridEqualsRebuildOverRandomSteps) {
  MapParams prm;
  prm.carving = true;
  prm.max_pose_jump_m = 40.0;
  constexpr std::uint32_t kFrames = 7, kPpf = 300;
  MapFixture<kFrames, kPpf, 2048> fx(prm);
  ASSERT_EQ(fx.status, Status::kOk);
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::deque<ExpectedFrame> window;
  Eigen::Vector3d pos(0, 0, 1.9);
  int steps_checked = 0, evictions = 0, truncations = 0, resets = 0;
  for (int step = 0; step < 3000; ++step) {
    const double action = 0.5 * (uni(rng) + 1.0);
    if (action < 0.15) {
      if (fx.map.evict_oldest()) {
        window.pop_front();
        ++evictions;
      } else {
        EXPECT_TRUE(window.empty());
      }
    } else {
      // Random frame: up to 1.5 x the slot, clustered points, some bad ones.
      const bool jump = action > 0.995;
      pos += jump ? Eigen::Vector3d(100, 0, 0) : Eigen::Vector3d(uni(rng), uni(rng), 0.05 * uni(rng));
      const Eigen::Quaterniond q(Eigen::AngleAxisd(3.0 * uni(rng), Eigen::Vector3d(0.1 * uni(rng), 0.1 * uni(rng), 1).normalized()));
      const auto n = static_cast<std::size_t>(std::floor((uni(rng) + 1.0) * 0.75 * kPpf));
      ScanFrame f;
      f.t = pos;
      f.q = q;
      const Eigen::Vector3d centre(15 * uni(rng), 15 * uni(rng), 3 * uni(rng));
      for (std::size_t i = 0; i < n; ++i) {
        Eigen::Vector3d p = centre + Eigen::Vector3d(3 * uni(rng), 3 * uni(rng), 3 * uni(rng));
        if (i % 97 == 5) p.x() = std::nan("");
        if (i % 89 == 7) p *= 50.0;  // beyond max range
        f.points.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
      }
      f.no_returns.push_back({0.f, 0.f, 1.f});
      const InsertReport rep = fx.insert(f);
      ASSERT_TRUE(rep.status == Status::kOk || rep.status == Status::kCapacityExceeded);
      if (rep.window_reset) { window.clear(); ++resets; }
      if (window.size() == kFrames) window.pop_front();
      // Independent expectation of what is stored.
      ExpectedFrame e;
      e.t = pos;
      const Eigen::Matrix3d r = q.normalized().toRotationMatrix();
      for (const LidarPoint& lp : f.points) {
        const Eigen::Vector3d l(lp.x_m, lp.y_m, lp.z_m);
        if (!l.allFinite()) continue;
        const double rr = l.norm();
        if (rr < prm.min_range_m || rr > prm.max_range_m) continue;
        if (l.x() >= prm.ego_min_x_m && l.x() <= prm.ego_max_x_m && l.y() >= prm.ego_min_y_m &&
            l.y() <= prm.ego_max_y_m && l.z() >= prm.ego_min_z_m && l.z() <= prm.ego_max_z_m)
          continue;
        if (l.z() < -prm.lidar_height_m + prm.ground_band_m) continue;
        if (e.pts.size() == kPpf) break;
        const Eigen::Vector3d m = r * l;
        e.pts.push_back({static_cast<std::int16_t>(std::lround(m.x() * 100)),
                         static_cast<std::int16_t>(std::lround(m.y() * 100)),
                         static_cast<std::int16_t>(std::lround(m.z() * 100))});
      }
      if (rep.truncated > 0) ++truncations;
      if (rep.refused_by_grid > 0) {
        // Full policy: a refused voxel's points are dropped whole. Keep the
        // expected points of the voxels the frame's records hold; the rest
        // must be exactly the refused count.
        const std::map<Key, Cell> held = records_of(fx.map, fx.map.ring().size() - 1);
        std::vector<PackedPoint> kept;
        for (const PackedPoint& pp : e.pts)
          if (held.count(key_of_point(e.t, pp, fx.map.voxel_size_m())) == 1) kept.push_back(pp);
        ASSERT_EQ(e.pts.size() - kept.size(), rep.refused_by_grid) << "step " << step;
        e.pts = kept;
      }
      ASSERT_EQ(rep.stored_points, e.pts.size()) << "step " << step;
      window.push_back(e);
    }
    ASSERT_EQ(fx.map.ring().size(), window.size()) << "step " << step;
    for (std::uint32_t i = 0; i < window.size(); ++i) {
      ASSERT_EQ((fx.map.ring().frame(i).origin_m - window[i].t).norm(), 0.0);
      ASSERT_EQ(fx.map.ring().frame(i).point_count, window[i].pts.size()) << "step " << step << " frame " << i;
      // The frame's records are its independently filtered points, per voxel.
      std::map<Key, Cell> want;
      add_frame(window[i], fx.map.voxel_size_m(), &want);
      ASSERT_TRUE(same_cells(records_of(fx.map, i), want)) << "step " << step << " frame " << i;
    }
    ASSERT_EQ(compare(fx.map, rebuild(window, fx.map.voxel_size_m())), 0) << "step " << step;
    ASSERT_EQ(fx.map.stats().inconsistencies, 0u);
    ++steps_checked;
  }
  EXPECT_EQ(steps_checked, 3000);
  EXPECT_GT(evictions, 100);
  EXPECT_GT(truncations, 100);
  EXPECT_GT(resets, 0);
  // The 2048-slot table at 85 % load must have hit the full policy at least once.
  EXPECT_GT(fx.map.stats().points_refused, 0u);
  EXPECT_LE(fx.map.grid().stats().longest_probe, prm.max_probe);
}

}  // namespace
}  // namespace skyray::test
