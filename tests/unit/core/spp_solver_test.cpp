#include <gtest/gtest.h>

#include <vector>

#include "core/solver/spp_solver.hpp"
#include "tests/unit/core/spp_fixture.hpp"

namespace skyray {
namespace {

SppOptions clean_options() {
  SppOptions o;
  o.ionosphere = false;  // the synthetic ranges carry no atmosphere
  o.troposphere = false;
  o.elevation_mask_rad = 10.0 * kDegToRad;
  return o;
}

TEST(SppSolver, RecoversTruthFromEarthCentre) {
  test::SyntheticEpoch s;
  ASSERT_TRUE(test::make_synthetic_epoch(&s));
  for (WeightingMode w : {WeightingMode::kRtklib, WeightingMode::kGoGps}) {
    SppOptions o = clean_options();
    o.weighting = w;
    SppSolver solver(o);
    SppSolution sol;
    ASSERT_EQ(solver.solve(s.epoch, s.nav.view(), {}, &sol), Status::kOk);
    EXPECT_LT((sol.pos_ecef_m - s.truth_ecef).norm(), 0.02);
    EXPECT_NEAR(sol.clock_m[0] / kSpeedOfLight_mps, s.clock_bias_s, 1e-10);
    EXPECT_EQ(sol.n_used, s.epoch.n);
    EXPECT_LT(sol.chi_square, 1e-3);
    EXPECT_GT(sol.dops.gdop, 1.0);
    EXPECT_LE(sol.dops.hdop, sol.dops.pdop);
  }
}

TEST(SppSolver, DelayCorrectionWeightAndExclusion) {
  test::SyntheticEpoch s;
  ASSERT_TRUE(test::make_synthetic_epoch(&s));
  const int n = s.epoch.n;
  s.epoch.sats[0].sig[0].pr_m += 30.0;  // an NLOS-like excess path
  SppOptions o = clean_options();
  o.gate = GateMode::kNone;
  SppSolver solver(o);
  SppSolution biased, corrected, excluded, deweighted;
  solver.solve(s.epoch, s.nav.view(), {}, &biased);
  EXPECT_GT((biased.pos_ecef_m - s.truth_ecef).norm(), 1.0);
  std::vector<MeasurementAdjust> adj(static_cast<std::size_t>(n));
  adj[0].delay_m = 30.0;  // eq. 6 correction exactly right
  solver.reset();
  ASSERT_EQ(solver.solve(s.epoch, s.nav.view(), Span<const MeasurementAdjust>(adj.data(), adj.size()), &corrected), Status::kOk);
  EXPECT_LT((corrected.pos_ecef_m - s.truth_ecef).norm(), 0.02);
  adj[0] = MeasurementAdjust{};
  adj[0].exclude = true;
  ASSERT_EQ(solver.solve(s.epoch, s.nav.view(), Span<const MeasurementAdjust>(adj.data(), adj.size()), &excluded), Status::kOk);
  EXPECT_EQ(excluded.sats[0].use, SatUse::kExcludedByCaller);
  EXPECT_EQ(excluded.n_used, n - 1);
  EXPECT_LT((excluded.pos_ecef_m - s.truth_ecef).norm(), 0.02);
  adj[0] = MeasurementAdjust{};
  adj[0].weight_scale = 0.01;  // K_w-style de-weighting pulls the error down
  ASSERT_EQ(solver.solve(s.epoch, s.nav.view(), Span<const MeasurementAdjust>(adj.data(), adj.size()), &deweighted), Status::kOk);
  EXPECT_LT((deweighted.pos_ecef_m - s.truth_ecef).norm(), (biased.pos_ecef_m - s.truth_ecef).norm());
  // Wrong-size adjust span is refused, not read past.
  EXPECT_EQ(solver.solve(s.epoch, s.nav.view(), Span<const MeasurementAdjust>(adj.data(), 2), &deweighted),
            Status::kInvalidArgument);
}

TEST(SppSolver, LeverageGivesTheLeaveOneOutResidual) {
  // The hat-matrix diagonal is what lets the pipeline read a residual as a range
  // error: a fix absorbs h_ii of a measurement's own error, so r / (1 - h) is the
  // error against the fix of the others. Noise-free ranges, one 30 m excess path.
  test::SyntheticEpoch s;
  ASSERT_TRUE(test::make_synthetic_epoch(&s));
  s.epoch.sats[0].sig[0].pr_m += 30.0;
  SppOptions o = clean_options();
  o.gate = GateMode::kNone;
  SppSolver solver(o);
  SppSolution sol;
  ASSERT_EQ(solver.solve(s.epoch, s.nav.view(), {}, &sol), Status::kOk);
  double trace = 0.0;
  for (int i = 0; i < s.epoch.n; ++i) {
    ASSERT_EQ(sol.sats[i].use, SatUse::kUsed);
    EXPECT_GT(sol.sats[i].leverage, 0.0);
    EXPECT_LT(sol.sats[i].leverage, 1.0);
    trace += sol.sats[i].leverage;
  }
  // trace(H) = number of states the measurements determine: position + the GPS clock.
  EXPECT_NEAR(trace, 4.0, 1e-6);
  // The biased range's own residual is shrunk by the fix it pulled...
  EXPECT_LT(sol.sats[0].residual_m, 30.0 - 1.0);
  // ...and the leave-one-out residual recovers the whole excess path.
  EXPECT_NEAR(sol.sats[0].residual_m / (1.0 - sol.sats[0].leverage), 30.0, 0.05);
  // De-weighting a measurement lowers its leverage.
  std::vector<MeasurementAdjust> adj(static_cast<std::size_t>(s.epoch.n));
  adj[0].weight_scale = 0.1;
  SppSolution dw;
  ASSERT_EQ(solver.solve(s.epoch, s.nav.view(), Span<const MeasurementAdjust>(adj.data(), adj.size()), &dw), Status::kOk);
  EXPECT_LT(dw.sats[0].leverage, sol.sats[0].leverage);
  EXPECT_NEAR(dw.sats[0].residual_m / (1.0 - dw.sats[0].leverage), 30.0, 0.05);
}

TEST(SppSolver, GateAndFaultExclusion) {
  test::SyntheticEpoch s;
  ASSERT_TRUE(test::make_synthetic_epoch(&s));
  ASSERT_GE(s.epoch.n, 7);
  // Realistic noise so the chi-square has a scale, plus one 80 m fault.
  const double noise[] = {0.8, -1.1, 0.4, 1.3, -0.6, 0.2, -0.9, 1.0, -0.3, 0.5, 0.7, -1.2};
  for (int i = 0; i < s.epoch.n; ++i) s.epoch.sats[i].sig[0].pr_m += noise[i % 12];
  s.epoch.sats[2].sig[0].pr_m += 80.0;
  SppOptions o = clean_options();
  SppSolver plain(o);
  SppSolution sol;
  EXPECT_EQ(plain.solve(s.epoch, s.nav.view(), {}, &sol), Status::kChiSquareFailed);
  EXPECT_TRUE(sol.converged);
  o.fde_max_exclusions = 2;
  SppSolver fde(o);
  ASSERT_EQ(fde.solve(s.epoch, s.nav.view(), {}, &sol), Status::kOk);
  EXPECT_EQ(sol.sats[2].use, SatUse::kExcludedByFde);
  EXPECT_LT((sol.pos_ecef_m - s.truth_ecef).norm(), 5.0);
  o.fde_max_exclusions = 0;
  o.gate = GateMode::kNone;
  SppSolver nogate(o);
  EXPECT_EQ(nogate.solve(s.epoch, s.nav.view(), {}, &sol), Status::kOk);
}

TEST(SppSolver, TooFewDuplicatesAndMasks) {
  test::SyntheticEpoch s;
  ASSERT_TRUE(test::make_synthetic_epoch(&s));
  SppSolver solver(clean_options());
  SppSolution sol;
  ObsEpoch few = s.epoch;
  few.n = 3;
  EXPECT_EQ(solver.solve(few, s.nav.view(), {}, &sol), Status::kTooFewSatellites);
  few.n = 0;
  EXPECT_EQ(solver.solve(few, s.nav.view(), {}, &sol), Status::kTooFewSatellites);
  // A duplicated satellite is rejected in both copies (RTKLIB rule).
  ObsEpoch dup = s.epoch;
  dup.sats[1] = dup.sats[0];
  solver.reset();
  ASSERT_EQ(solver.solve(dup, s.nav.view(), {}, &sol), Status::kOk);
  EXPECT_EQ(sol.sats[0].use, SatUse::kDuplicate);
  EXPECT_EQ(sol.sats[1].use, SatUse::kDuplicate);
  EXPECT_EQ(sol.n_used, s.epoch.n - 2);
  // An 80 deg mask leaves too few satellites.
  SppOptions o = clean_options();
  o.elevation_mask_rad = 80.0 * kDegToRad;
  SppSolver masked(o);
  EXPECT_NE(masked.solve(s.epoch, s.nav.view(), {}, &sol), Status::kOk);
  // System switched off.
  o = clean_options();
  o.systems = system_bit(GnssSystem::kBeidou);
  SppSolver bds_only(o);
  EXPECT_EQ(bds_only.solve(s.epoch, s.nav.view(), {}, &sol), Status::kTooFewSatellites);
  EXPECT_EQ(sol.sats[0].use, SatUse::kSystemOff);
  // NaN pseudorange: refused for that satellite, never propagated.
  ObsEpoch bad = s.epoch;
  bad.sats[0].sig[0].pr_m = std::nan("");
  SppSolver s2(clean_options());
  ASSERT_EQ(s2.solve(bad, s.nav.view(), {}, &sol), Status::kOk);
  EXPECT_TRUE(sol.pos_ecef_m.allFinite());
  EXPECT_NE(sol.sats[0].use, SatUse::kUsed);
}

}  // namespace
}  // namespace skyray
