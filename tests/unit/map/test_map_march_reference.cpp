// The fast ray march (brick nibbles, brick cache, empty-brick skips, early
// exit at the map's top) must give exactly what Alg. 2 gives when every step
// reads every voxel of its block from the hash table (VoxelGrid::effective_count,
// no skipping): outcome, distance, count, blocking point and count profile, in
// both march modes and both stencils, on a carved street whose voxels hold
// far more than the nibbles' 15 points (so the saturated path is exercised).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/map/voxel_dda.hpp"
#include "tests/unit/map/map_fixture.hpp"
#include "tests/unit/map/march_reference.hpp"

namespace skyray::test {
namespace {

using Fx = MapFixture<30, 40000, (1u << 16)>;

/// A street with a bus that drives off (carved voxels), walls taller than the
/// LiDAR sees (unobserved columns), tree crowns that do not stand on the ground
/// (unobserved tops the grounded-column test of rule (b) refuses) and dense
/// near facades (counts > 15).
void build_street(Fx* fx) {
  Scene street = benchmark_street(3, 300.0);
  for (double y = -60.0; y < 60.0; y += 20.0) street.boxes.push_back({{4.0, y, 3.2}, {6.5, y + 4.0, 6.0}});
  BeamPattern bp;
  bp.az_step_deg = 0.5;
  for (int i = 0; i < 30; ++i) {
    const Eigen::Vector3d pos(-2.0, -15.0 + 1.0 * i, 1.9);
    Scene now = street.near(pos, 110.0);
    if (i < 10) now.boxes.push_back({{-4.25, pos.y() + 8.0, 0.0}, {-1.75, pos.y() + 20.0, 4.4}});
    fx->insert(scan(now, pos, deg(90), bp, 0.07 * i));
  }
}

TEST(MarchReference, FastMarchEqualsTableReadEveryStep) {
  Fx fx{MapParams()};
  ASSERT_EQ(fx.status, Status::kOk);
  build_street(&fx);
  std::uint32_t saturated = 0;
  for (const VoxelSlot& s : fx.map.grid().slots()) saturated += s.key != kEmptyVoxelWord && s.count >= 15;
  ASSERT_GT(saturated, 100u);

  std::mt19937 rng(17);
  std::uniform_real_distribution<double> az(0.0, 2 * kPiD), el(-20.0, 89.0);
  const Eigen::Vector3d a(-2.0, 14.0, 2.0);
  int blocked = 0, likely = 0, cases = 0, refused_floating = 0;
  int likely_above_top = 0;
  for (int variant = 0; variant < 10; ++variant) {
    MapParams q;
    q.unobserved_requires_grounded_column = variant != 6;
    q.march_mode = variant >= 4 && variant <= 6 ? MarchMode::kVoxelDda : MarchMode::kFixedStep;
    if (variant == 7) {
      // The reflector sweep of (d): a deep column walk, and on above the window's top.
      q.unobserved_column_depth = q.extended_wall_depth_voxels;
      q.unobserved_above_map_top = true;
    }
    if (variant >= 8) {
      // The reflector leg's clearance march (80 voxels, 10 brick levels), and the
      // deepest walk allowed (256 voxels: every level of the 32-level torus).
      q.unobserved_column_depth = variant == 8 ? q.clearance_column_depth_voxels : 256u;
      q.unobserved_above_map_top = true;
    }
    q.neighbourhood = variant % 2 == 1 ? Neighbourhood::k3x3x3 : Neighbourhood::k2x2x2;
    q.unobserved_outcome = variant != 2;
    if (variant == 3) q.count_threshold = 20;  // above the nibble range: needs the exact counts
    if (variant == 5) q.dda_count_threshold = 16;
    const RayMarcher m(fx.map, q);
    for (int i = 0; i < 1500; ++i) {
      const Eigen::Vector3d u = enu_dir(az(rng), deg(el(rng)));
      std::vector<std::uint16_t> want_profile;
      const MarchResult want = q.march_mode == MarchMode::kVoxelDda ? reference_dda(fx.map, q, a, u, &want_profile)
                                                                    : reference_fixed(fx.map, q, a, u, &want_profile);
      std::vector<std::uint16_t> got_profile(600, 0xffff);
      const MarchResult got = m.march(a, u, Span<std::uint16_t>(got_profile.data(), got_profile.size()));
      ASSERT_EQ(got.outcome, want.outcome) << "variant " << variant << " ray " << i;
      // DDA restarts after an empty-brick skip: its distances agree to rounding.
      ASSERT_NEAR(got.distance_m, want.distance_m, q.march_mode == MarchMode::kVoxelDda ? 1e-6 : 0.0) << "variant " << variant << " ray " << i << " outcome " << int(got.outcome) << " u " << u.transpose();
      ASSERT_EQ(got.blocking_count, want.blocking_count);
      ASSERT_EQ(got.left_top, want.left_top);
      ASSERT_LT((got.blocking_point_m - want.blocking_point_m).norm(), 1e-9);
      if (q.march_mode == MarchMode::kFixedStep) {
        // Steps the fast march skipped read as 0, as the reference computes them.
        ASSERT_EQ(got.profile_size, std::min<std::size_t>(want_profile.size(), got_profile.size()));
        for (std::size_t k = 0; k < got.profile_size; ++k) ASSERT_EQ(got_profile[k], want_profile[k]) << k;
      } else {
        std::vector<std::uint16_t> nonzero_got, nonzero_want;
        for (std::size_t k = 0; k < got.profile_size; ++k) if (got_profile[k]) nonzero_got.push_back(got_profile[k]);
        for (std::uint16_t c : want_profile) if (c) nonzero_want.push_back(c);
        ASSERT_EQ(nonzero_got, nonzero_want);
      }
      if (variant == 6 && got.outcome == RayOutcome::kLikelyBlocked)
        refused_floating += RayMarcher(fx.map).march(a, u).outcome != RayOutcome::kLikelyBlocked;
      blocked += got.outcome == RayOutcome::kNlos;
      likely += got.outcome == RayOutcome::kLikelyBlocked;
      if (variant == 7 && got.outcome == RayOutcome::kLikelyBlocked &&
          a.z() + got.distance_m * u.z() > (fx.map.grid().top_z_index() + 2.0) * q.voxel_size_m)
        ++likely_above_top;
      ++cases;
    }
  }
  // The rays must exercise every outcome.
  EXPECT_GT(blocked, cases / 5);
  EXPECT_GT(likely, 20);
  EXPECT_GT(cases - blocked - likely, cases / 10);
  // ... and the grounded-column test both ways: columns that stand on the
  // ground (the counts above) and crowns it refuses.
  EXPECT_GT(refused_floating, 5);
  // ... and the sweep's variant finds walls continuing above the window's top.
  EXPECT_GT(likely_above_top, 0);
}

/// Fixed-step march at 0.5 m voxels and steps from 0.5 m, 2x2x2 blocks, N_thres 2.
MapParams half_metre_steps(bool unobserved) {
  MapParams p;
  p.voxel_size_m = 0.5;
  p.step_m = 0.5;
  p.start_offset_m = 0.5;
  p.neighbourhood = Neighbourhood::k2x2x2;
  p.count_threshold = 2;
  p.unobserved_outcome = unobserved;
  return p;
}

/// Outcome, distance, count and blocking point of the fast march equal the reference's.
void expect_same_answer(const MarchResult& got, const MarchResult& want) {
  EXPECT_EQ(got.outcome, want.outcome);
  EXPECT_EQ(got.distance_m, want.distance_m);
  EXPECT_EQ(got.blocking_count, want.blocking_count);
  EXPECT_LT((got.blocking_point_m - want.blocking_point_m).norm(), 1e-9);
}

// An empty-brick skip must stop before a step whose block already reaches into
// the next brick. Here the ray leaves the box of "blocks inside brick 0" exactly
// at step 6 (x = 3.75 m = 7.5 voxels: block base 7 spans voxels 7 and 8), and
// voxel 8 holds a wall: Alg. 2 blocks at step 6 (3.5 m), not at step 7 (4.0 m).
// The box exit computed exactly lands on step 6 itself, so the skip has to test
// the step it lands on (random rays almost never hit a face exactly).
TEST(MarchReference, EmptyBrickSkipStopsBeforeAStepOnTheBrickFace) {
  const MapParams p = half_metre_steps(/*unobserved=*/true);
  Fx fx{p};
  ASSERT_EQ(fx.status, Status::kOk);
  const std::vector<Eigen::Vector3d> wall{
      {4.1, 1.1, 1.1}, {4.2, 1.2, 1.2}, {4.3, 1.6, 1.6}, {4.4, 1.7, 1.7}, {4.2, 1.8, 1.3}};
  ASSERT_EQ(fx.insert(frame_from_world(wall, Eigen::Vector3d::Zero())).stored_points, wall.size());
  ASSERT_FALSE(fx.map.grid().brick_occupied(VoxelKey{1, 2, 2}));  // the brick the ray starts in is empty
  const Eigen::Vector3d o(0.25, 1.25, 1.25), u(1.0, 0.0, 0.0);
  std::vector<std::uint16_t> want_profile;
  const MarchResult want = reference_fixed(fx.map, p, o, u, &want_profile);
  ASSERT_EQ(want.outcome, RayOutcome::kNlos);
  ASSERT_EQ(want.distance_m, 3.5);
  const MarchResult got = RayMarcher(fx.map, p).march(o, u);
  expect_same_answer(got, want);
}

TEST(MarchReference, BlocksAcrossEmptyBrickFacesAreSkippedToo) {
  // A horizontal ray whose 2x2x2 block straddles two brick layers for its whole
  // length (block base z = 7 mod 8) through empty space, then a wall. Skipping
  // only blocks inside one empty brick evaluated every step of such a ray (about
  // 180 to the wall at 90 m); the skip over the empty bricks a block touches crosses
  // each brick pair at once. The answer must stay the reference's.
  const MapParams p = half_metre_steps(/*unobserved=*/false);
  Fx fx{p};
  ASSERT_EQ(fx.status, Status::kOk);
  std::vector<Eigen::Vector3d> wall;
  for (int i = 0; i < 40; ++i) wall.emplace_back(90.1 + 0.01 * i, 0.3 + 0.02 * i, 3.9 + 0.005 * i);
  ASSERT_EQ(fx.insert(frame_from_world(wall, Eigen::Vector3d::Zero())).stored_points, wall.size());
  // z = 4.0 m: block base floor(8 - 0.5) = 7, voxels 7 and 8, bricks 0 and 1.
  const Eigen::Vector3d o(0.3, 0.6, 4.0), u(1.0, 0.0, 0.0);
  std::vector<std::uint16_t> want_profile;
  const MarchResult want = reference_fixed(fx.map, p, o, u, &want_profile);
  ASSERT_EQ(want.outcome, RayOutcome::kNlos);
  std::vector<std::uint16_t> got_profile(600, 0xFFFF);
  const MarchResult got = RayMarcher(fx.map, p).march(o, u, Span<std::uint16_t>(got_profile.data(), got_profile.size()));
  expect_same_answer(got, want);
  ASSERT_EQ(got.profile_size, want_profile.size());
  for (std::size_t i = 0; i < want_profile.size(); ++i) ASSERT_EQ(got_profile[i], want_profile[i]) << "step " << i;
  EXPECT_LT(got.steps, 60u);  // about one per 4 m brick pair crossed, plus the wall's brick
}

TEST(MarchReference, RaysGrazingABrickFaceMatchTheReference) {
  // An empty-brick skip trusts its exit estimate (less a margin) unless the
  // ray is nearly parallel to the face it leaves by (|u| below ~1e-4 on that axis),
  // where it re-checks the step it lands on. Rays climbing at 1e-7..1e-2, and
  // at 1e-14..1e-10 crossing the z face of the blocks inside brick 0 (3.75 m)
  // right at a wall band just above it (voxel z 8): every answer must be the
  // reference's. Without the re-check the second kind fails (a step a margin
  // before the estimate still rounds onto the face, and its block was skipped).
  const MapParams p = half_metre_steps(/*unobserved=*/false);
  Fx fx{p};
  ASSERT_EQ(fx.status, Status::kOk);
  std::vector<Eigen::Vector3d> wall;
  for (int i = 0; i < 60; ++i) wall.emplace_back(30.1 + 0.05 * (i % 5), 0.2 + 0.1 * (i / 5), 4.01 + 0.004 * i);
  ASSERT_EQ(fx.insert(frame_from_world(wall, Eigen::Vector3d::Zero())).stored_points, wall.size());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> log_slope(-7.0, -2.0), dz(0.0, 2e-3), yaw(-0.01, 0.01);
  std::uniform_real_distribution<double> tiny_log_slope(-14.0, -10.0), cross_m(29.0, 30.5);
  const RayMarcher m(fx.map, p);
  int blocked = 0;
  for (int i = 0; i < 2000; ++i) {
    // Odd rays: slopes of 1e-14..1e-10 that reach the face at the wall, where
    // a step a margin before the exit estimate still rounds onto the face.
    const double slope = std::pow(10.0, i % 2 == 0 ? log_slope(rng) : tiny_log_slope(rng));
    const Eigen::Vector3d o(0.3, 0.7, 3.75 - (i % 2 == 0 ? dz(rng) : slope * cross_m(rng)));
    const Eigen::Vector3d u = Eigen::Vector3d(1.0, yaw(rng), slope).normalized();
    std::vector<std::uint16_t> want_profile;
    const MarchResult want = reference_fixed(fx.map, p, o, u, &want_profile);
    std::vector<std::uint16_t> got_profile(600, 0xFFFF);
    const MarchResult got = m.march(o, u, Span<std::uint16_t>(got_profile.data(), got_profile.size()));
    ASSERT_EQ(got.outcome, want.outcome) << "ray " << i;
    ASSERT_EQ(got.distance_m, want.distance_m) << "ray " << i;
    ASSERT_EQ(got.blocking_count, want.blocking_count) << "ray " << i;
    ASSERT_EQ(got.profile_size, std::min<std::size_t>(want_profile.size(), got_profile.size()));
    for (std::size_t k = 0; k < got.profile_size; ++k) ASSERT_EQ(got_profile[k], want_profile[k]) << "ray " << i << " step " << k;
    blocked += got.outcome == RayOutcome::kNlos;
  }
  EXPECT_GT(blocked, 200);  // the band is hit by a part of the rays, missed by the rest
  EXPECT_LT(blocked, 1800);
}

TEST(MarchReference, LocalTopExitSeesWhatTheBlockReachesAcrossAColumnFace) {
  // A climbing ray in brick column y = 0 (y = 3.9 m) whose 2x2x2 blocks reach
  // voxel y 8 (4.0-4.5 m), in column y = 1, where a small cluster sits 40 m
  // ahead at the ray's height. The local-top exit walks the columns under the
  // ray; it must include the ones the block reaches, or the ray leaves as LOS.
  MapParams p;
  p.unobserved_outcome = false;
  Fx fx{p};
  ASSERT_EQ(fx.status, Status::kOk);
  std::vector<Eigen::Vector3d> cluster;
  for (int i = 0; i < 6; ++i) cluster.emplace_back(40.1 + 0.05 * i, 4.1 + 0.02 * i, 6.1 + 0.03 * i);
  ASSERT_EQ(fx.insert(frame_from_world(cluster, Eigen::Vector3d::Zero())).stored_points, cluster.size());
  const Eigen::Vector3d o(0.3, 3.9, 2.0), u = Eigen::Vector3d(1.0, 0.0, 0.1).normalized();
  std::vector<std::uint16_t> want_profile;
  const MarchResult want = reference_fixed(fx.map, p, o, u, &want_profile);
  ASSERT_EQ(want.outcome, RayOutcome::kNlos);
  const MarchResult got = RayMarcher(fx.map, p).march(o, u);
  EXPECT_EQ(got.outcome, want.outcome);
  EXPECT_EQ(got.distance_m, want.distance_m);
  // The same ray one metre lower in y misses the cluster: it leaves the top,
  // in fewer steps than the 4 m bricks it crosses (the exit was taken).
  const Eigen::Vector3d o2(0.3, 2.9, 2.0);
  const MarchResult want2 = reference_fixed(fx.map, p, o2, u, &want_profile);
  ASSERT_EQ(want2.outcome, RayOutcome::kLos);
  ASSERT_TRUE(want2.left_top);
  const MarchResult got2 = RayMarcher(fx.map, p).march(o2, u);
  EXPECT_EQ(got2.outcome, RayOutcome::kLos);
  EXPECT_TRUE(got2.left_top);
  EXPECT_EQ(got2.distance_m, want2.distance_m);
  EXPECT_LE(got2.steps, 4u);
}

TEST(MarchReference, UnobservedTopInsideTheRaysOwnBrickIsFound) {
  // (b) with the column top in the same 4 m brick as the empty voxel above it:
  // a 2.8 m wall 10 m east (top voxel z 5, brick level 0) never seen from
  // above, and a ray passing over it at z 3.35 m (voxel 6, the same brick;
  // its block, voxels 6-7, is clear, and the map's top is 3.5 m). The
  // march skips the column walk where the brick and the bricks below hold no
  // voxel in that (x, y) column; here they do, in the brick itself.
  MapParams p;
  Fx fx{p};
  ASSERT_EQ(fx.status, Status::kOk);
  std::vector<Eigen::Vector3d> wall;
  for (int iy = 0; iy < 20; ++iy)
    for (int iz = 0; iz < 12; ++iz) wall.emplace_back(10.1, -2.0 + 0.2 * iy, 0.3 + 0.225 * iz);
  ASSERT_EQ(fx.insert(frame_from_world(wall, Eigen::Vector3d::Zero())).stored_points, wall.size());
  const Eigen::Vector3d o(0.0, 1.0, 2.0), u = Eigen::Vector3d(10.25, 0.0, 1.35).normalized();  // blocks in one brick
  std::vector<std::uint16_t> want_profile;
  const MarchResult want = reference_fixed(fx.map, p, o, u, &want_profile);
  ASSERT_EQ(want.outcome, RayOutcome::kLikelyBlocked);
  const MarchResult got = RayMarcher(fx.map, p).march(o, u);
  EXPECT_EQ(got.outcome, want.outcome);
  EXPECT_EQ(got.distance_m, want.distance_m);
}

TEST(MarchReference, PrunedSweepFindsTheSameReflector) {
  // Without a candidate span the sweep prunes rays and plane fits that cannot
  // win; with one it evaluates everything. The winner must be the same.
  Fx fx{MapParams()};
  ASSERT_EQ(fx.status, Status::kOk);
  build_street(&fx);
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> az(0.0, 2 * kPiD), el(5.0, 80.0);
  const Eigen::Vector3d a(-2.0, 14.0, 2.0);
  std::vector<ReflectorCandidate> all(400);
  int found = 0;
  for (int variant = 0; variant < 4; ++variant) {
    MapParams q;
    q.reflector_rule = variant % 2 == 0 ? ReflectorRule::kClosest : ReflectorRule::kSpecular;
    q.march_mode = variant >= 2 ? MarchMode::kVoxelDda : MarchMode::kFixedStep;
    if (variant == 1) q.neighbourhood = Neighbourhood::k3x3x3;
    const RayMarcher m(fx.map, q);
    for (int i = 0; i < 150; ++i) {
      const double s_az = az(rng), s_el = deg(el(rng));
      const ReflectorResult pruned = search_reflector(m, fx.map, a, Eigen::Matrix3d::Identity(), s_az, s_el);
      const ReflectorResult full = search_reflector(m, fx.map, a, Eigen::Matrix3d::Identity(), s_az, s_el,
                                                    Span<ReflectorCandidate>(all.data(), all.size()));
      ASSERT_LT(full.candidates_written, all.size());
      ASSERT_EQ(pruned.found, full.found) << variant << " " << i;
      ASSERT_LE(pruned.blocked_rays, full.blocked_rays);
      if (!full.found) continue;
      ++found;
      EXPECT_EQ(pruned.best.azimuth_deg, full.best.azimuth_deg);
      EXPECT_EQ(pruned.best.point_m, full.best.point_m);
      EXPECT_EQ(pruned.best.delay_m, full.best.delay_m);
      EXPECT_EQ(pruned.best.specular_ok, full.best.specular_ok);
      EXPECT_EQ(pruned.best.mirror_error_deg, full.best.mirror_error_deg);
    }
  }
  EXPECT_GT(found, 100);
}

}  // namespace
}  // namespace skyray::test
