// LOS / NLOS / reflector classification on a tiny synthetic street: two
// parallel walls, map frame = ENU, antenna at the LiDAR origin.
//   east wall x = +10 m, 5 m above the antenna; west wall x = -10 m, 30 m tall.
// Hand-computed references:
//   * satellite east at 20 deg: the direct ray is at 10 tan 20 = 3.64 m < 5 m
//     when it meets the east wall -> blocked;
//   * its specular reflection on the west wall (distance d = 10 m) is clear
//     (the return leg passes x = +10 m at 3.64 + 20 tan 20 = 10.9 m > 5 m):
//     delay = 2 d cos(el) = 18.794 m (docs/algorithms.md section 3);
//     the paper's eq. 6 read literally gives 2 |P| cos(el) with
//     |P| = d / cos(el) -> 2 d = 20.0 m;
//   * satellite east at 40 deg passes the east wall at 8.4 m > 5 m -> LOS;
//   * with only a 1 m low wall below the antenna, any ray starts above the
//     map -> LOS_DEFAULT.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <memory>
#include <vector>

#include "core/map/map_storage.hpp"
#include "core/pipeline/nlos_classifier.hpp"
#include "core/pipeline/nlos_pipeline.hpp"

namespace skyray {
namespace {

constexpr double kPi = 3.14159265358979323846;
double rad(double d) { return d * kPi / 180.0; }

using Storage = StaticMapStorage<2, 120000, 1u << 18>;

void add_wall(std::vector<LidarPoint>* pts, double x_m, double y0, double y1, double z0, double z1) {
  for (double y = y0; y <= y1; y += 0.2)
    for (double z = z0; z <= z1; z += 0.2)
      pts->push_back({static_cast<float>(x_m), static_cast<float>(y), static_cast<float>(z)});
}

/// skyray mode for these frames. They are point grids, not scans: their
/// "highest beam" would be the west wall's top (72 deg up), and under it the
/// east wall's top lies well inside that field of view, so the field-of-view
/// rule of (b) would call the space above the east wall observed. These tests
/// are about the column rule itself, so that rule is off (it has its own test
/// with a real beam pattern, test_map_beyond_paper).
PipelineParams skyray_grid_frames() {
  PipelineParams p = PipelineParams::skyray_mode();
  p.map.fov_marks_observed_top = false;
  return p;
}

struct Street {
  std::unique_ptr<Storage> storage = std::make_unique<Storage>();
  SlidingWindowMap map;
  PipelineParams params;
  /// r_map_enu: the map frame's orientation; the walls are built in ENU and
  /// rotated into it, so every verdict must come out as for the identity.
  /// kWide: a 40 m wall 15 m west and an 8 m one 20 m east (the leg test below).
  enum Layout { kTwoWalls, kLowOnly, kWide };
  explicit Street(const PipelineParams& p, Layout layout = kTwoWalls,
                  const Eigen::Matrix3d& r_map_enu = Eigen::Matrix3d::Identity())
      : params(p), r_map_enu_(r_map_enu) {
    EXPECT_EQ(map.init(p.map, storage->view()), Status::kOk);
    std::vector<LidarPoint> pts;
    if (layout == kLowOnly) {
      add_wall(&pts, 10.0, -30.0, 30.0, -1.5, -0.6);
    } else if (layout == kWide) {
      add_wall(&pts, 20.0, -40.0, 40.0, -1.5, 8.0);
      add_wall(&pts, -15.0, -40.0, 40.0, -1.5, 40.0);
    } else {
      add_wall(&pts, 10.0, -40.0, 40.0, -1.5, 5.0);
      add_wall(&pts, -10.0, -40.0, 40.0, -1.5, 30.0);
    }
    for (LidarPoint& q : pts) {
      const Eigen::Vector3d m = r_map_enu * Eigen::Vector3d(q.x_m, q.y_m, q.z_m);
      q = {static_cast<float>(m.x()), static_cast<float>(m.y()), static_cast<float>(m.z())};
    }
    LidarFrameInput in;
    in.points = Span<const LidarPoint>(pts.data(), pts.size());
    const InsertReport r = map.insert_frame(in);
    EXPECT_EQ(r.status, Status::kOk);
    EXPECT_EQ(r.stored_points, pts.size());
  }
  RayVerdict classify(double az_deg, double el_deg) const {
    const RayMarcher marcher(map);
    return classify_ray(marcher, map, Eigen::Vector3d::Zero(), r_map_enu_, rad(az_deg), rad(el_deg), params);
  }
  Eigen::Matrix3d r_map_enu_;
};

TEST(NlosClassifier, BlockedRayWithMirrorWallIsCorrectedByTheSpecularDelay) {
  // The reflected leg passes 5.9 m above the 5 m east wall. This one synthetic frame
  // has no carving beam above that wall: by the column rule alone (field-of-view
  // rule off) the leg is "likely blocked" and nothing is corrected (checked first).
  // In skyray mode the field-of-view rule sees the east wall's top far below the
  // frame's highest return (the west wall's top), so the space above it counts as
  // observed and the leg is clear.
  EXPECT_EQ(Street(skyray_grid_frames()).classify(90.0, 20.0).cls, SatClass::kNlosDeweighted);
  const Street s(PipelineParams::skyray_mode());
  const RayVerdict v = s.classify(90.0, 20.0);
  ASSERT_EQ(v.status, Status::kOk);
  EXPECT_EQ(v.outcome, RayOutcome::kNlos);
  ASSERT_EQ(v.cls, SatClass::kNlosCorrected);
  EXPECT_NEAR(v.delay_m, 2.0 * 10.0 * std::cos(rad(20.0)), 0.6);  // 18.79 m
  // The block is where the ray meets the east wall: 10 / cos 20 = 10.64 m along it.
  EXPECT_NEAR(v.block_distance_m, 10.64, 1.0);
  // The reflection point, relative to the antenna in ENU: on the west wall at
  // the specular height 10 tan 20 = 3.64 m, straight west (within a voxel + 0.2 m).
  EXPECT_NEAR(v.reflector_offset_enu_m.x(), -10.0, 0.7);
  EXPECT_NEAR(v.reflector_offset_enu_m.y(), 0.0, 0.7);
  EXPECT_NEAR(v.reflector_offset_enu_m.z(), 10.0 * std::tan(rad(20.0)), 0.7);
}

TEST(NlosClassifier, ReflectorOffsetIsInEnuWhateverTheMapFrame) {
  // The same street in a map frame turned 90 deg about up (ENU east is map +y,
  // ENU north map -x): class, delay and the ENU offset of the reflector must be
  // those of the identity frame (a missing transpose would put it north or south).
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.5 * kPi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const RayVerdict a = Street(PipelineParams::skyray_mode()).classify(90.0, 20.0);
  const RayVerdict b = Street(PipelineParams::skyray_mode(), Street::kTwoWalls, r).classify(90.0, 20.0);
  ASSERT_EQ(a.cls, SatClass::kNlosCorrected);
  ASSERT_EQ(b.cls, SatClass::kNlosCorrected);
  EXPECT_NEAR(b.delay_m, a.delay_m, 0.6);
  EXPECT_NEAR(b.reflector_offset_enu_m.x(), -10.0, 0.7);
  EXPECT_NEAR(b.reflector_offset_enu_m.y(), 0.0, 0.7);
  EXPECT_NEAR(b.reflector_offset_enu_m.z(), 10.0 * std::tan(rad(20.0)), 0.7);
}

TEST(NlosClassifier, PaperModeUsesEquationSixLiterally) {
  const Street s(PipelineParams::paper_mode());
  const RayVerdict v = s.classify(90.0, 20.0);
  ASSERT_EQ(v.cls, SatClass::kNlosCorrected);
  EXPECT_NEAR(v.delay_m, 20.0, 0.8);
}

TEST(NlosClassifier, RayAboveTheLowWallIsLosInPaperMode) {
  const Street s(PipelineParams::paper_mode());
  const RayVerdict v = s.classify(90.0, 40.0);
  EXPECT_EQ(v.outcome, RayOutcome::kLos);
  EXPECT_EQ(v.cls, SatClass::kLos);
  EXPECT_FALSE(v.has_delay);
}

TEST(NlosClassifier, SkyrayModeDistrustsAWallTopNeverSeenFromAbove) {
  // The ray passes 3.4 m above the east wall's top (7 voxels), and nothing in
  // the window ever observed that space free: beyond-paper (b) calls it likely
  // blocked, so the satellite is treated as NLOS.
  const Street s(skyray_grid_frames());
  const RayVerdict v = s.classify(90.0, 40.0);
  EXPECT_EQ(v.outcome, RayOutcome::kLikelyBlocked);
  EXPECT_TRUE(is_nlos(v.cls));
  // Well above the column's depth (8 voxels = 4 m over the top) it is LOS again:
  // at 60 deg the ray crosses x = 10 m at 17.3 m, 12 m above the top.
  EXPECT_EQ(s.classify(90.0, 60.0).cls, SatClass::kLos);
}

TEST(NlosClassifier, ReflectorLegLooksDeeperForUnobservedTops) {
  // kWide street, satellite east at 20 deg: the direct ray meets the 8 m east
  // wall at 20 tan 20 = 7.28 m (blocked). The specular point on the west wall is
  // at 15 tan 20 = 5.46 m; its leg toward the satellite crosses x = 20 m at
  // 5.46 + 35 tan 20 = 18.2 m, 10.2 m (20 voxels) above that wall's top, which
  // no beam of this frame observed. With the detection depth (16 voxels, 8 m)
  // the leg is clear and the satellite corrected by 2 x 15 cos 20 = 28.2 m; a
  // 40-voxel look-down finds the unobserved top under the leg, so the leg may be
  // blocked and the satellite is de-weighted instead.
  PipelineParams p = skyray_grid_frames();
  p.map.clearance_column_depth_voxels = 0;
  const RayVerdict shallow = Street(p, Street::kWide).classify(90.0, 20.0);
  ASSERT_EQ(shallow.cls, SatClass::kNlosCorrected);
  EXPECT_NEAR(shallow.delay_m, 2.0 * 15.0 * std::cos(rad(20.0)), 0.6);
  p.map.clearance_column_depth_voxels = 40;
  const RayVerdict deep = Street(p, Street::kWide).classify(90.0, 20.0);
  EXPECT_EQ(deep.cls, SatClass::kNlosDeweighted);
  EXPECT_FALSE(deep.has_delay);
}

TEST(NlosClassifier, BlockedWithoutAnyClearReflectorIsDeweighted) {
  // West at 20 deg: blocked by the 30 m wall; a reflection would need the east
  // wall, whose return leg toward the west satellite hits the 30 m wall again.
  const Street s(skyray_grid_frames());
  const RayVerdict v = s.classify(270.0, 20.0);
  EXPECT_EQ(v.outcome, RayOutcome::kNlos);
  EXPECT_EQ(v.cls, SatClass::kNlosDeweighted);
  EXPECT_FALSE(v.has_delay);
}

TEST(NlosClassifier, EmptySkyAboveTheMapIsLosByDefault) {
  const Street s(skyray_grid_frames(), Street::kLowOnly);
  EXPECT_EQ(s.classify(90.0, 40.0).cls, SatClass::kLosDefault);
  EXPECT_EQ(s.classify(0.0, 15.0).cls, SatClass::kLosDefault);
}

}  // namespace
}  // namespace skyray

namespace skyray {
namespace {

// demote_unchecked_corrections: unknowns are 3 + one clock per constellation
// among the usable satellites (not below the mask, with an ephemeris).
TEST(CorrectionRedundancy, NoCorrectionWithoutASpareMeasurement) {
  auto out = std::make_unique<EpochOutput>();
  const GnssSystem sys[7] = {GnssSystem::kGps,    GnssSystem::kGalileo, GnssSystem::kBeidou, GnssSystem::kBeidou,
                             GnssSystem::kBeidou, GnssSystem::kBeidou,  GnssSystem::kGps};
  out->n = 7;
  for (int i = 0; i < 7; ++i) {
    out->sats[i].sat = SatId{sys[i], static_cast<std::uint8_t>(i + 1)};
    out->sats[i].cls = SatClass::kLos;
  }
  out->sats[2].cls = SatClass::kNlosCorrected;
  out->sats[2].has_delay = true;
  out->sats[2].delay_m = 7.8;
  out->sats[3].cls = SatClass::kNlosDeweighted;
  out->sats[6].cls = SatClass::kBelowMask;  // not usable: GPS still counts through sats[0]
  out->n_usable = 6;
  out->n_nlos = 2;
  out->n_corrected = 1;
  // 6 usable of G, E, C: 3 + 3 unknowns, none to spare.
  EXPECT_EQ(demote_unchecked_corrections(out.get(), 0), 0);  // off
  EXPECT_EQ(demote_unchecked_corrections(out.get(), 1), 1);
  EXPECT_EQ(out->sats[2].cls, SatClass::kNlosDeweighted);
  EXPECT_FALSE(out->sats[2].has_delay);
  EXPECT_EQ(out->sats[2].delay_m, 0.0);
  EXPECT_EQ(out->sats[3].cls, SatClass::kNlosDeweighted);
  EXPECT_EQ(out->n_corrected, 0);
  // Galileo's only satellite below the mask, the second GPS one above it: 6 usable
  // of G, C, one to spare.
  out->sats[2].cls = SatClass::kNlosCorrected;
  out->sats[2].has_delay = true;
  out->sats[2].delay_m = 7.8;
  out->n_corrected = 1;
  out->sats[1].cls = SatClass::kBelowMask;
  out->sats[6].cls = SatClass::kLos;
  out->n_usable = 6;
  EXPECT_EQ(demote_unchecked_corrections(out.get(), 1), 0);
  EXPECT_EQ(out->sats[2].cls, SatClass::kNlosCorrected);
  EXPECT_EQ(demote_unchecked_corrections(out.get(), 2), 1);
  EXPECT_EQ(out->n_corrected, 0);
  // QZSS shares the GPS receiver clock in the solver: a seventh usable satellite
  // from it adds a spare measurement, not an unknown (G, C: 7 - 5 = 2).
  out->sats[2].cls = SatClass::kNlosCorrected;
  out->sats[2].has_delay = true;
  out->sats[2].delay_m = 7.8;
  out->n_corrected = 1;
  out->sats[1].sat = SatId{GnssSystem::kQzss, 2};
  out->sats[1].cls = SatClass::kLos;
  out->n_usable = 7;
  EXPECT_EQ(demote_unchecked_corrections(out.get(), 2), 0);
  EXPECT_EQ(out->sats[2].cls, SatClass::kNlosCorrected);
}

/// An epoch of 3 satellites: 0 corrected from a seen face (9 m), 1 corrected
/// from an extended wall (14 m), 2 LOS; 8 usable, 4 of them called NLOS.
std::unique_ptr<EpochOutput> seen_and_extended_corrections() {
  auto out = std::make_unique<EpochOutput>();
  out->n = 3;
  out->sats[0].cls = SatClass::kNlosCorrected;
  out->sats[0].has_delay = true;
  out->sats[0].delay_m = 9.0;
  out->sats[1].cls = SatClass::kNlosCorrected;
  out->sats[1].has_delay = true;
  out->sats[1].delay_m = 14.0;
  out->sats[1].extended_wall = true;
  out->sats[2].cls = SatClass::kLos;
  out->n_corrected = 2;
  out->n_usable = 8;
  out->n_nlos = 4;
  return out;
}

TEST(ExtendedWallGate, CorrectionsFromExtendedWallsNeedARedundantFix) {
  auto out = seen_and_extended_corrections();  // the seen face's correction is always kept here
  EXPECT_EQ(demote_extended_wall_corrections(out.get(), 8, 4), 0);
  EXPECT_EQ(out->sats[1].cls, SatClass::kNlosCorrected);
  out->n_nlos = 5;  // only 3 called LOS: the fix is not anchored by clean ranges
  EXPECT_EQ(demote_extended_wall_corrections(out.get(), 8, 4), 1);
  EXPECT_EQ(out->sats[1].cls, SatClass::kNlosDeweighted);
  EXPECT_EQ(out->n_corrected, 1);
  out->sats[1].cls = SatClass::kNlosCorrected;
  out->sats[1].has_delay = true;
  out->sats[1].delay_m = 14.0;
  out->n_corrected = 2;
  out->n_nlos = 4;
  out->n_usable = 7;
  EXPECT_EQ(demote_extended_wall_corrections(out.get(), 8, 4), 1);
  EXPECT_EQ(out->sats[0].cls, SatClass::kNlosCorrected);
  EXPECT_EQ(out->sats[0].delay_m, 9.0);
  EXPECT_EQ(out->sats[1].cls, SatClass::kNlosDeweighted);
  EXPECT_FALSE(out->sats[1].has_delay);
  EXPECT_EQ(out->sats[1].delay_m, 0.0);
  EXPECT_EQ(out->sats[2].cls, SatClass::kLos);
  EXPECT_EQ(out->n_corrected, 1);
}

TEST(SmallEpochGate, EveryCorrectionNeedsEnoughUsableSatellites) {
  auto out = seen_and_extended_corrections();
  out->n_nlos = 6;  // how many are called LOS does not matter to this gate
  EXPECT_EQ(demote_small_epoch_corrections(out.get(), 8), 0);
  EXPECT_EQ(out->sats[0].cls, SatClass::kNlosCorrected);
  EXPECT_EQ(out->n_corrected, 2);
  out->n_usable = 7;
  EXPECT_EQ(demote_small_epoch_corrections(out.get(), 0), 0);  // off
  EXPECT_EQ(out->n_corrected, 2);
  EXPECT_EQ(demote_small_epoch_corrections(out.get(), 8), 2);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(out->sats[i].cls, SatClass::kNlosDeweighted);
    EXPECT_FALSE(out->sats[i].has_delay);
    EXPECT_EQ(out->sats[i].delay_m, 0.0);
  }
  EXPECT_EQ(out->sats[2].cls, SatClass::kLos);
  EXPECT_EQ(out->n_corrected, 0);
  // The presets: skyray mode gates at 8, the paper's rules do not gate.
  EXPECT_EQ(PipelineParams::skyray_mode().correction_min_usable, 8);
  EXPECT_EQ(PipelineParams::paper_mode().correction_min_usable, 0);
}

}  // namespace
}  // namespace skyray
