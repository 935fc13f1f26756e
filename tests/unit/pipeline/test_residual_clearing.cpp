// The CR-WLS residual checks of NlosPipeline::validate_corrections, on one
// noise-free synthetic epoch (tests/unit/core/spp_fixture.hpp) and a map holding
// a single wall between the antenna and one satellite. The map calls that
// satellite NLOS without a reflector (the wall's face looks away from it); the
// leave-one-out residual then decides: a clean range is taken back to LOS, a
// range 30 m long stays de-weighted, truth labels are never overruled, and the
// test is off without enough map-LOS satellites or in paper mode.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "core/map/map_storage.hpp"
#include "core/pipeline/nlos_pipeline.hpp"
#include "tests/unit/core/spp_fixture.hpp"

namespace skyray {
namespace {

using Storage = StaticMapStorage<2, 40000, 1u << 16>;

class ResidualClearing : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(test::make_synthetic_epoch(&s_));
    t_s_ = s_.epoch.time.to_seconds();
    track_.resize(3);  // a standing vehicle, samples within max_extrapolation_s of the epoch
    for (int k = 0; k < 3; ++k) track_[static_cast<std::size_t>(k)].t_s = t_s_ + 0.05 * (k - 1);
    // Azimuth/elevation of every satellite from the truth position: the wall is
    // put in front of the lowest one.
    const Geodetic origin = ecef_to_geodetic(s_.truth_ecef);
    SppOptions o;
    o.ionosphere = o.troposphere = false;
    SppSolver solver(o);
    SppSolution sol;
    ASSERT_NE(solver.solve(s_.epoch, s_.nav.view(), {}, &sol), Status::kNotFound);
    double best_el = 10.0;
    for (int i = 0; i < s_.epoch.n; ++i) {
      const AzEl ae = line_of_sight_az_el(origin, (sol.sats[i].sat_pos_ecef_m - s_.truth_ecef).normalized());
      if (ae.el_rad > 20.0 * kDegToRad && ae.el_rad < best_el) best_el = ae.el_rad, target_ = i, az_ = ae.az_rad;
    }
    ASSERT_GE(target_, 0);
    // A wall 12 m away across the satellite's azimuth, 16 m wide, up to 40 m:
    // the direct ray meets it at 12 tan(el) < 40 m.
    const Eigen::Vector3d toward(std::sin(az_), std::cos(az_), 0.0);  // ENU: east, north
    const Eigen::Vector3d across(std::cos(az_), -std::sin(az_), 0.0);
    for (double a = -8.0; a <= 8.0; a += 0.25)
      for (double z = -1.0; z <= 40.0; z += 0.25) {
        const Eigen::Vector3d p = 12.0 * toward + a * across + Eigen::Vector3d(0, 0, z);
        wall_.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
      }
  }

  /// Runs the epoch; returns the target satellite's verdict.
  SatVerdict run(PipelineParams params, const ObsEpoch& epoch, Span<const OracleLabel> oracle = {}) {
    params.spp.ionosphere = params.spp.troposphere = false;  // the synthetic ranges carry no atmosphere
    params.spp.systems = kMaskAllSystems;
    PipelineSensors sensors;
    sensors.odometry = Span<const TimedPose>(track_.data(), track_.size());
    sensors.attitude = Span<const TimedPose>(track_.data(), track_.size());
    EXPECT_EQ(pipeline_->init(params, storage_->view(), sensors), Status::kOk);
    const InsertReport ins = pipeline_->insert_frame(t_s_, Span<const LidarPoint>(wall_.data(), wall_.size()));
    EXPECT_EQ(ins.status, Status::kOk);
    EXPECT_GT(ins.stored_points, 1000u);
    EXPECT_EQ(pipeline_->process_epoch(epoch, s_.nav.view(), oracle, out_.get()), Status::kOk);
    return out_->sats[target_];
  }

  /// Map-LOS satellites CR-WLS used in the last run (those above the mask).
  int map_los_used() const {
    int k = 0;
    for (int i = 0; i < out_->n; ++i)
      k += (out_->sats[i].cls == SatClass::kLos || out_->sats[i].cls == SatClass::kLosDefault) &&
           out_->sats[i].weight[static_cast<int>(Method::kCrWls)] > 0.0;
    return k;
  }

  /// The number of map-LOS satellites of this epoch (clearing off, so the target stays NLOS).
  int others() {
    PipelineParams off = PipelineParams::skyray_mode();
    off.nlos_clear_residual_m = 0.0;
    run(off, s_.epoch);
    return map_los_used();
  }

  test::SyntheticEpoch s_;
  double t_s_ = 0.0;
  std::vector<TimedPose> track_;
  std::vector<LidarPoint> wall_;
  int target_ = -1;
  double az_ = 0.0;
  std::unique_ptr<Storage> storage_ = std::make_unique<Storage>();
  std::unique_ptr<NlosPipeline> pipeline_ = std::make_unique<NlosPipeline>();
  std::unique_ptr<EpochOutput> out_ = std::make_unique<EpochOutput>();
};

PipelineParams with_min_los(int n) {
  PipelineParams p = PipelineParams::skyray_mode();
  p.nlos_clear_min_los = static_cast<std::uint32_t>(n);
  return p;
}

TEST_F(ResidualClearing, CleanRangeBehindTheWallIsTakenBackToLos) {
  const int los = others();  // every other satellite above the mask: nothing else is in the map
  ASSERT_GE(los, 5);
  // The map alone: the wall blocks the target, no reflector.
  PipelineParams off = with_min_los(los);
  off.nlos_clear_residual_m = 0.0;
  const SatVerdict map_only = run(off, s_.epoch);
  ASSERT_EQ(map_only.cls, SatClass::kNlosDeweighted);
  EXPECT_FALSE(map_only.residual_cleared);

  const SatVerdict cleared = run(with_min_los(los), s_.epoch);
  EXPECT_EQ(cleared.cls, SatClass::kLos);
  EXPECT_TRUE(cleared.residual_cleared);
  EXPECT_FALSE(cleared.has_delay);
  EXPECT_EQ(out_->n_residual_cleared, 1u);
  EXPECT_EQ(out_->n_nlos, 0u);
  // CR-WLS was solved again with the satellite at full weight.
  EXPECT_GT(out_->sats[target_].weight[static_cast<int>(Method::kCrWls)],
            map_only.weight[static_cast<int>(Method::kCrWls)]);
}

TEST_F(ResidualClearing, LongRangeStaysDeweighted) {
  ObsEpoch reflected = s_.epoch;
  reflected.sats[target_].sig[0].pr_m += 30.0;  // the excess path of a reflection
  const SatVerdict v = run(with_min_los(others()), reflected);
  EXPECT_EQ(v.cls, SatClass::kNlosDeweighted);
  EXPECT_FALSE(v.residual_cleared);
  EXPECT_EQ(out_->n_nlos, 1u);
}

TEST_F(ResidualClearing, NeedsEnoughMapLosSatellitesAndSkyrayMode) {
  // One map-LOS satellite short of the minimum: the fix is not trusted to judge.
  const int los = others();
  EXPECT_EQ(run(with_min_los(los + 1), s_.epoch).cls, SatClass::kNlosDeweighted);
  EXPECT_EQ(run(with_min_los(los), s_.epoch).cls, SatClass::kLos);
  // A range the others cannot check (freedom 1 - h below the minimum) is left alone.
  PipelineParams strict = with_min_los(los);
  strict.nlos_clear_min_freedom = 1.0;
  EXPECT_EQ(run(strict, s_.epoch).cls, SatClass::kNlosDeweighted);
  // The paper's rules have no residual test.
  PipelineParams paper = PipelineParams::paper_mode();
  paper.nlos_clear_min_los = static_cast<std::uint32_t>(los);
  EXPECT_TRUE(is_nlos(run(paper, s_.epoch).cls));
}

TEST_F(ResidualClearing, TruthLabelsAreNeverOverruled) {
  const int los = others();
  std::vector<OracleLabel> labels(static_cast<std::size_t>(s_.epoch.n), OracleLabel::kClear);
  labels[static_cast<std::size_t>(target_)] = OracleLabel::kBlocked;
  const SatVerdict v = run(with_min_los(los), s_.epoch, Span<const OracleLabel>(labels.data(), labels.size()));
  EXPECT_EQ(v.cls, SatClass::kNlosDeweighted);
  EXPECT_FALSE(v.residual_cleared);
}

}  // namespace
}  // namespace skyray
