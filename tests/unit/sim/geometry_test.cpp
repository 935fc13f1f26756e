// Hand-computed geometry cases for the simulator: exact ray clipping, face
// containment, libccd segment tests, mirror reflection, knife-edge
// diffraction and occlusion by a moving bus.
#include <gtest/gtest.h>

#include <cmath>

#include "ports/sim/ccd_intersect.hpp"
#include "ports/sim/convex_prism.hpp"
#include "ports/sim/scene.hpp"
#include "ports/sim/signal_path.hpp"
#include "ports/sim/sim_rng.hpp"

namespace skyray::sim {
namespace {

constexpr double kDeg = 3.141592653589793 / 180.0;

ConvexPrism unit_box() {
  ConvexPrism p;
  p.footprint = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};  // CCW
  p.z_bottom_m = 0.0;
  p.z_top_m = 2.0;
  p.id = 0;
  return p;
}

ConvexPrism box(double x0, double x1, double y0, double y1, double h, ObjectKind kind, bool reflective, int id) {
  ConvexPrism p;
  p.footprint = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  p.z_bottom_m = 0.0;
  p.z_top_m = h;
  p.kind = kind;
  p.reflective = reflective;
  p.id = id;
  return p;
}

TEST(ConvexPrism, FacePlaneNormalsPointOutward) {
  const ConvexPrism p = unit_box();
  // Edge 0 runs along y = 0: outward is -y; edge 1 along x = 1: outward +x.
  EXPECT_NEAR(side_face_plane(p, 0).normal.y(), -1.0, 1e-15);
  EXPECT_NEAR(side_face_plane(p, 0).offset_m, 0.0, 1e-15);
  EXPECT_NEAR(side_face_plane(p, 1).normal.x(), 1.0, 1e-15);
  EXPECT_NEAR(side_face_plane(p, 1).offset_m, 1.0, 1e-15);
  EXPECT_NEAR(side_face_plane(p, 3).normal.x(), -1.0, 1e-15);
}

TEST(ConvexPrism, ClipRayEntersNearFaceAtHandComputedDistance) {
  const ConvexPrism p = unit_box();
  double t = 0;
  int face = -2;
  ASSERT_TRUE(clip_ray(p, {-1.0, 0.5, 1.0}, {1, 0, 0}, 0.0, 10.0, &t, &face));
  EXPECT_NEAR(t, 1.0, 1e-12);
  EXPECT_EQ(face, 3);  // the x = 0 face
  // Diagonal into the corner (0,0): t = sqrt(2).
  ASSERT_TRUE(clip_ray(p, {-1.0, -1.0, 0.5}, Eigen::Vector3d(1, 1, 0).normalized(), 0.0, 10.0, &t, &face));
  EXPECT_NEAR(t, std::sqrt(2.0), 1e-12);
  // From above through the roof: enters the top at t = 3 - 2 = 1.
  ASSERT_TRUE(clip_ray(p, {0.5, 0.5, 3.0}, {0, 0, -1}, 0.0, 10.0, &t, &face));
  EXPECT_NEAR(t, 1.0, 1e-12);
  EXPECT_EQ(face, 4);  // top
}

TEST(ConvexPrism, ClipRayMissesAndRespectsRange) {
  const ConvexPrism p = unit_box();
  EXPECT_FALSE(clip_ray(p, {-1.0, 0.5, 2.5}, {1, 0, 0}, 0.0, 10.0, nullptr, nullptr));  // over the roof
  EXPECT_FALSE(clip_ray(p, {-1.0, 0.5, 1.0}, {-1, 0, 0}, 0.0, 10.0, nullptr, nullptr)); // pointing away
  EXPECT_FALSE(clip_ray(p, {-1.0, 0.5, 1.0}, {1, 0, 0}, 0.0, 0.9, nullptr, nullptr));  // too short
}

TEST(ConvexPrism, FaceContainment) {
  const ConvexPrism p = unit_box();
  EXPECT_TRUE(side_face_contains(p, 3, {0.0, 0.5, 1.0}, 0.0));
  EXPECT_TRUE(side_face_contains(p, 3, {0.0, 1.0, 2.0}, 0.0));   // the corner edge itself
  EXPECT_FALSE(side_face_contains(p, 3, {0.0, 1.2, 1.0}, 0.0));  // beyond the edge
  EXPECT_FALSE(side_face_contains(p, 3, {0.0, 0.5, 2.1}, 0.0));  // above the roof
  EXPECT_FALSE(side_face_contains(p, 3, {0.0, -0.01, 1.0}, 0.0));
  EXPECT_TRUE(side_face_contains(p, 3, {0.0, -0.01, 1.0}, 0.02));
}

TEST(CcdIntersect, SegmentCases) {
  const ConvexPrism p = unit_box();
  EXPECT_TRUE(segment_intersects_prism({-1, 0.5, 1}, {2, 0.5, 1}, p));
  EXPECT_FALSE(segment_intersects_prism({-1, 0.5, 1}, {-0.1, 0.5, 1}, p));
  EXPECT_FALSE(segment_intersects_prism({-1, 0.5, 2.2}, {2, 0.5, 2.2}, p));
  EXPECT_TRUE(segment_intersects_prism({0.5, 0.5, 1}, {0.6, 0.6, 1.1}, p));  // fully inside
}

// libccd (GJK) and the exact clip are different algorithms for the same
// question; away from grazing contact they must agree.
TEST(CcdIntersect, AgreesWithExactClipOnRandomSegments) {
  SimRng rng(7);
  int compared = 0;
  for (int k = 0; k < 3000; ++k) {
    ConvexPrism p;
    p.footprint = box_footprint({rng.uniform(-5, 5), rng.uniform(-5, 5)}, rng.uniform(1, 20), rng.uniform(1, 20),
                                rng.uniform(0, 3.14));
    p.z_top_m = rng.uniform(2, 50);
    const Eigen::Vector3d a(rng.uniform(-30, 30), rng.uniform(-30, 30), rng.uniform(0, 60));
    const Eigen::Vector3d b(rng.uniform(-30, 30), rng.uniform(-30, 30), rng.uniform(0, 60));
    const double len = (b - a).norm();
    const Eigen::Vector3d u = (b - a) / len;
    double t = 0;
    const bool exact = clip_ray(p, a, u, 0.0, len, &t, nullptr);
    // Skip near-grazing cases: both shrunk and grown prisms must agree.
    ConvexPrism grown = p, shrunk = p;
    const Eigen::Vector2d c = 0.25 * (p.footprint[0] + p.footprint[1] + p.footprint[2] + p.footprint[3]);
    for (std::size_t i = 0; i < 4; ++i) {
      grown.footprint[i] = c + (p.footprint[i] - c) * 1.01;
      shrunk.footprint[i] = c + (p.footprint[i] - c) * 0.99;
    }
    grown.z_top_m += 0.05;
    shrunk.z_top_m -= 0.05;
    if (clip_ray(grown, a, u, 0.0, len, nullptr, nullptr) != clip_ray(shrunk, a, u, 0.0, len, nullptr, nullptr))
      continue;
    ++compared;
    EXPECT_EQ(segment_intersects_prism(a, b, p), exact) << "segment " << k;
  }
  EXPECT_GT(compared, 2500);
}

// Wall x in [10, 30] (face x = 10 looks at the antenna), a bus-sized box at
// x in [-4.5, -2] blocking the direct ray to a satellite 30 deg up in -x.
struct ReflectionScene {
  Scene scene;
  Eigen::Vector3d antenna{0.0, 0.0, 2.0};
  Eigen::Vector3d sat;
  explicit ReflectionScene(double wall_height_m) {
    scene.statics.push_back(box(10, 30, -50, 50, wall_height_m, ObjectKind::kBuilding, true, 0));
    scene.statics.push_back(box(-4.5, -2.0, -6, 6, 4.4, ObjectKind::kBus, false, 1));
    scene.build_index();
    const double el = 30 * kDeg;
    sat = antenna + 2.0e7 * Eigen::Vector3d(-std::cos(el), 0.0, std::sin(el));
  }
};

TEST(SignalPath, MirrorReflectionHandComputed) {
  ReflectionScene rs(40.0);
  QueryScratch scratch;
  rs.scene.make_scratch(&scratch);
  const SignalPath sp = trace_signal(rs.scene, {}, rs.antenna, rs.sat, SignalPathOptions{}, &scratch);
  ASSERT_EQ(sp.kind, PathKind::kReflected);
  // Plane wave: extra path = 2 d cos(angle to the normal) = 2 * 10 m * cos 30.
  EXPECT_NEAR(sp.delay_m, 20.0 * std::cos(30 * kDeg), 1e-4);
  // Reflection point on x = 10 at z = 2 + 10 tan 30.
  EXPECT_NEAR(sp.reflection_point.x(), 10.0, 1e-6);
  EXPECT_NEAR(sp.reflection_point.y(), 0.0, 1e-6);
  EXPECT_NEAR(sp.reflection_point.z(), 2.0 + 10.0 * std::tan(30 * kDeg), 1e-4);
  EXPECT_EQ(sp.reflector_id, 0);
  // The direct ray enters the box at x = -2: slant 2 / cos 30, height 2 tan 30.
  EXPECT_NEAR(sp.block_height_m, 2.0 * std::tan(30 * kDeg), 1e-9);
  EXPECT_EQ(sp.blocker_id, 1);
}

TEST(SignalPath, ReflectionPointAboveShortWallIsRejectedThenKnifeEdge) {
  // Wall 5 m high: the reflection point (7.77 m) is off the face. The direct
  // ray enters the 4.4 m box at 3.155 m, 1.245 m under its roof: with a
  // 1.5 m edge zone, diffraction over the edge (-2, 0, 4.45).
  ReflectionScene rs(5.0);
  QueryScratch scratch;
  rs.scene.make_scratch(&scratch);
  SignalPathOptions wide;
  wide.diffraction_edge_m = 1.5;
  const SignalPath sp = trace_signal(rs.scene, {}, rs.antenna, rs.sat, wide, &scratch);
  ASSERT_EQ(sp.kind, PathKind::kDiffracted);
  const double ex = 2.0, ez = 2.45;  // edge minus antenna
  const double expected = std::hypot(ex, ez) - (std::cos(30 * kDeg) * ex + std::sin(30 * kDeg) * ez);
  EXPECT_NEAR(sp.delay_m, expected, 1e-4);
  // With the default 0.6 m edge zone the same ray is simply not received.
  EXPECT_EQ(trace_signal(rs.scene, {}, rs.antenna, rs.sat, SignalPathOptions{}, &scratch).kind, PathKind::kBlocked);
}

TEST(SignalPath, OpenSkyIsLos) {
  ReflectionScene rs(40.0);
  QueryScratch scratch;
  rs.scene.make_scratch(&scratch);
  // Satellite toward +y: nothing there.
  const Eigen::Vector3d sat = rs.antenna + 2.0e7 * Eigen::Vector3d(0, std::cos(40 * kDeg), std::sin(40 * kDeg));
  EXPECT_EQ(trace_signal(rs.scene, {}, rs.antenna, sat, SignalPathOptions{}, &scratch).kind, PathKind::kLos);
}

// A bus on the opposite lane (y = -1.65, 12 m long) drives at 5 m/s against
// the route direction, starting centred at x = 100. The antenna at
// (100, 1.65, 1.9) looks south at 20 deg elevation.
TEST(SignalPath, MovingBusOccludesThenClears) {
  Scene scene;
  scene.ego = Trajectory(RoutePath({{0, 0}, {1000, 0}}, false, 10.0), TrajectoryParams{}, 1);
  BusTrack b;
  b.lateral_m = -1.65;
  b.direction = -1;
  b.s0_m = 100.0;
  b.speed_mps = 5.0;
  scene.buses.push_back(b);
  scene.build_index();
  QueryScratch scratch;
  scene.make_scratch(&scratch);
  const Eigen::Vector3d antenna(100, 1.65, 1.9);
  const double el = 20 * kDeg;
  const Eigen::Vector3d sat = antenna + 2.0e7 * Eigen::Vector3d(0, -std::cos(el), std::sin(el));

  const std::vector<ConvexPrism> at0 = scene.buses_at(0.0);
  ASSERT_EQ(at0.size(), 1u);
  // Footprint x span 94..106 at t = 0, 74..86 at t = 4 s.
  Eigen::Vector2d lo, hi;
  footprint_bounds(at0[0], &lo, &hi);
  EXPECT_NEAR(lo.x(), 94.0, 1e-6);
  EXPECT_NEAR(hi.x(), 106.0, 1e-6);
  const SignalPath blocked = trace_signal(scene, at0, antenna, sat, SignalPathOptions{}, &scratch);
  EXPECT_NE(blocked.kind, PathKind::kLos);
  // Near side of the bus at y = -1.65 + 1.25: 2.05 m away horizontally.
  EXPECT_NEAR(blocked.block_height_m, 2.05 * std::tan(el), 1e-6);

  const std::vector<ConvexPrism> at4 = scene.buses_at(4.0);
  footprint_bounds(at4[0], &lo, &hi);
  EXPECT_NEAR(hi.x(), 86.0, 1e-6);
  EXPECT_EQ(trace_signal(scene, at4, antenna, sat, SignalPathOptions{}, &scratch).kind, PathKind::kLos);

  // A horizontal LiDAR ray south hits the near side at 2.05 m, then nothing.
  RayHit hit;
  ASSERT_TRUE(scene.first_hit(antenna, {0, -1, 0}, 100.0, at0, &scratch, &hit));
  EXPECT_NEAR(hit.t, 2.05, 1e-9);
  EXPECT_EQ(hit.kind, ObjectKind::kBus);
  EXPECT_FALSE(scene.first_hit(antenna, {0, -1, 0}, 100.0, at4, &scratch, &hit));
}

TEST(Trajectory, StopsStandStillForTheirDurationAndLeaveTheRestOfTheProfileAlone) {
  // Two stops in 120 s: centres at 30 and 90 s, standing 20 s each, 6 s ramps.
  const RoutePath path({{0, 0}, {2000, 0}}, false, 10.0);
  TrajectoryParams none;
  none.duration_s = 120.0;
  TrajectoryParams two = none;
  two.stops = 2;
  const Trajectory free_run(path, none, 7), stopping(path, two, 7);
  for (double t : {21.0, 30.0, 39.0, 81.0, 90.0, 99.0}) {
    EXPECT_EQ(stopping.pose(t).speed_mps, 0.0) << t;
    EXPECT_NEAR(stopping.s_at(t), stopping.s_at(30.0 + (t > 60.0 ? 60.0 : 0.0)), 1e-9) << t;  // not moving
  }
  // Away from the stops (beyond the ramps) the speed is the stop-free one.
  for (double t : {5.0, 13.9, 46.1, 60.0, 106.1, 115.0})
    EXPECT_DOUBLE_EQ(stopping.pose(t).speed_mps, free_run.pose(t).speed_mps) << t;
  // On a ramp it is between 0 and the stop-free speed, and the deceleration stays car-like.
  const double v_ramp = stopping.pose(17.0).speed_mps;
  EXPECT_GT(v_ramp, 0.0);
  EXPECT_LT(v_ramp, free_run.pose(17.0).speed_mps);
  for (double t = 0.0; t < 120.0; t += 0.05)
    EXPECT_LT(std::fabs(stopping.pose(t + 0.05).speed_mps - stopping.pose(t).speed_mps) / 0.05, 3.5) << t;
  // Without stops the profile is exactly the old one.
  EXPECT_EQ(Trajectory(path, none, 7).s_at(77.7), free_run.s_at(77.7));
}

TEST(Scene, GroundHitAndGridAgreeWithHandValues) {
  Scene scene;
  scene.statics.push_back(box(20, 30, -5, 5, 30, ObjectKind::kBuilding, true, 0));
  scene.statics.push_back(box(200, 210, -5, 5, 30, ObjectKind::kBuilding, true, 1));
  scene.build_index(8.0);
  QueryScratch scratch;
  scene.make_scratch(&scratch);
  RayHit hit;
  // 45 deg down from 2 m: road at 2 * sqrt(2).
  ASSERT_TRUE(scene.first_hit({0, 0, 2}, Eigen::Vector3d(1, 0, -1).normalized(), 100, {}, &scratch, &hit));
  EXPECT_EQ(hit.kind, ObjectKind::kGround);
  EXPECT_NEAR(hit.t, 2 * std::sqrt(2.0), 1e-12);
  // Horizontal east: building face x = 20.
  ASSERT_TRUE(scene.first_hit({0, 0, 2}, {1, 0, 0}, 500, {}, &scratch, &hit));
  EXPECT_NEAR(hit.t, 20.0, 1e-12);
  // From inside the gap between the two buildings, westwards hits x = 30.
  ASSERT_TRUE(scene.first_hit({150, 0, 2}, {-1, 0, 0}, 500, {}, &scratch, &hit));
  EXPECT_NEAR(hit.t, 120.0, 1e-12);
  // Range limit.
  EXPECT_FALSE(scene.first_hit({150, 0, 2}, {-1, 0, 0}, 100, {}, &scratch, &hit));
}

}  // namespace
}  // namespace skyray::sim
