// Amanatides & Woo (1987) voxel traversal: visits every voxel a ray passes,
// in order, with O(1) work per voxel and no recursion. Shared by the exact
// march (Alg. 2 variant) and free-space carving.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/always_inline.hpp"
#include "core/map/voxel_key.hpp"

namespace skyray {

/// The traversal's state is scalar members, each written by name, never an
/// array written at [axis]: with `k[a] += step[a]` gcc kept the whole DDA on
/// the stack, and the next voxel key was read back as one 8-byte load of
/// k[0..1] right after a 4-byte store into it, a store-forwarding failure on
/// every step (perf, session 24: the carving loop's hottest instruction). Named
/// scalars stay in registers; the choice of axis is the same arithmetic.
struct VoxelDda {
  std::int32_t kx = 0, ky = 0, kz = 0;  ///< current voxel
  double t_m = 0.0;                     ///< distance along the ray where the current voxel was entered [m]
  double tmx = 0.0, tmy = 0.0, tmz = 0.0;  ///< distance to the next face per axis (t_max) [m]
  double tdx = 0.0, tdy = 0.0, tdz = 0.0;  ///< distance between faces per axis (t_delta) [m]
  int sx = 0, sy = 0, sz = 0;              ///< step per axis: -1, 0 or +1
  double ivx = 0.0, ivy = 0.0, ivz = 0.0;  ///< 1 / dir per axis (0 where dir is 0: never used there)

  VoxelKey key() const { return VoxelKey{kx, ky, kz}; }
  /// t_max of axis a (0 x, 1 y, 2 z), for tests and entry_m.
  double t_max(int a) const { return a == 0 ? tmx : (a == 1 ? tmy : tmz); }

  /// Starts at distance t0_m along origin + t * dir (dir unit, finite).
  SKYRAY_ALWAYS_INLINE void init(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t0_m,
                                 double voxel_m) {
    init_axis(dir.x(), voxel_m, &sx, &tdx, &tmx, &ivx);
    init_axis(dir.y(), voxel_m, &sy, &tdy, &tmy, &ivy);
    init_axis(dir.z(), voxel_m, &sz, &tdz, &tmz, &ivz);
    restart(origin, dir, t0_m, voxel_m);
  }

  /// init() at another distance along the same ray (same dir and voxel_m, after
  /// an init()): step and t_delta depend on those alone and are kept; the voxel
  /// and the next boundaries are computed as init() computes them (an empty-brick
  /// skip restarts thousands of times per frame of carving: no division here,
  /// the face distances are multiplied by the inverse direction of init()).
  SKYRAY_ALWAYS_INLINE void restart(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t0_m,
                                    double voxel_m) {
    const double inv = 1.0 / voxel_m;
    const Eigen::Vector3d p = origin + t0_m * dir;
    t_m = t0_m;
    restart_axis(p.x(), ivx, t0_m, voxel_m, inv, sx, &kx, &tmx);
    restart_axis(p.y(), ivy, t0_m, voxel_m, inv, sy, &ky, &tmy);
    restart_axis(p.z(), ivz, t0_m, voxel_m, inv, sz, &kz, &tmz);
  }

  /// Distance along the ray (origin + t dir, as given to init) at which it
  /// leaves the cube of edge size_m whose low corner is c * size_m
  /// (a brick: the empty-brick skips). The slab method in scalars, with the
  /// inverse direction: through Eigen lo/hi vectors the corner went to the
  /// stack as two 8-byte stores and came back as one 16-byte load, a
  /// store-forwarding failure per skip, and its divisions (and the restart's)
  /// were most of what was left of a skip (perf, session 24).
  SKYRAY_ALWAYS_INLINE double cube_exit_m(const Eigen::Vector3d& origin, const VoxelKey& c, double size_m) const {
    int axis = 0;
    return cube_exit_axis_m(origin, c, size_m, &axis);
  }
  /// cube_exit_m, and the axis the ray leaves by (the lowest on a tie): a walk
  /// at cube scale goes on into the neighbour along that axis.
  SKYRAY_ALWAYS_INLINE double cube_exit_axis_m(const Eigen::Vector3d& origin, const VoxelKey& c, double size_m,
                                               int* axis) const {
    const double tx = face_m(origin.x(), c.x * size_m, size_m, sx, ivx);
    const double ty = face_m(origin.y(), c.y * size_m, size_m, sy, ivy);
    const double tz = face_m(origin.z(), c.z * size_m, size_m, sz, ivz);
    double t = tx;
    *axis = 0;
    if (ty < t) {
      t = ty;
      *axis = 1;
    }
    if (tz < t) {
      t = tz;
      *axis = 2;
    }
    return t;
  }

  /// Where the ray entered the current voxel (the last boundary crossed at or
  /// before t_m): after a restart inside a voxel, the distance a continuous
  /// traversal would report for it.
  double entry_m() const {
    double e = -std::numeric_limits<double>::infinity();
    if (sx != 0 && tmx - tdx > e) e = tmx - tdx;
    if (sy != 0 && tmy - tdy > e) e = tmy - tdy;
    if (sz != 0 && tmz - tdz > e) e = tmz - tdz;
    return e;
  }

  /// Steps into the next voxel: along the axis whose boundary is nearest (the
  /// lowest axis on a tie). The axis comes from a min and flags, not if/else
  /// (gcc keeps `?:` on these as jumps): which axis comes next is data-dependent,
  /// and as branches it was the carving beams' most mispredicted code. Carving
  /// over the 10 s medium drive: 6.94 M -> 4.50 M mispredicted branches
  /// (callgrind's branch model) for 9 % more instructions. Returns the axis.
  SKYRAY_ALWAYS_INLINE int next() {
    const int c10 = static_cast<int>(tmy < tmx);
    const double t01 = std::min(tmx, tmy);  // tmy < tmx ? tmy : tmx
    const int c2 = static_cast<int>(tmz < t01);
    const int a = 2 * c2 + (1 - c2) * c10;
    t_m = c2 != 0 ? tmz : t01;
    const bool s0 = a == 0, s1 = a == 1, s2 = a == 2;
    tmx = s0 ? tmx + tdx : tmx;
    tmy = s1 ? tmy + tdy : tmy;
    tmz = s2 ? tmz + tdz : tmz;
    kx += s0 ? sx : 0;
    ky += s1 ? sy : 0;
    kz += s2 ? sz : 0;
    return a;
  }

  /// next(), and whether the step left the block of 2^shift voxels per axis
  /// (a brick) the traversal was in: only the stepped axis changed (the others
  /// XOR to 0), and its old and new index differ above the low bits (arithmetic
  /// shift, so -1 and 0 lie in different blocks, as with >> elsewhere).
  SKYRAY_ALWAYS_INLINE bool next_crosses_brick(int shift) {
    const std::int32_t x0 = kx, y0 = ky, z0 = kz;
    next();
    return (((kx ^ x0) | (ky ^ y0) | (kz ^ z0)) >> shift) != 0;
  }

 private:
  /// Distance to the face of the cell [lo, lo + size_m) the ray leaves by along one axis (infinite without a step).
  static double face_m(double o, double lo, double size_m, int step, double inv_d) {
    if (step == 0) return std::numeric_limits<double>::infinity();
    return ((step > 0 ? lo + size_m : lo) - o) * inv_d;
  }
  static void init_axis(double d, double voxel_m, int* step, double* t_delta, double* t_max, double* inv_d) {
    if (d > 0.0) {
      *step = 1;
      *t_delta = voxel_m / d;
      *inv_d = 1.0 / d;
    } else if (d < 0.0) {
      *step = -1;
      *t_delta = -voxel_m / d;
      *inv_d = 1.0 / d;
    } else {
      *step = 0;
      *t_max = std::numeric_limits<double>::infinity();
      *t_delta = std::numeric_limits<double>::infinity();
      *inv_d = 0.0;
    }
  }
  static void restart_axis(double p, double inv_d, double t0_m, double voxel_m, double inv, int step, std::int32_t* k,
                           double* t_max) {
    *k = voxel_index(p, inv);
    if (step > 0) {
      *t_max = t0_m + ((*k + 1) * voxel_m - p) * inv_d;
    } else if (step < 0) {
      *t_max = t0_m + (*k * voxel_m - p) * inv_d;
    }  // step 0: t_max stays infinite
  }
};

}  // namespace skyray
