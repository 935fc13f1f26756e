// The three improvements beyond the paper, each on an analytic scene where the
// paper's method is provably wrong: (a) carving stale points of a moved object
// and of the ego volume, (b) unobserved space above a facade taller than the
// LiDAR sees, (c) the specular check rejecting a pole that the closest rule picks.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/unit/map/map_fixture.hpp"

namespace skyray::test {
namespace {

using Fx = MapFixture<40, 80000, (1u << 17)>;
BeamPattern pattern() {
  BeamPattern bp;
  bp.az_step_deg = 0.4;
  return bp;
}

TEST(BeyondPaper, CarvingClearsAnObjectThatMovedAway) {
  // A 4.4 m tall box (bus) stands 8 m east for 5 frames, then leaves; 10 more frames of empty road.
  Scene with_bus, empty;
  with_bus.boxes.push_back({{8.0, -6.0, 0.0}, {10.5, 6.0, 4.4}});
  MapParams carve;
  MapParams paper = MapParams::paper();
  paper.require_facing = true;
  Fx fa(carve), fp(paper);
  const Eigen::Vector3d pos(0, 0, 1.9);
  for (int i = 0; i < 15; ++i) {
    const ScanFrame f = scan(i < 5 ? with_bus : empty, pos, 0.0, pattern(), 0.1 * i);
    fa.insert(f);
    fp.insert(f);
  }
  const Eigen::Vector3d u = enu_dir(deg(90), deg(10));  // through where the bus was
  ASSERT_FALSE(empty.blocked(pos, u));
  EXPECT_EQ(RayMarcher(fp.map).march(pos, u).outcome, RayOutcome::kNlos);  // paper: the stale bus blocks
  EXPECT_EQ(RayMarcher(fa.map).march(pos, u).outcome, RayOutcome::kLos);   // carved
  // The points are still in the window (counts unchanged); only their evidence changed.
  EXPECT_EQ(fa.map.grid().stats().occupied_voxels, fp.map.grid().stats().occupied_voxels);
}

TEST(BeyondPaper, CarvingKeepsAnObjectThatIsStillThere) {
  Scene s;
  s.boxes.push_back({{8.0, -6.0, 0.0}, {10.5, 6.0, 4.4}});
  Fx fa{MapParams()};
  const Eigen::Vector3d pos(0, 0, 1.9);
  for (int i = 0; i < 15; ++i) fa.insert(scan(s, pos + Eigen::Vector3d(0, 0.3 * i, 0), 0.0, pattern(), 0.1 * i));
  EXPECT_EQ(RayMarcher(fa.map).march(pos, enu_dir(deg(90), deg(10))).outcome, RayOutcome::kNlos);
}

TEST(BeyondPaper, EgoVolumeIsFreeSpace) {
  // Points left exactly where the car now is (e.g. the car ahead, 2 s ago) are cleared by the ego box.
  MapParams carve;
  carve.carving = false;  // only the ego-volume rule
  Fx fx(carve);
  std::vector<Eigen::Vector3d> stale;
  for (double x = 4.8; x <= 5.2; x += 0.05)
    for (double z = 0.5; z <= 1.5; z += 0.05) stale.emplace_back(x, 0.0, z);
  fx.insert(frame_from_world(stale, Eigen::Vector3d(0, 0, 1.9)));
  const Eigen::Vector3d u = enu_dir(deg(90), deg(-8));
  EXPECT_EQ(RayMarcher(fx.map).march({0, 0, 1.9}, u).outcome, RayOutcome::kNlos);
  // The car drives 5 m east: its own box now contains those points.
  fx.insert(frame_from_world({}, Eigen::Vector3d(5, 0, 1.9)));
  EXPECT_EQ(RayMarcher(fx.map).march({0, 0, 1.9}, u).outcome, RayOutcome::kLos);
}

TEST(BeyondPaper, EgoSweepClearsABusRoofAboveThePathButNotAGantry) {
  // What a double-decker 5 m ahead left in the window: its rear face 2.9-4.4 m
  // above the road, right over the lane, and a gantry girder at 5.5-7.2 m. No
  // later beam can look that steeply up; the ego sweep (ego_sweep_top_m = 4.5 m)
  // clears the column over the car up to road headroom only.
  MapParams carve;
  carve.carving = false;  // only the ego-volume rule
  MapParams box_only = carve;
  box_only.ego_sweep_top_m = 0.0;
  Fx fs(carve), fb(box_only);
  std::vector<Eigen::Vector3d> pts;
  for (double y = -1.0; y <= 1.0; y += 0.05) {
    for (double z = 2.9; z <= 4.4; z += 0.05) pts.emplace_back(5.0, y, z);    // bus rear, 5 m east
    for (double z = 5.5; z <= 7.2; z += 0.05) pts.emplace_back(12.0, y, z);  // gantry, 12 m east
  }
  for (Fx* f : {&fs, &fb}) f->insert(frame_from_world(pts, Eigen::Vector3d(0, 0, 1.9)));
  // Straight up from where the bus was, and steeply up toward the gantry from under it.
  const Eigen::Vector3d at_bus(5.0, 0.0, 1.9), at_gantry(12.0, 0.0, 1.9);
  const Eigen::Vector3d up = enu_dir(deg(90), deg(89));
  EXPECT_EQ(RayMarcher(fs.map).march(at_bus, up).outcome, RayOutcome::kNlos);
  // The car drives under both.
  for (Fx* f : {&fs, &fb}) {
    f->insert(frame_from_world({}, at_bus));
    f->insert(frame_from_world({}, at_gantry));
  }
  EXPECT_EQ(RayMarcher(fs.map).march(at_bus, up).outcome, RayOutcome::kLos);    // bus roof cleared
  EXPECT_EQ(RayMarcher(fb.map).march(at_bus, up).outcome, RayOutcome::kNlos);   // the box alone keeps it
  EXPECT_EQ(RayMarcher(fs.map).march(at_gantry, up).outcome, RayOutcome::kNlos);  // the gantry stays
}

TEST(BeyondPaper, EgoSweepClearsTheSideOfABusThatDroveTheLaneButNotATruckBeside) {
  // A bus (2.55 m wide) that drove this lane before the car left the top of
  // its left side 1.4 m beside the car's later path, 2.9-4.4 m above the road:
  // just outside the ego box (+-1.2 m), and too steeply up for any later beam.
  // The swept column reaches ego_sweep_half_width_m to each side; a truck
  // parked 2.6 m beside the path stays.
  MapParams wide;
  wide.carving = false;  // only the ego-volume rule
  wide.ego_sweep_half_width_m = 1.8;
  MapParams narrow = wide;
  narrow.ego_sweep_half_width_m = 1.2;  // the ego box's own width
  Fx fw(wide), fn(narrow);
  std::vector<Eigen::Vector3d> pts;
  for (double x = 4.0; x <= 6.0; x += 0.05) {
    for (double z = 2.9; z <= 4.4; z += 0.05) pts.emplace_back(x, 1.4, z);  // bus side, upper part
    for (double z = 2.9; z <= 3.8; z += 0.05) pts.emplace_back(x, 2.6, z);  // truck box top
  }
  for (Fx* f : {&fw, &fn}) f->insert(frame_from_world(pts, Eigen::Vector3d(0, 0, 1.9)));
  const Eigen::Vector3d at(5.0, 0.0, 1.9);
  const Eigen::Vector3d to_bus = enu_dir(deg(0), deg(60));    // crosses y = 1.4 m at 4.3 m
  const Eigen::Vector3d to_truck = enu_dir(deg(0), deg(30));  // crosses y = 2.6 m at 3.4 m
  EXPECT_EQ(RayMarcher(fw.map).march(at, to_bus).outcome, RayOutcome::kNlos);
  for (Fx* f : {&fw, &fn}) f->insert(frame_from_world({}, at));  // the car drives there
  EXPECT_EQ(RayMarcher(fw.map).march(at, to_bus).outcome, RayOutcome::kLos);   // cleared
  EXPECT_EQ(RayMarcher(fn.map).march(at, to_bus).outcome, RayOutcome::kNlos);  // outside the narrow column
  EXPECT_EQ(RayMarcher(fw.map).march(at, to_truck).outcome, RayOutcome::kNlos);  // the truck stays
  MapParams bad = wide;
  bad.ego_sweep_half_width_m = std::nan("");
  EXPECT_NE(map_params_problem(bad), nullptr);
}

TEST(BeyondPaper, UnobservedSpaceAboveATallFacadeIsLikelyBlocked) {
  // 40 m facade 10 m east; the LiDAR (+10.7 deg top beam) sees it up to ~5-8 m from these positions.
  Scene tall, low;
  tall.boxes.push_back({{10.0, -40.0, 0.0}, {12.0, 40.0, 40.0}});
  low.boxes.push_back({{10.0, -40.0, 0.0}, {12.0, 40.0, 3.0}});  // a 3 m wall: its top is seen, sky above it too
  Fx ft{MapParams()}, fl{MapParams()};
  MapParams no_b;
  no_b.unobserved_outcome = false;
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d pos(0, -10.0 + 1.0 * i, 1.9);
    ft.insert(scan(tall, pos, deg(90), pattern(), 0.1 * i));
    fl.insert(scan(low, pos, deg(90), pattern(), 0.1 * i));
  }
  const Eigen::Vector3d a(0, 0, 1.9);
  // Meets x = 10 at z = 6.6 m: ~2 m above the highest facade point seen, inside the
  // column depth the march looks down (unobserved_column_depth = 8 voxels = 4 m).
  const Eigen::Vector3d u = enu_dir(deg(90), deg(25));
  ASSERT_TRUE(tall.blocked(a, u));
  ASSERT_FALSE(low.blocked(a, u));
  EXPECT_EQ(RayMarcher(ft.map, no_b).march(a, u).outcome, RayOutcome::kLos);  // the paper's miss
  EXPECT_EQ(RayMarcher(ft.map).march(a, u).outcome, RayOutcome::kLikelyBlocked);
  EXPECT_EQ(RayMarcher(fl.map).march(a, u).outcome, RayOutcome::kLos);  // observed roof: no false alarm
}

TEST(BeyondPaper, FieldOfViewMarksAWallTopSeenFromBelowItsHighestBeam) {
  // Same walls, but no carving beam passes over them (carving off): only the
  // field-of-view rule can tell that the 3 m wall's top is its real top. Its top
  // is seen at ~5 deg, below the +10.7 deg beam, so the beams above it passed
  // over it; the 40 m facade's highest points are at the top beam itself.
  Scene tall, low;
  tall.boxes.push_back({{10.0, -40.0, 0.0}, {12.0, 40.0, 40.0}});
  low.boxes.push_back({{10.0, -40.0, 0.0}, {12.0, 40.0, 3.0}});
  // A tall building behind the antenna keeps the map's top high, so the ray
  // cannot simply leave above it (it would then be LOS for that reason alone).
  low.boxes.push_back({{-25.0, -40.0, 0.0}, {-23.0, 40.0, 40.0}});
  MapParams fov;
  fov.carving = false;
  MapParams no_fov = fov;
  no_fov.fov_marks_observed_top = false;
  Fx ft(fov), fl(fov), fl_off(no_fov);
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d pos(0, -10.0 + 1.0 * i, 1.9);
    ft.insert(scan(tall, pos, deg(90), pattern(), 0.1 * i));
    const ScanFrame f = scan(low, pos, deg(90), pattern(), 0.1 * i);
    fl.insert(f);
    fl_off.insert(f);
  }
  const Eigen::Vector3d a(0, 0, 1.9);
  const Eigen::Vector3d u = enu_dir(deg(90), deg(25));
  ASSERT_FALSE(low.blocked(a, u));
  EXPECT_EQ(RayMarcher(fl_off.map).march(a, u).outcome, RayOutcome::kLikelyBlocked);  // the false alarm it removes
  EXPECT_EQ(RayMarcher(fl.map).march(a, u).outcome, RayOutcome::kLos);
  EXPECT_EQ(RayMarcher(ft.map).march(a, u).outcome, RayOutcome::kLikelyBlocked);  // a facade above the FOV stays
}

TEST(BeyondPaper, NoUnobservedVerdictOverAVehicleInTheNextLane) {
  // A 4.4 m tall bus 3 m east of the sensor, alongside for 20 frames: its roof is
  // ~40 deg up, never inside the field of view, so its top is "unobserved". A
  // tall building 25 m behind the antenna keeps the map's top high.
  Scene s;
  s.boxes.push_back({{3.0, -6.0, 0.0}, {5.5, 6.0, 4.4}});
  s.boxes.push_back({{-27.0, -60.0, 0.0}, {-25.0, 60.0, 40.0}});
  MapParams near_too;
  near_too.unobserved_min_distance_m = 0.0;
  Fx fd{MapParams()}, fn(near_too);
  for (int i = 0; i < 20; ++i) {
    const ScanFrame f = scan(s, Eigen::Vector3d(0, 0, 1.9), deg(90), pattern(), 0.1 * i);
    fd.insert(f);
    fn.insert(f);
  }
  const Eigen::Vector3d a(0, 0, 1.9);
  const Eigen::Vector3d u = enu_dir(deg(90), deg(55));  // over the bus roof at 6.2-9.8 m
  ASSERT_FALSE(s.blocked(a, u));
  EXPECT_EQ(RayMarcher(fn.map).march(a, u).outcome, RayOutcome::kLikelyBlocked);  // the false alarm
  EXPECT_EQ(RayMarcher(fd.map).march(a, u).outcome, RayOutcome::kLos);
}

TEST(BeyondPaper, NoUnobservedVerdictOverATreeCrownThatDoesNotStandOnTheGround) {
  // A tree crown 20 m east: leaves from 5.0 to 8.0 m above the road, nothing
  // under them (the trunk is elsewhere), passed at 1 m per frame. The +10.7 deg
  // top beam reaches 5.7 m there, so the crown's top is never seen and rule (b)
  // would call the space above it blocked. It does not stand on the ground (5 m
  // of empty column under it, more than the 4-voxel gap the rule allows above
  // the 2 m foot), so the ray over it stays LOS. A wall of the same seen height
  // does stand on the ground: the facade test above keeps its verdict.
  Scene s;
  s.boxes.push_back({{20.0, -3.0, 5.0}, {22.0, 3.0, 8.0}});
  s.boxes.push_back({{-27.0, -60.0, 0.0}, {-25.0, 60.0, 40.0}});  // keeps the map's top high
  MapParams floating_ok;
  floating_ok.unobserved_requires_grounded_column = false;
  MapParams high_foot;
  high_foot.grounded_column_foot_m = 5.5;  // the crown's underside is then "near enough" to the road
  Fx fd{MapParams()}, ff(floating_ok), fh(high_foot), standing{MapParams()};
  for (int i = 0; i < 20; ++i) {
    const ScanFrame f = scan(s, Eigen::Vector3d(0, -10.0 + 1.0 * i, 1.9), deg(90), pattern(), 0.1 * i);
    fd.insert(f);
    ff.insert(f);
    fh.insert(f);
    standing.insert(scan(s, Eigen::Vector3d(0, 0, 1.9), deg(90), pattern(), 0.1 * i));
  }
  const Eigen::Vector3d a(0, 0, 1.9);
  const Eigen::Vector3d u = enu_dir(deg(90), deg(25));  // over the crown at 11.2-12.2 m
  ASSERT_FALSE(s.blocked(a, u));
  EXPECT_EQ(RayMarcher(ff.map).march(a, u).outcome, RayOutcome::kLikelyBlocked);  // the false alarm
  EXPECT_EQ(RayMarcher(fh.map).march(a, u).outcome, RayOutcome::kLikelyBlocked);
  EXPECT_EQ(RayMarcher(fd.map).march(a, u).outcome, RayOutcome::kLos);
  // The exact traversal applies the same rule.
  MapParams dda;
  dda.march_mode = MarchMode::kVoxelDda;
  MapParams dda_floating_ok = floating_ok;
  dda_floating_ok.march_mode = MarchMode::kVoxelDda;
  EXPECT_EQ(RayMarcher(ff.map, dda_floating_ok).march(a, u).outcome, RayOutcome::kLikelyBlocked);
  EXPECT_EQ(RayMarcher(fd.map, dda).march(a, u).outcome, RayOutcome::kLos);
  // Standing still the grounded test is not applied (a facade's foot may stay
  // hidden from one place; next test): the crown's false alarm is kept there.
  EXPECT_LT(standing.map.recent_travel_m(50), 5.0);
  EXPECT_EQ(RayMarcher(standing.map).march(a, u).outcome, RayOutcome::kLikelyBlocked);
}

TEST(BeyondPaper, StandingStillAFacadeWhoseFootIsHiddenKeepsItsVerdict) {
  // A 40 m facade 30 m east behind a row of tree crowns 10 m east (2.5-3.5 m
  // up): from a car standing still, the crowns hide the facade from 3.7 to
  // 6.7 m, and the top beam sees it again up to 7.5 m, so its column has a 3 m
  // gap under the top and does not reach the ground. The grounded test would
  // drop the facade's unobserved-space verdict; standing still it is not
  // applied (grounded_column_min_travel_m), and the verdict stays. A building
  // 80 m west keeps the map's top high.
  Scene s;
  s.boxes.push_back({{30.0, -80.0, 0.0}, {32.0, 80.0, 40.0}});
  s.boxes.push_back({{10.0, -80.0, 2.5}, {10.5, 80.0, 3.5}});
  s.boxes.push_back({{-80.0, -80.0, 0.0}, {-78.0, 80.0, 60.0}});
  MapParams always;
  always.grounded_column_min_travel_m = 0.0;
  Fx fd{MapParams()}, fa(always);
  for (int i = 0; i < 20; ++i) {
    const ScanFrame f = scan(s, Eigen::Vector3d(0, 0, 1.9), deg(90), pattern(), 0.1 * i);
    fd.insert(f);
    fa.insert(f);
  }
  const Eigen::Vector3d a(0, 0, 1.9);
  const Eigen::Vector3d u = enu_dir(deg(90), deg(18));  // over the crowns, meets the facade at 11.6 m
  ASSERT_TRUE(s.blocked(a, u));
  EXPECT_EQ(RayMarcher(fa.map).march(a, u).outcome, RayOutcome::kLos);  // the lost detection
  EXPECT_EQ(RayMarcher(fd.map).march(a, u).outcome, RayOutcome::kLikelyBlocked);
}

TEST(BeyondPaper, NoUnobservedVerdictOverAVanAlongsideTwoLanesOver) {
  // A 3.3 m van 6-8 m east drives alongside at the car's speed for 25 frames
  // (1 m per frame): beyond the 5 m rule, on the ground, and its roof above the
  // +10.7 deg beam (2.8-3.4 m there), so its top is "unobserved". The window
  // looked at its column from 24 m, where a facade would have shown 6.4 m; its
  // seen top is below the tallest road vehicle (4.5 m), so the premise that the
  // wall continues upward is not applied to it.
  Scene wall;
  wall.boxes.push_back({{-27.0, -60.0, 0.0}, {-25.0, 60.0, 40.0}});  // keeps the map's top high
  MapParams any_height;
  any_height.unobserved_column_min_height_m = 0.0;
  Fx fd{MapParams()}, fa(any_height);
  Eigen::Vector3d pos;
  for (int i = 0; i < 25; ++i) {
    pos = Eigen::Vector3d(0, -24.0 + 1.0 * i, 1.9);
    Scene s = wall;
    s.boxes.push_back({{6.0, pos.y() - 3.0, 0.3}, {8.0, pos.y() + 3.0, 3.3}});
    const ScanFrame f = scan(s, pos, deg(90), pattern(), 0.1 * i);
    fd.insert(f);
    fa.insert(f);
  }
  Scene now = wall;
  now.boxes.push_back({{6.0, pos.y() - 3.0, 0.3}, {8.0, pos.y() + 3.0, 3.3}});
  const Eigen::Vector3d u = enu_dir(deg(90), deg(40));  // over the van's roof at 6.9-8.6 m
  ASSERT_FALSE(now.blocked(pos, u));
  EXPECT_GE(fd.map.column_view(7.0, pos.y()).farthest_m, 24.0);
  EXPECT_EQ(RayMarcher(fa.map).march(pos, u).outcome, RayOutcome::kLikelyBlocked);  // the false alarm
  EXPECT_EQ(RayMarcher(fd.map).march(pos, u).outcome, RayOutcome::kLos);
}

TEST(BeyondPaper, UnobservedVerdictOverAFacadeSeenFromFarOrFromStandingStill) {
  // A 40 m facade 10 m east. Driving past it from 40 m back, the window saw its
  // column up to 9.5 m: a facade, not a vehicle, and the space above it is
  // likely blocked. Standing still beside it for 20 frames, the window saw it
  // only up to 3.8 m, no more than a van; with nothing seen from far, the
  // vehicle-height test is not applied and (b) keeps the facade's verdict.
  Scene tall;
  tall.boxes.push_back({{10.0, -80.0, 0.0}, {12.0, 80.0, 40.0}});
  Fx driving{MapParams()}, standing{MapParams()};
  for (int i = 0; i < 40; ++i) driving.insert(scan(tall, Eigen::Vector3d(0, -39.0 + 1.0 * i, 1.9), deg(90), pattern(), 0.1 * i));
  for (int i = 0; i < 20; ++i) standing.insert(scan(tall, Eigen::Vector3d(0, 0, 1.9), deg(90), pattern(), 0.1 * i));
  const Eigen::Vector3d a(0, 0, 1.9);
  const Eigen::Vector3d u_driving = enu_dir(deg(90), deg(50));   // meets the facade at 13.8 m: above its seen 9.5 m
  const Eigen::Vector3d u_standing = enu_dir(deg(90), deg(25));  // at 6.6 m: above its seen 3.8 m
  ASSERT_TRUE(tall.blocked(a, u_driving));
  ASSERT_TRUE(tall.blocked(a, u_standing));
  EXPECT_LT(standing.map.column_view(10.25, 0.0).farthest_m, 20.0);
  EXPECT_EQ(RayMarcher(driving.map).march(a, u_driving).outcome, RayOutcome::kLikelyBlocked);
  EXPECT_EQ(RayMarcher(standing.map).march(a, u_standing).outcome, RayOutcome::kLikelyBlocked);
  MapParams always;
  always.unobserved_column_min_view_m = 0.0;  // the test applied standing still too: the facade is lost
  EXPECT_EQ(RayMarcher(standing.map, always).march(a, u_standing).outcome, RayOutcome::kLos);
}

TEST(BeyondPaper, TheColumnViewOfTheWindow) {
  // Frames driven up a 10 % ramp: the road height rule (b) measures a column's
  // foot from is that under the nearest sensor position, not the newest; the
  // farthest frame says how far the window looked at the column from.
  Fx fx{MapParams()};
  for (int i = 0; i < 5; ++i) {
    const Eigen::Vector3d pos(10.0 * i, 0.0, 1.9 + 1.0 * i);
    fx.insert(frame_from_world({pos + Eigen::Vector3d(5.0, 0.0, 0.0)}, pos));
  }
  EXPECT_NEAR(fx.map.column_view(1.0, 3.0).road_z_m, 0.0, 1e-9);
  EXPECT_NEAR(fx.map.column_view(1.0, 3.0).farthest_m, std::hypot(39.0, 3.0), 1e-9);
  EXPECT_NEAR(fx.map.column_view(21.0, -3.0).road_z_m, 2.0, 1e-9);
  EXPECT_NEAR(fx.map.column_view(200.0, 0.0).road_z_m, 4.0, 1e-9);
  EXPECT_NEAR(fx.map.column_view(200.0, 0.0).farthest_m, 200.0, 1e-9);
}

TEST(BeyondPaper, SpecularCheckRejectsAPoleTheClosestRulePicks) {
  // Satellite west at 30 deg; a wall 10 m east faces it (true delay 2 * 10 * cos 30 = 17.32 m);
  // a lamp pole 4 m east, 3 m north is closer but cannot mirror the satellite onto the antenna.
  Scene s;
  s.boxes.push_back({{10.0, -20.0, 0.0}, {12.0, 20.0, 20.0}});
  s.boxes.push_back({{3.85, 2.85, 0.0}, {4.15, 3.15, 10.0}});
  MapParams prm;
  prm.carving = false;
  prm.unobserved_outcome = false;
  Fx fx(prm);
  const Eigen::Vector3d a(0, 0, 1.9);
  ASSERT_EQ(insert_faces(fx, s, a, 0.15).status, Status::kOk);
  const double az = deg(270), el = deg(30);
  const double truth = 2.0 * 10.0 * std::cos(el);
  ASSERT_NEAR(*s.reflection_delay(a, enu_dir(az, el)), truth, 1e-9);
  const ReflectorResult closest = search_reflector(RayMarcher(fx.map), fx.map, a, Eigen::Matrix3d::Identity(), az, el);
  ASSERT_TRUE(closest.found);
  EXPECT_LT(closest.best.distance_m, 8.0);            // it took the pole
  EXPECT_GT(std::fabs(closest.best.delay_m - truth), 3.0);
  MapParams spec = prm;
  spec.reflector_rule = ReflectorRule::kSpecular;
  const RayMarcher ms(fx.map, spec);
  const ReflectorResult r = search_reflector(ms, fx.map, a, Eigen::Matrix3d::Identity(), az, el);
  ASSERT_TRUE(r.found);
  EXPECT_GT(r.specular_rejected, 0u);
  EXPECT_NEAR(r.best.delay_m, truth, prm.voxel_size_m + 0.2);
  EXPECT_LT(r.best.mirror_error_deg, prm.specular_tolerance_deg);
}

TEST(BeyondPaper, ExtendedWallGivesTheReflectionAboveWhatTheLidarSaw) {
  // (d): a 40 m facade 10 m east, seen up to 9.5 m while driving past it. A
  // satellite west at 50 deg reflects off it at 13.8 m, in never-observed space:
  // the paper's sweep (and (c) alone) has no candidate; the facade plane fitted at
  // its seen top, extended upward, gives the reflection and its 2 d cos e delay.
  // A 3 m wall whose top and the sky above it were seen gives none.
  Scene tall, low;
  tall.boxes.push_back({{10.0, -80.0, 0.0}, {12.0, 80.0, 40.0}});
  low.boxes.push_back({{10.0, -80.0, 0.0}, {12.0, 80.0, 3.0}});
  Fx ft{MapParams()}, fl{MapParams()};
  for (int i = 0; i < 40; ++i) {
    const Eigen::Vector3d pos(0, -39.0 + 1.0 * i, 1.9);
    ft.insert(scan(tall, pos, deg(90), pattern(), 0.1 * i));
    fl.insert(scan(low, pos, deg(90), pattern(), 0.1 * i));
  }
  const Eigen::Vector3d a(0, 0, 1.9);
  const double az = deg(270), el = deg(50);
  const double truth = 2.0 * 10.0 * std::cos(el);
  ASSERT_NEAR(*tall.reflection_delay(a, enu_dir(az, el)), truth, 1e-9);
  MapParams spec;
  spec.reflector_rule = ReflectorRule::kSpecular;
  MapParams ext = spec;
  ext.reflector_extends_walls = true;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  EXPECT_FALSE(search_reflector(RayMarcher(ft.map, spec), ft.map, a, I, az, el).found);
  const ReflectorResult r = search_reflector(RayMarcher(ft.map, ext), ft.map, a, I, az, el);
  ASSERT_TRUE(r.found);
  EXPECT_TRUE(r.best.extended_wall);
  EXPECT_NEAR(r.best.delay_m, truth, spec.voxel_size_m + 0.2);
  EXPECT_NEAR(r.best.point_m.z(), 1.9 + 10.0 * std::tan(el), spec.voxel_size_m + 0.2);
  EXPECT_LT(r.best.mirror_error_deg, spec.specular_tolerance_deg);
  EXPECT_FALSE(search_reflector(RayMarcher(fl.map, ext), fl.map, a, I, az, el).found);
}

TEST(BeyondPaper, DownsampleOnInsertKeepsOnePointPerCell) {
  MapParams prm;
  prm.downsample_m = 0.2;
  MapFixture<2, 1000, 1024, true> fx(prm);
  ASSERT_EQ(fx.status, Status::kOk);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 10; ++i) pts.emplace_back(10.01 + 0.01 * i, 0.05, 3.05);  // one 0.2 m cell
  pts.emplace_back(10.5, 0.05, 3.05);                                           // another cell
  const InsertReport r = fx.insert(frame_from_world(pts, {0, 0, 1.9}));
  EXPECT_EQ(r.stored_points, 2u);
  EXPECT_EQ(r.downsampled, 9u);
}

}  // namespace
}  // namespace skyray::test
