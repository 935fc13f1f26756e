// VoxelDda (core/map/voxel_dda.hpp), the exact traversal of the DDA march and
// of the carving beams, checked against geometry instead of against itself
// (test_map_march_reference's DDA reference walks the same VoxelDda): every
// step crosses exactly one voxel face, the nearest one ahead, and the ray's
// point just past the reported crossing lies in the voxel the traversal entered;
// a restart equals a fresh init bit for bit, and next_crosses_brick() tells brick changes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "core/map/voxel_dda.hpp"
#include "core/map/voxel_grid.hpp"

namespace skyray {
namespace {

/// The slab method on Eigen vectors with divisions, as the empty-brick skips
/// computed it before VoxelDda::cube_exit_m.
double box_exit_reference_m(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, const Eigen::Vector3d& lo,
                            const Eigen::Vector3d& hi) {
  double t_exit = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (dir[a] > 0.0) t_exit = std::fmin(t_exit, (hi[a] - origin[a]) / dir[a]);
    else if (dir[a] < 0.0) t_exit = std::fmin(t_exit, (lo[a] - origin[a]) / dir[a]);
  }
  return t_exit;
}

TEST(VoxelDda, EachStepCrossesTheNearestFaceIntoTheVoxelTheRayEnters) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(-20.0, 20.0), comp(-1.0, 1.0);
  const double v = 0.5;
  int axis_changes[3] = {0, 0, 0};
  for (int ray = 0; ray < 2000; ++ray) {
    const Eigen::Vector3d o(pos(rng), pos(rng), pos(rng));
    Eigen::Vector3d u(comp(rng), comp(rng), comp(rng));
    if (ray % 10 == 0) u.z() = 0.0;  // axis-parallel components: that axis never steps
    if (u.norm() < 1e-3) continue;
    u.normalize();
    VoxelDda dda;
    dda.init(o, u, 0.3, v);
    double t_prev = dda.t_m;
    for (int s = 0; s < 300; ++s) {
      const VoxelKey before = dda.key();
      const double nearest = std::fmin(dda.t_max(0), std::fmin(dda.t_max(1), dda.t_max(2)));
      dda.next();
      ASSERT_EQ(dda.t_m, nearest) << "ray " << ray << " step " << s;
      ASSERT_GE(dda.t_m, t_prev);
      t_prev = dda.t_m;
      const int dx = dda.kx - before.x, dy = dda.ky - before.y, dz = dda.kz - before.z;
      ASSERT_EQ(std::abs(dx) + std::abs(dy) + std::abs(dz), 1) << "ray " << ray << " step " << s;
      axis_changes[dx != 0 ? 0 : (dy != 0 ? 1 : 2)] += 1;
      if (u.z() == 0.0) {
        ASSERT_EQ(dz, 0);
      }
      // Just past the crossing the ray is inside the new voxel (skip the rare
      // steps where another face lies within the probe distance: an edge or a corner).
      const double next_face = std::fmin(dda.t_max(0), std::fmin(dda.t_max(1), dda.t_max(2)));
      if (next_face - dda.t_m < 2e-6) continue;
      const Eigen::Vector3d p = o + (dda.t_m + 1e-6) * u;
      ASSERT_EQ(voxel_index(p.x(), 1.0 / v), dda.kx) << "ray " << ray << " step " << s;
      ASSERT_EQ(voxel_index(p.y(), 1.0 / v), dda.ky) << "ray " << ray << " step " << s;
      ASSERT_EQ(voxel_index(p.z(), 1.0 / v), dda.kz) << "ray " << ray << " step " << s;
    }
  }
  // All three axes were stepped along many times (the test covers each branch of the choice).
  for (int a = 0; a < 3; ++a) EXPECT_GT(axis_changes[a], 10000) << "axis " << a;
}

TEST(VoxelDda, TiesGoToTheLowestAxis) {
  // Along the diagonal from a voxel corner all three faces are equally near.
  VoxelDda dda;
  const Eigen::Vector3d u = Eigen::Vector3d(1.0, 1.0, 1.0).normalized();
  dda.init(Eigen::Vector3d(0.25, 0.25, 0.25), u, 0.0, 0.5);
  ASSERT_EQ(dda.t_max(0), dda.t_max(1));
  ASSERT_EQ(dda.t_max(1), dda.t_max(2));
  dda.next();
  EXPECT_EQ(dda.kx, 1);
  EXPECT_EQ(dda.ky, 0);
  EXPECT_EQ(dda.kz, 0);
  dda.next();  // y and z still tie: y first
  EXPECT_EQ(dda.ky, 1);
  EXPECT_EQ(dda.kz, 0);
}

TEST(VoxelDda, RestartEqualsInitBitForBit) {
  // The empty-brick skips restart a traversal further along the same ray; the
  // restart keeps step and t_delta and must leave exactly what init() would.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> c(-60.0, 60.0), d(-1.0, 1.0), t(0.0, 90.0);
  for (int ray = 0; ray < 20000; ++ray) {
    const Eigen::Vector3d o(c(rng), c(rng), 0.1 * c(rng));
    Eigen::Vector3d u(d(rng), d(rng), ray % 7 == 0 ? 0.0 : d(rng));  // some rays level: a zero component
    if (u.norm() < 1e-3) continue;
    u.normalize();
    VoxelDda a, b;
    a.init(o, u, 0.0, 0.5);
    for (int s = 0; s < ray % 13; ++s) a.next();
    const double t0 = t(rng);
    a.restart(o, u, t0, 0.5);
    b.init(o, u, t0, 0.5);
    ASSERT_TRUE(a.key() == b.key()) << "ray " << ray;
    for (int ax = 0; ax < 3; ++ax) ASSERT_EQ(a.t_max(ax), b.t_max(ax)) << "ray " << ray;
    ASSERT_EQ(a.tdx, b.tdx) << "ray " << ray;
    ASSERT_EQ(a.tdy, b.tdy) << "ray " << ray;
    ASSERT_EQ(a.tdz, b.tdz) << "ray " << ray;
    ASSERT_EQ(a.sx, b.sx) << "ray " << ray;
    ASSERT_EQ(a.sy, b.sy) << "ray " << ray;
    ASSERT_EQ(a.sz, b.sz) << "ray " << ray;
    ASSERT_EQ(a.t_m, b.t_m);
  }
}

TEST(VoxelDda, CubeExitIsTheSlabMethodsExitOfTheBrick) {
  // The skips leave a brick where cube_exit_m says (with the traversal's
  // inverse direction: a multiply per axis, not a division). Against the slab
  // method with divisions: within rounding, and the ray just past the exit is
  // outside the brick. Rays from inside and outside the brick, with
  // axis-parallel components (no exit along that axis).
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> c(-40.0, 40.0), d(-1.0, 1.0);
  std::uniform_int_distribution<int> b(-12, 12);
  const double brick_m = 4.0;
  int finite_exits = 0, left_inside_brick = 0;
  for (int ray = 0; ray < 20000; ++ray) {
    Eigen::Vector3d u(d(rng), ray % 5 == 0 ? 0.0 : d(rng), ray % 7 == 0 ? 0.0 : d(rng));
    if (u.norm() < 1e-3) continue;
    u.normalize();
    const Eigen::Vector3d o(c(rng), c(rng), c(rng));
    const VoxelKey k{b(rng), b(rng), b(rng)};
    VoxelDda dda;
    dda.init(o, u, 0.0, 0.5);
    const Eigen::Vector3d lo(k.x * brick_m, k.y * brick_m, k.z * brick_m);
    const Eigen::Vector3d hi = lo + Eigen::Vector3d::Constant(brick_m);
    const double want = box_exit_reference_m(o, u, lo, hi);
    const double got = dda.cube_exit_m(o, k, brick_m);
    ASSERT_NEAR(got, want, 1e-12 * (std::fabs(want) + 1.0)) << "ray " << ray;
    if (!std::isfinite(got)) continue;
    ++finite_exits;
    const Eigen::Vector3d past = o + (got + 1e-6) * u;
    const bool inside = (past.array() >= lo.array()).all() && (past.array() < hi.array()).all();
    left_inside_brick += inside ? 1 : 0;
  }
  EXPECT_GT(finite_exits, 19000);
  EXPECT_EQ(left_inside_brick, 0);
}

TEST(VoxelDda, NextCrossesBrickExactlyWhenTheBrickOfTheKeyChanges) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> c(-30.0, 30.0), d(-1.0, 1.0);
  int crossings = 0;
  for (int ray = 0; ray < 500; ++ray) {
    Eigen::Vector3d u(d(rng), d(rng), d(rng));
    if (u.norm() < 1e-3) continue;
    u.normalize();
    VoxelDda dda;
    dda.init(Eigen::Vector3d(c(rng), c(rng), c(rng)), u, 0.0, 0.5);  // crosses 0: negative indices too
    for (int s = 0; s < 300; ++s) {
      const VoxelKey before = brick_of(dda.key());
      const bool crossed = dda.next_crosses_brick(kBrickShift);
      ASSERT_EQ(crossed, !(brick_of(dda.key()) == before)) << "ray " << ray << " step " << s;
      crossings += crossed ? 1 : 0;
    }
  }
  EXPECT_GT(crossings, 10000);
}

}  // namespace
}  // namespace skyray
