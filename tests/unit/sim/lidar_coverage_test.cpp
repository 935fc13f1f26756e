// The simulator's "blocked inside observed space" label (lidar_coverage.hpp):
// hand-placed points on a wall beside the road, checked against the HDL-32E
// field of view (+10.67 deg top beam), its 100 m range and occlusion.
#include <gtest/gtest.h>

#include <cmath>

#include "ports/sim/lidar_coverage.hpp"

namespace skyray::sim {
namespace {

ConvexPrism box(double x0, double x1, double y0, double y1, double h, int id) {
  ConvexPrism p;
  p.footprint = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  p.z_top_m = h;
  p.kind = ObjectKind::kBuilding;
  p.id = id;
  return p;
}

// Road along +x; a 60 m wall whose face is y = 20; the car at t = 30 s has
// driven at least 90 m (minimum speed 3 m/s), so the 20 s window reaches back
// 60 m or more.
struct WallScene {
  Scene scene;
  VehicleRig rig = VehicleRig::standard();
  LidarModel model = hdl32e_model();
  QueryScratch scratch;
  double t_s = 30.0;
  double x_now = 0.0;
  WallScene() {
    TrajectoryParams tp;
    tp.duration_s = 60.0;
    scene.ego = Trajectory(RoutePath({{0, 0}, {2000, 0}}, false, 10.0), tp, 3);
    scene.statics.push_back(box(-100, 2100, 20, 40, 60.0, 0));
    scene.build_index();
    scene.make_scratch(&scratch);
    x_now = scene.ego.pose(t_s).pos_enu_m.x();
  }
  bool observed(double x, double z, bool moving = false, double window_s = 20.0) {
    CoverageOptions o;
    o.window_s = window_s;
    return point_observed_by_lidar(scene, rig, model, t_s, {x, 20.0, z}, moving, o, &scratch);
  }
};

TEST(LidarCoverage, LowFacadeBesideTheCarIsObserved) {
  WallScene w;
  ASSERT_GT(w.x_now, 80.0);
  // 18 m away, 2 m above the sensor: 6 deg up, inside the field of view now.
  EXPECT_TRUE(w.observed(w.x_now, 4.0, /*moving=*/true));
}

TEST(LidarCoverage, FacadeAboveTheTopBeamIsObservedOnlyFromFarBack) {
  WallScene w;
  // 12 m high (10 m above the sensor) abeam: 29 deg up now; the top beam
  // reaches it from about 50 m back (10 / tan 10.67 = 53 m slant), which the
  // 20 s window holds and a 2 s window does not.
  EXPECT_FALSE(w.observed(w.x_now, 12.0, /*moving=*/true));
  EXPECT_TRUE(w.observed(w.x_now, 12.0));
  EXPECT_FALSE(w.observed(w.x_now, 12.0, false, 2.0));
  // 30 m high: under 10.67 deg only from 149 m away, beyond the 100 m range.
  EXPECT_FALSE(w.observed(w.x_now, 30.0));
}

TEST(LidarCoverage, HiddenBehindAnObjectIsNotObserved) {
  WallScene w;
  // A kiosk between the lane and the wall, 6 m high, 30 m long around the car.
  w.scene.statics.push_back(box(w.x_now - 15.0, w.x_now + 15.0, 5.0, 8.0, 6.0, 1));
  w.scene.build_index();
  w.scene.make_scratch(&w.scratch);
  EXPECT_FALSE(w.observed(w.x_now, 3.0, /*moving=*/true));  // from here the kiosk is in the way
  EXPECT_TRUE(w.observed(w.x_now, 3.0));                     // from far back the beam passes beside it
  // A point on the kiosk's own face, level with the sensor: observed from here.
  EXPECT_TRUE(point_observed_by_lidar(w.scene, w.rig, w.model, w.t_s, {w.x_now, 5.0, 2.0}, true, CoverageOptions{},
                                      &w.scratch));
}

}  // namespace
}  // namespace skyray::sim
