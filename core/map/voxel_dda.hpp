// Amanatides & Woo (1987) voxel traversal: visits every voxel a ray passes,
// in order, with O(1) work per voxel and no recursion. Shared by the exact
// march (Alg. 2 variant) and free-space carving.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/map/voxel_key.hpp"

namespace skyray {

struct VoxelDda {
  /// Current voxel, per axis (indexed: a step adds to the axis it chose).
  std::int32_t k[3] = {0, 0, 0};
  double t_m = 0.0;          ///< distance along the ray where the current voxel was entered [m]
  double t_max[3] = {0, 0, 0};
  double t_delta[3] = {0, 0, 0};
  int step[3] = {0, 0, 0};

  VoxelKey key() const { return VoxelKey{k[0], k[1], k[2]}; }

  /// Starts at distance t0_m along origin + t * dir (dir unit, finite).
  void init(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t0_m, double voxel_m) {
    for (int a = 0; a < 3; ++a) {
      const double d = dir[a];
      if (d > 0.0) {
        step[a] = 1;
        t_delta[a] = voxel_m / d;
      } else if (d < 0.0) {
        step[a] = -1;
        t_delta[a] = -voxel_m / d;
      } else {
        step[a] = 0;
        t_max[a] = std::numeric_limits<double>::infinity();
        t_delta[a] = std::numeric_limits<double>::infinity();
      }
    }
    restart(origin, dir, t0_m, voxel_m);
  }

  /// init() at another distance along the same ray (same dir and voxel_m, after
  /// an init()): step and t_delta depend on those alone and are kept; the voxel
  /// and the next boundaries are computed as init() computes them (an empty-brick
  /// skip restarts thousands of times per frame of carving; three divisions fewer each).
  void restart(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t0_m, double voxel_m) {
    const double inv = 1.0 / voxel_m;
    const Eigen::Vector3d p = origin + t0_m * dir;
    t_m = t0_m;
    for (int a = 0; a < 3; ++a) {
      k[a] = voxel_index(p[a], inv);
      if (step[a] > 0) {
        t_max[a] = t0_m + ((k[a] + 1) * voxel_m - p[a]) / dir[a];
      } else if (step[a] < 0) {
        t_max[a] = t0_m + (k[a] * voxel_m - p[a]) / dir[a];
      }  // step 0: t_max stays infinite
    }
  }

  /// Where the ray entered the current voxel (the last boundary crossed at or
  /// before t_m): after a restart inside a voxel, the distance a continuous
  /// traversal would report for it.
  double entry_m() const {
    double e = -std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      if (step[a] != 0 && t_max[a] - t_delta[a] > e) e = t_max[a] - t_delta[a];
    }
    return e;
  }

  /// Steps into the next voxel: along the axis whose boundary is nearest (the
  /// lowest axis on a tie). The axis comes from a min and flags, not if/else
  /// (gcc keeps `?:` on these as jumps): which axis comes next is data-dependent,
  /// and as branches it was the carving beams' most mispredicted code. Carving
  /// over the 10 s medium drive: 6.94 M -> 4.50 M mispredicted branches
  /// (callgrind's branch model) for 9 % more instructions. Returns the axis.
  int next() {
    const int c10 = static_cast<int>(t_max[1] < t_max[0]);
    const double t01 = std::min(t_max[0], t_max[1]);  // t_max[1] < t_max[0] ? t_max[1] : t_max[0]
    const int c2 = static_cast<int>(t_max[2] < t01);
    const int a = 2 * c2 + (1 - c2) * c10;
    t_m = t_max[a];
    t_max[a] += t_delta[a];
    k[a] += step[a];
    return a;
  }

  /// next(), and whether the step left the block of 2^shift voxels per axis
  /// (a brick) the traversal was in: only the stepped axis changed, and its old
  /// and new index differ above the low bits (arithmetic shift, so -1 and 0 lie
  /// in different blocks, as with >> elsewhere).
  bool next_crosses_brick(int shift) {
    const int a = next();
    return ((k[a] ^ (k[a] - step[a])) >> shift) != 0;
  }
};

/// Distance along the ray at which it leaves the axis-aligned box [lo, hi) (slab method).
inline double ray_box_exit_m(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, const Eigen::Vector3d& lo,
                             const Eigen::Vector3d& hi) {
  double t_exit = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (dir[a] > 0.0) {
      const double t = (hi[a] - origin[a]) / dir[a];
      t_exit = t < t_exit ? t : t_exit;
    } else if (dir[a] < 0.0) {
      const double t = (lo[a] - origin[a]) / dir[a];
      t_exit = t < t_exit ? t : t_exit;
    }
  }
  return t_exit;
}

}  // namespace skyray
