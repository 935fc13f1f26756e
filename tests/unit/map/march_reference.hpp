// The ray march of Alg. 2 read literally, for differential checks of the fast
// RayMarcher (tests/unit/map/test_map_march_reference.cpp, the map fuzzer):
// every block voxel of every step (or every voxel of the traversal) is read
// from the hash table, nothing is skipped, no brick structure is used.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/map/ray_marcher.hpp"
#include "core/map/voxel_dda.hpp"

namespace skyray::test {

/// Rule (b)'s column tests read literally: the road under the window frame
/// nearest to the column, the top's height above it, then every voxel from the
/// top down, one table read each, until the foot is reached or the gap is too long.
inline bool reference_may_continue_upward(const SlidingWindowMap& map, const MapParams& p, const VoxelKey& top) {
  const double v = p.voxel_size_m;
  const double cx = (top.x + 0.5) * v, cy = (top.y + 0.5) * v;
  double best = 1e300, farthest = 0.0, road_z = -map.params().lidar_height_m;
  for (std::uint32_t i = 0; i < map.ring().size(); ++i) {
    const Eigen::Vector3d& o = map.ring().frame(i).origin_m;
    const double d = std::hypot(o.x() - cx, o.y() - cy);
    if (d < best) {
      best = d;
      road_z = o.z() - map.params().lidar_height_m;
    }
    farthest = std::max(farthest, d);
  }
  if (p.unobserved_column_min_height_m > 0.0 && farthest >= p.unobserved_column_min_view_m &&
      (top.z + 1) * v <= road_z + p.unobserved_column_min_height_m)
    return false;
  if (!p.unobserved_requires_grounded_column) return true;
  if (map.ring().size() >= 2) {  // standing still: no grounded test
    const std::uint32_t newest = map.ring().size() - 1;
    const std::uint32_t back = p.grounded_column_travel_frames < newest ? newest - p.grounded_column_travel_frames : 0u;
    const Eigen::Vector3d d = map.ring().frame(newest).origin_m - map.ring().frame(back).origin_m;
    if (std::hypot(d.x(), d.y()) < p.grounded_column_min_travel_m) return true;
  } else if (p.grounded_column_min_travel_m > 0.0) {
    return true;
  }
  const std::int32_t foot = voxel_index(road_z + p.grounded_column_foot_m, 1.0 / v);
  std::int32_t last = top.z;
  for (std::int32_t z = top.z - 1; last > foot; --z) {
    if (last - z > static_cast<std::int32_t>(p.grounded_column_max_gap_voxels) + 1) return false;
    const VoxelSlot* s = map.grid().find(VoxelKey{top.x, top.y, z});
    if (s != nullptr && VoxelGrid::effective_count(*s) != 0) last = z;
  }
  return true;
}

/// Alg. 2 as in the paper, one table read per block voxel and step.
inline MarchResult reference_fixed(const SlidingWindowMap& map, const MapParams& p, const Eigen::Vector3d& o,
                            const Eigen::Vector3d& u, std::vector<std::uint16_t>* profile) {
  MarchResult r;
  const VoxelGrid& g = map.grid();
  const double v = p.voxel_size_m, inv = 1.0 / v;
  const int nb = p.neighbourhood == Neighbourhood::k3x3x3 ? 3 : 2;
  const double off = nb == 3 ? 1.0 : 0.5;
  const bool climbing = u.z() >= 0.0;
  // The top exit: 2 voxels above the highest occupied one (a block based there
  // reads nothing), plus the column depth when (b) looks above the top.
  const double top_z_m = (static_cast<double>(g.top_z_index()) + 2.0 +
                          (p.unobserved_outcome && climbing && p.unobserved_above_map_top
                               ? static_cast<double>(p.unobserved_column_depth)
                               : 0.0)) *
                         v;
  const auto n_steps = static_cast<std::uint32_t>(std::floor((p.max_distance_m - p.start_offset_m) / p.step_m)) + 1u;
  const std::uint32_t oldest = map.ring().size() > 0 ? map.ring().frame(0).seq : 0u;
  const double hz = std::sqrt(u.x() * u.x() + u.y() * u.y());  // (b) is not given closer than unobserved_min_distance_m
  r.distance_m = p.max_distance_m;
  for (std::uint32_t k = 0; k < n_steps; ++k) {
    const double d = p.start_offset_m + k * p.step_m;
    const Eigen::Vector3d pt = o + d * u;
    if (climbing && pt.z() > top_z_m) {
      r.left_top = true;
      r.distance_m = d;
      return r;
    }
    const VoxelKey b{voxel_index(pt.x() * inv - off, 1.0), voxel_index(pt.y() * inv - off, 1.0),
                     voxel_index(pt.z() * inv - off, 1.0)};
    std::uint32_t n = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int dz = 0; dz < nb; ++dz)
      for (int dy = 0; dy < nb; ++dy)
        for (int dx = 0; dx < nb; ++dx) {
          const VoxelKey q{b.x + dx, b.y + dy, b.z + dz};
          const VoxelSlot* s = g.find(q);
          if (s == nullptr || VoxelGrid::effective_count(*s) == 0) continue;
          n += VoxelGrid::effective_count(*s);
          sum += static_cast<double>(s->count) * Eigen::Vector3d(q.x * v, q.y * v, q.z * v) +
                 0.01 * Eigen::Vector3d(s->sum_cm[0], s->sum_cm[1], s->sum_cm[2]);
        }
    profile->push_back(static_cast<std::uint16_t>(std::min(n, 65535u)));
    if (n > p.count_threshold) {
      r.outcome = RayOutcome::kNlos;
      r.distance_m = d;
      r.blocking_count = n;
      r.blocking_point_m = sum / static_cast<double>(n);
      return r;
    }
    if (p.unobserved_outcome && climbing && d * hz >= p.unobserved_min_distance_m) {
      const VoxelKey here{voxel_index(pt.x(), inv), voxel_index(pt.y(), inv), voxel_index(pt.z(), inv)};
      const VoxelSlot* hs = g.find(here);
      if (hs != nullptr && VoxelGrid::effective_count(*hs) != 0) continue;
      for (std::uint32_t dd = 1; dd <= p.unobserved_column_depth; ++dd) {
        const VoxelSlot* s = g.find(VoxelKey{here.x, here.y, here.z - static_cast<std::int32_t>(dd)});
        if (s == nullptr) continue;
        if (VoxelGrid::effective_count(*s) == 0 && s->first_seq == kRetiredTransientSeq) continue;  // a mover's trail
        if (VoxelGrid::effective_count(*s) != 0 && (s->above_free_seq == 0 || s->above_free_seq < oldest) &&
            reference_may_continue_upward(map, p, VoxelKey{here.x, here.y, here.z - static_cast<std::int32_t>(dd)})) {
          r.outcome = RayOutcome::kLikelyBlocked;
          r.distance_m = d;
          r.blocking_point_m = pt;
          return r;
        }
        break;
      }
    }
  }
  return r;
}

/// Exact traversal, every voxel read from the table.
inline MarchResult reference_dda(const SlidingWindowMap& map, const MapParams& p, const Eigen::Vector3d& o,
                          const Eigen::Vector3d& u, std::vector<std::uint16_t>* profile) {
  MarchResult r;
  const VoxelGrid& g = map.grid();
  const double v = p.voxel_size_m;
  const bool climbing = u.z() >= 0.0;
  const std::uint32_t oldest = map.ring().size() > 0 ? map.ring().frame(0).seq : 0u;
  const double hz = std::sqrt(u.x() * u.x() + u.y() * u.y());  // (b) is not given closer than unobserved_min_distance_m
  VoxelDda dda;
  dda.init(o, u, p.start_offset_m, v);
  r.distance_m = p.max_distance_m;
  for (int it = 0; it < 100000 && dda.t_m <= p.max_distance_m; ++it, dda.next()) {
    if (climbing && dda.kz > g.top_z_index()) {
      r.left_top = true;
      r.distance_m = dda.t_m;
      return r;
    }
    const VoxelSlot* s = g.find(dda.key());
    const std::uint32_t c = s == nullptr ? 0u : VoxelGrid::effective_count(*s);
    // The fast march skips empty bricks without writing their voxels.
    if (g.find_brick(dda.key()) != nullptr) profile->push_back(static_cast<std::uint16_t>(std::min(c, 65535u)));
    if (c > p.dda_count_threshold) {
      r.outcome = RayOutcome::kNlos;
      r.distance_m = dda.t_m;
      r.blocking_count = c;
      r.blocking_point_m = Eigen::Vector3d(dda.kx * v, dda.ky * v, dda.kz * v) +
                           0.01 / c * Eigen::Vector3d(s->sum_cm[0], s->sum_cm[1], s->sum_cm[2]);
      return r;
    }
    if (p.unobserved_outcome && climbing && c == 0 && dda.t_m * hz >= p.unobserved_min_distance_m) {
      for (std::uint32_t dd = 1; dd <= p.unobserved_column_depth; ++dd) {
        const VoxelSlot* b = g.find(VoxelKey{dda.kx, dda.ky, dda.kz - static_cast<std::int32_t>(dd)});
        if (b == nullptr) continue;
        if (VoxelGrid::effective_count(*b) == 0 && b->first_seq == kRetiredTransientSeq) continue;  // a mover's trail
        if (VoxelGrid::effective_count(*b) != 0 && (b->above_free_seq == 0 || b->above_free_seq < oldest) &&
            reference_may_continue_upward(map, p, VoxelKey{dda.kx, dda.ky, dda.kz - static_cast<std::int32_t>(dd)})) {
          r.outcome = RayOutcome::kLikelyBlocked;
          r.distance_m = dda.t_m;
          r.blocking_point_m = o + dda.t_m * u;
          return r;
        }
        break;
      }
    }
  }
  return r;
}

}  // namespace skyray::test
