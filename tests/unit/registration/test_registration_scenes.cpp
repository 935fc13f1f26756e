// Built-in registration on analytic scenes: a structured street is tracked;
// the degenerate cases of issue 8 (featureless corridor, open field, too few
// points) are flagged and fall back to the AHRS + constant-velocity prediction
// in exactly the directions the LiDAR cannot see.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/unit/registration/registration_harness.hpp"

namespace skyray::test {
namespace {

TruePose at(double x, double y, double yaw = 0.0) { return TruePose{Eigen::Vector3d(x, y, 1.83), yaw}; }

TEST(RegistrationScenes, StructuredStreetIsTrackedWithoutFallback) {
  const Scene street = structured_street();
  RegistrationHarness h;
  ASSERT_EQ(h.status, Status::kOk);
  DriveStep last, ref;
  int fallbacks = 0;
  for (int k = 0; k < 30; ++k) {
    // 10 m/s, a lane change (0.6 m) and a slow turn (2 deg over the drive).
    auto pose = [](int i) { return at(1.0 * i, 0.6 * std::sin(0.1 * i), 0.0012 * i); };
    last = h.step(street, pose(k), pose(k + 1));
    ASSERT_EQ(last.result.status, Status::kOk);
    if (k > 0 && last.result.health.any_fallback()) ++fallbacks;
    if (k == 5) ref = last;
  }
  EXPECT_EQ(fallbacks, 0);
  // Motion from sweep 5 on (the first sweep enters the map without translation
  // de-skew: no velocity is known yet; that start-up offset is constant).
  const Eigen::Vector3d est = last.est_in_start_frame - ref.est_in_start_frame, tru = last.truth.pos - ref.truth.pos;
  EXPECT_LT((est - tru).norm(), 0.05) << est.transpose() << " vs " << tru.transpose();
  EXPECT_GT(last.result.ground_points, 100u);
}

TEST(RegistrationScenes, MotionCompensationRemovesSweepSkew) {
  // Accelerating from 10 to 20 m/s while turning 3 deg/s: a rigid sweep is
  // 1-2 m longer at its end and the skew changes every sweep.
  const Scene street = structured_street();
  auto pose = [](int i) { return at(1.0 * i + 0.025 * i * i, 0.0, 0.0052 * i); };
  double err[2] = {0, 0};
  for (int with_times = 0; with_times < 2; ++with_times) {
    RegistrationHarness h;
    DriveStep last, ref;
    for (int k = 0; k < 20; ++k) {
      last = h.step(street, pose(k), pose(k + 1), with_times == 1);
      if (k == 5) ref = last;
    }
    err[with_times] = ((last.est_in_start_frame - ref.est_in_start_frame) - (last.truth.pos - ref.truth.pos)).norm();
  }
  EXPECT_LT(err[1], 0.1);  // measured 0.066 m over 36 m
  EXPECT_LT(err[1], err[0]) << "without times " << err[0] << " m, with " << err[1] << " m";
}

TEST(RegistrationScenes, FeaturelessCorridorIsFlaggedAndOnlyTheAxisFallsBack) {
  const Scene c = corridor();
  RegistrationHarness h;
  // 1 m per frame along the corridor and a 0.2 m sideways step at frame 14:
  // the LiDAR sees the step but nothing along the corridor.
  std::vector<TruePose> truth;
  for (int k = 0; k <= 20; ++k) truth.push_back(at(k, k >= 14 ? 0.2 : 0.0));
  std::vector<DriveStep> steps;
  for (int k = 0; k < 20; ++k) steps.push_back(h.step(c, truth[k], truth[k + 1]));
  for (int k = 3; k < 20; ++k) {
    const RegistrationResult& r = steps[k].result;
    EXPECT_TRUE(r.health.degenerate) << k;
    EXPECT_FALSE(r.health.too_few_points) << k;
    EXPECT_EQ(r.degenerate_directions, 1u) << k;
    EXPECT_GT(std::fabs(r.weakest_direction(3)), 0.99) << k << ": weakest direction is not along the corridor";
  }
  // Along the corridor the pose is the prediction: constant velocity, which
  // was never observable here (0), so the estimate stays put instead of being
  // pulled anywhere by noise; the flag says so.
  for (int k = 3; k < 20; ++k) EXPECT_NEAR(steps[k].est_in_start_frame.x(), 0.0, 0.01) << k;
  // Across it: the step is measured.
  EXPECT_NEAR(steps[19].est_in_start_frame.y(), 0.2, 0.03);
  EXPECT_NEAR(steps[19].est_in_start_frame.z(), 1.83, 0.03);
}

TEST(RegistrationScenes, OpenFieldIsFlaggedWithTheHorizontalDirectionsDegenerate) {
  const Scene field = open_field();
  RegistrationHarness h;
  std::vector<DriveStep> steps;
  for (int k = 0; k < 12; ++k) steps.push_back(h.step(field, at(0.8 * k, 0.0), at(0.8 * (k + 1), 0.0)));
  for (int k = 3; k < 12; ++k) {
    EXPECT_TRUE(steps[k].result.health.degenerate) << k;
    // x, y and yaw are unobservable from a plane.
    EXPECT_GE(steps[k].result.degenerate_directions, 3u) << k;
    EXPECT_NEAR(steps[k].est_in_start_frame.z(), 1.83, 0.02) << k;  // the road still fixes the height
  }
}

TEST(RegistrationScenes, TooFewPointsFallsBackToThePredictionAndIsNotMapped) {
  const Scene street = structured_street();
  RegistrationHarness h;
  for (int k = 0; k < 5; ++k) h.step(street, at(1.0 * k, 0.0), at(1.0 * (k + 1), 0.0));
  const std::uint32_t frames_before = h.reg.local_map().frames();
  const DriveStep s = h.step(street, at(5.0, 0.0), at(6.0, 0.0), true, 250);  // 250 points
  EXPECT_TRUE(s.result.health.too_few_points);
  EXPECT_TRUE(s.result.health.any_fallback());
  EXPECT_EQ(h.reg.local_map().frames(), frames_before);
  EXPECT_NEAR(s.est_in_start_frame.x(), 5.0, 0.05);  // prediction = 1 m per frame
  // The next full sweep registers normally again.
  const DriveStep next = h.step(street, at(6.0, 0.0), at(7.0, 0.0));
  EXPECT_FALSE(next.result.health.any_fallback());
  EXPECT_NEAR(next.est_in_start_frame.x(), 6.0, 0.05);
}

TEST(RegistrationScenes, RejectsBadInputWithoutChangingState) {
  const Scene street = structured_street();
  RegistrationHarness h;
  h.step(street, at(0, 0), at(1, 0));
  RegistrationInput in;
  in.t_s = 1000.0;  // not after the previous sweep
  EXPECT_EQ(h.reg.register_frame(in).status, Status::kInvalidArgument);
  in.t_s = 1001.0;
  in.have_attitude = true;
  in.q_enu_body = Eigen::Quaterniond(0, 0, 0, 0);
  EXPECT_EQ(h.reg.register_frame(in).status, Status::kInvalidArgument);
  EXPECT_EQ(h.reg.frames(), 1u);
}

}  // namespace
}  // namespace skyray::test
