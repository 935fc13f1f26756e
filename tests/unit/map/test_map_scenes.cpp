// Done-when 1: analytic scenes, closed-form LOS/NLOS, blocking point and NLOS delay.
// Tolerance: one voxel + 0.2 m (the task's bound; the 2x2x2 neighbourhood can
// see a surface up to 1.5 voxels before the ray reaches it).
#include <gtest/gtest.h>

#include <cmath>

#include "tests/unit/map/map_fixture.hpp"

namespace skyray::test {
namespace {

constexpr double kH0 = 1.9;  // LiDAR = antenna height above the road [m]
const Eigen::Vector3d kAntenna(0.0, 0.0, kH0);

using Fx = MapFixture<2, 400000, (1u << 18)>;

double tol(const MapParams& p) { return p.voxel_size_m + 0.2; }

MapParams params_for(MarchMode m) {
  MapParams p = MapParams::paper();
  p.march_mode = m;
  p.require_facing = true;
  return p;
}

class Scenes : public ::testing::TestWithParam<MarchMode> {};

TEST_P(Scenes, SingleWallBlocksLowSatelliteAtClosedFormPoint) {
  const MapParams prm = params_for(GetParam());
  Fx fx(prm);
  ASSERT_EQ(fx.status, Status::kOk);
  const double d = 10.0, h = 20.0;
  Scene s;
  s.boxes.push_back({{d, -40, 0}, {d + 0.5, 40, h}});
  ASSERT_EQ(insert_faces(fx, s, kAntenna).status, Status::kOk);
  RayMarcher m(fx.map);
  // Satellite east at 30 deg: hits the face x = d at z = h0 + d tan(30).
  const MarchResult r = m.march(kAntenna, enu_dir(deg(90), deg(30)));
  ASSERT_EQ(r.status, Status::kOk);
  EXPECT_EQ(r.outcome, RayOutcome::kNlos);
  const Eigen::Vector3d expect(d, 0.0, kH0 + d * std::tan(deg(30)));
  EXPECT_LT((r.blocking_point_m - expect).norm(), tol(prm)) << r.blocking_point_m.transpose();
  EXPECT_NEAR(r.distance_m, d / std::cos(deg(30)), tol(prm) / std::cos(deg(30)));
  // Over the top: at x = d the ray is at h0 + d tan(70) = 29.4 m > 20 m.
  EXPECT_EQ(m.march(kAntenna, enu_dir(deg(90), deg(70))).outcome, RayOutcome::kLos);
  // Away from the wall.
  EXPECT_EQ(m.march(kAntenna, enu_dir(deg(270), deg(30))).outcome, RayOutcome::kLos);
  // The top-of-wall elevation: atan((h - h0) / d) = 61.1 deg; 3 deg either side.
  EXPECT_EQ(m.march(kAntenna, enu_dir(deg(90), deg(58))).outcome, RayOutcome::kNlos);
  EXPECT_EQ(m.march(kAntenna, enu_dir(deg(90), deg(64))).outcome, RayOutcome::kLos);
}

TEST_P(Scenes, SingleWallReflectionDelayIsTwoDCosElevation) {
  MapParams prm = params_for(GetParam());
  prm.delay_model = DelayModel::kGeneral;
  Fx fx(prm);
  const double d = 10.0;
  Scene s;
  s.boxes.push_back({{d, -60, 0}, {d + 0.5, 60, 40}});
  ASSERT_EQ(insert_faces(fx, s, kAntenna, 0.15).status, Status::kOk);
  RayMarcher m(fx.map);
  for (double el_deg : {20.0, 35.0, 50.0}) {
    // Satellite in the west: the wall in the east faces it.
    const ReflectorResult rr =
        search_reflector(m, fx.map, kAntenna, Eigen::Matrix3d::Identity(), deg(270), deg(el_deg));
    ASSERT_TRUE(rr.found) << el_deg;
    // Sweep rays a few degrees apart hit the wall at the same quantised distance,
    // so "closest" may pick a neighbour of 90 deg; the delay is stationary there.
    EXPECT_NEAR(rr.best.azimuth_deg, 90.0, 3.0);
    const double closed = 2.0 * d * std::cos(deg(el_deg));
    EXPECT_NEAR(rr.best.delay_m, closed, tol(prm)) << el_deg;
    // The paper's eq. 6 with |P| the 3D distance overestimates by sec(e) (docs/algorithms.md 3).
    const double eq6 = nlos_delay_m(rr.best.point_m - kAntenna, Eigen::Vector3d::Zero(), deg(el_deg),
                                    DelayModel::kPaperEq6);
    EXPECT_NEAR(eq6, closed / std::cos(deg(el_deg)), 2.0 * tol(prm) / std::cos(deg(el_deg)));
  }
}

TEST_P(Scenes, DoubleDeckerBusNextLane) {
  const MapParams prm = params_for(GetParam());
  Fx fx(prm);
  // 12 x 2.5 x 4.4 m bus, its near side 3 m east of the antenna.
  Scene s;
  s.boxes.push_back({{3.0, -6.0, 0.0}, {5.5, 6.0, 4.4}});
  insert_faces(fx, s, kAntenna, 0.05);
  RayMarcher m(fx.map);
  const MarchResult low = m.march(kAntenna, enu_dir(deg(90), deg(20)));
  EXPECT_EQ(low.outcome, RayOutcome::kNlos);
  EXPECT_LT((low.blocking_point_m - Eigen::Vector3d(3.0, 0.0, kH0 + 3.0 * std::tan(deg(20)))).norm(), tol(prm));
  // The roof edge nearest the antenna subtends atan(2.5 / 3) = 39.8 deg; the far edge atan(2.5/5.5) = 24.4 deg.
  EXPECT_EQ(m.march(kAntenna, enu_dir(deg(90), deg(34))).outcome, RayOutcome::kNlos);
  EXPECT_EQ(m.march(kAntenna, enu_dir(deg(90), deg(48))).outcome, RayOutcome::kLos);
  // Along the bus (north), beyond its end at y = 6 m the ray is high: LOS.
  EXPECT_EQ(m.march(kAntenna, enu_dir(deg(0), deg(20))).outcome, RayOutcome::kLos);
}

TEST_P(Scenes, PoleBlocksOnlyItsOwnAzimuth) {
  const MapParams prm = params_for(GetParam());
  Fx fx(prm);
  Scene s;
  s.boxes.push_back({{4.85, -0.15, 0.0}, {5.15, 0.15, 8.0}});
  insert_faces(fx, s, kAntenna, 0.05);
  RayMarcher m(fx.map);
  const MarchResult r = m.march(kAntenna, enu_dir(deg(90), deg(10)));
  EXPECT_EQ(r.outcome, RayOutcome::kNlos);
  EXPECT_LT((r.blocking_point_m - Eigen::Vector3d(4.85, 0, kH0 + 4.85 * std::tan(deg(10)))).norm(), tol(prm));
  // 15 deg off: the ray passes 1.3 m south of the pole, more than one voxel + 0.2 m clear.
  EXPECT_EQ(m.march(kAntenna, enu_dir(deg(105), deg(10))).outcome, RayOutcome::kLos);
  EXPECT_EQ(m.march(kAntenna, enu_dir(deg(75), deg(10))).outcome, RayOutcome::kLos);
  // Above the pole top: atan(6.1 / 4.85) = 51.5 deg.
  EXPECT_EQ(m.march(kAntenna, enu_dir(deg(90), deg(60))).outcome, RayOutcome::kLos);
}

TEST_P(Scenes, OverheadGantryBlocksMidElevationsOnly) {
  const MapParams prm = params_for(GetParam());
  Fx fx(prm);
  Scene s;
  s.boxes.push_back({{-10.0, 15.0, 5.5}, {10.0, 16.0, 7.0}});
  insert_faces(fx, s, kAntenna, 0.05);
  RayMarcher m(fx.map);
  // North at 15 deg: z at y = 15 is 1.9 + 15 tan 15 = 5.92 m, inside [5.5, 7].
  const MarchResult r = m.march(kAntenna, enu_dir(deg(0), deg(15)));
  EXPECT_EQ(r.outcome, RayOutcome::kNlos);
  EXPECT_LT((r.blocking_point_m - Eigen::Vector3d(0, 15.0, kH0 + 15.0 * std::tan(deg(15)))).norm(), tol(prm));
  // Under it (z = 2.4 m at y = 15: 3 m of clearance) and over it (z = 10.6 m).
  EXPECT_EQ(m.march(kAntenna, enu_dir(deg(0), deg(2))).outcome, RayOutcome::kLos);
  EXPECT_EQ(m.march(kAntenna, enu_dir(deg(0), deg(30))).outcome, RayOutcome::kLos);
}

TEST_P(Scenes, OpenSkyIsAlwaysLos) {
  const MapParams prm = params_for(GetParam());
  Fx fx(prm);
  // Only ground: every point is removed by the ground band, the map stays empty.
  Scene s;
  std::vector<Eigen::Vector3d> road;
  for (double x = -30; x <= 30; x += 0.5)
    for (double y = -30; y <= 30; y += 0.5) road.emplace_back(x, y, 0.0);
  const InsertReport rep = fx.insert(frame_from_world(road, kAntenna));
  EXPECT_EQ(rep.stored_points, 0u);
  EXPECT_EQ(rep.ground + rep.ego, rep.input_points);
  RayMarcher m(fx.map);
  for (double az = 0; az < 360; az += 30)
    for (double el : {0.0, 5.0, 45.0, 89.0}) {
      const MarchResult r = m.march(kAntenna, enu_dir(deg(az), deg(el)));
      EXPECT_EQ(r.outcome, RayOutcome::kLos);
    }
  const ReflectorResult rr = search_reflector(m, fx.map, kAntenna, Eigen::Matrix3d::Identity(), 0.0, deg(30));
  EXPECT_FALSE(rr.found);
  EXPECT_EQ(rr.blocked_rays, 0u);
}

TEST_P(Scenes, StreetCanyonTwoWalls) {
  MapParams prm = params_for(GetParam());
  prm.delay_model = DelayModel::kGeneral;
  Fx fx(prm);
  // West wall face at x = -8 (30 m tall), east wall face at x = +8 (15 m tall).
  Scene s;
  s.boxes.push_back({{-8.5, -60, 0}, {-8.0, 60, 30}});
  s.boxes.push_back({{8.0, -60, 0}, {8.5, 60, 15}});
  ASSERT_EQ(insert_faces(fx, s, kAntenna, 0.2).status, Status::kOk);
  RayMarcher m(fx.map);
  // Satellite east at 40 deg: the direct ray meets the east wall at z = 8.6 m: NLOS.
  const Eigen::Vector3d u = enu_dir(deg(90), deg(40));
  EXPECT_EQ(m.march(kAntenna, u).outcome, RayOutcome::kNlos);
  ASSERT_TRUE(s.blocked(kAntenna, u));
  // Reflection off the west wall: from z = 8.6 m the ray toward the satellite
  // crosses x = 8 at 22.0 m > 15 m, so it is clear. Closed form 2 * 8 * cos 40.
  const ReflectorResult rr = search_reflector(m, fx.map, kAntenna, Eigen::Matrix3d::Identity(), deg(90), deg(40));
  ASSERT_TRUE(rr.found);
  EXPECT_NEAR(rr.best.azimuth_deg, 270.0, 3.0);
  EXPECT_NEAR(rr.best.delay_m, 2.0 * 8.0 * std::cos(deg(40)), tol(prm));
  const auto truth = s.reflection_delay(kAntenna, u);
  ASSERT_TRUE(truth.has_value());
  EXPECT_NEAR(*truth, 2.0 * 8.0 * std::cos(deg(40)), 1e-9);  // the generator agrees with the closed form
  // West satellite at 40 deg: blocked by the 30 m west wall; its reflection off
  // the east wall would have to clear the west wall from z = 8.6 m: 22 m < 30 m, no.
  // The paper's rule alone accepts points on the west wall's own face (the
  // single-face map lets the clearance ray pass through the wall): needs the
  // facing rule, which the paper mode leaves off.
  {
    MapParams lit = prm;
    lit.require_facing = false;
    Fx fx2(lit);
    insert_faces(fx2, s, kAntenna, 0.2);
    RayMarcher m2(fx2.map);
    EXPECT_TRUE(search_reflector(m2, fx2.map, kAntenna, Eigen::Matrix3d::Identity(), deg(270), deg(40)).found);
  }
  const ReflectorResult rw = search_reflector(m, fx.map, kAntenna, Eigen::Matrix3d::Identity(), deg(270), deg(40));
  EXPECT_FALSE(rw.found);
  EXPECT_FALSE(s.reflection_delay(kAntenna, enu_dir(deg(270), deg(40))).has_value());
  // High satellite east at 70 deg: over the 15 m east wall (z = 23.9 m at x = 8).
  EXPECT_EQ(m.march(kAntenna, enu_dir(deg(90), deg(70))).outcome, RayOutcome::kLos);
}

INSTANTIATE_TEST_SUITE_P(MarchModes, Scenes, ::testing::Values(MarchMode::kFixedStep, MarchMode::kVoxelDda),
                         [](const auto& pinfo) { return pinfo.param == MarchMode::kFixedStep ? "FixedStep" : "Dda"; });

TEST(RayFrame, EnuDirectionGoesThroughAttitudeAndPose) {
  // Map frame rotated 90 deg about up relative to ENU (odometry started facing north).
  RayFrameInputs in;
  in.q_map_lidar = Eigen::Quaterniond(Eigen::AngleAxisd(deg(90), Eigen::Vector3d::UnitZ()));
  in.q_enu_body = Eigen::Quaterniond(Eigen::AngleAxisd(deg(90), Eigen::Vector3d::UnitZ()));
  in.t_map_lidar_m = Eigen::Vector3d(1, 2, 3);
  in.antenna_in_body_m = Eigen::Vector3d(0.5, 0, 0.2);
  const auto f = make_ray_frame(in);
  ASSERT_TRUE(f.ok());
  // Body x = north (yaw 90 from east), and lidar = body, map = lidar rotated 90: map x = ... R_map_enu = I.
  EXPECT_LT((f.value().r_map_enu - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  // Antenna 0.5 m forward in body = 0.5 m along map y (lidar x is map y).
  EXPECT_LT((f.value().antenna_map_m - Eigen::Vector3d(1.0, 2.5, 3.2)).norm(), 1e-12);
  in.q_enu_body = Eigen::Quaterniond(2, 0, 0, 0);
  EXPECT_EQ(make_ray_frame(in).status(), Status::kInvalidArgument);
}

}  // namespace
}  // namespace skyray::test
