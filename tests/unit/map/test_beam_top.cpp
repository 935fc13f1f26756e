// max_beam_tan: the top of a frame's field of view (beyond-paper (b)), against
// the plain definition max z / |(x, y)| over its valid beams.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "core/map/beam_top.hpp"

namespace skyray {
namespace {

double reference_top(const std::vector<LidarPoint>& a, const std::vector<LidarPoint>& b) {
  double best = -1e300;
  for (const auto* v : {&a, &b}) {
    for (const LidarPoint& p : *v) {
      const double rh = std::hypot(double{p.x_m}, double{p.y_m});
      if (!(rh * rh > 1e-6) || !std::isfinite(rh) || !std::isfinite(p.z_m)) continue;
      best = std::fmax(best, p.z_m / rh);
    }
  }
  return best;
}

double top_of(const std::vector<LidarPoint>& pts, const std::vector<LidarPoint>& no_ret) {
  LidarFrameInput in;
  in.points = Span<const LidarPoint>(pts.data(), pts.size());
  in.no_return_dirs = Span<const LidarPoint>(no_ret.data(), no_ret.size());
  return max_beam_tan(in);
}

TEST(BeamTop, EqualsTheHighestBeamWithAndWithoutRisingBeams) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> xy(-80.0f, 80.0f), el_deg(-30.0f, 10.7f), down_deg(-30.0f, -0.5f);
  for (int trial = 0; trial < 200; ++trial) {
    const bool rising = trial % 2 == 0;  // odd trials: a sensor tilted down, no beam above the horizon
    std::vector<LidarPoint> pts, no_ret;
    for (int i = 0; i < 300; ++i) {
      const float x = xy(rng), y = xy(rng);
      const float e = static_cast<float>((rising ? el_deg(rng) : down_deg(rng)) * M_PI / 180.0);
      const LidarPoint p{x, y, std::hypot(x, y) * std::tan(e)};
      (i % 5 == 0 ? no_ret : pts).push_back(p);
    }
    // Beams that must not count: straight up or down (no horizontal length), NaN, infinite.
    pts.push_back({0.0f, 0.0f, 5.0f});
    pts.push_back({std::nanf(""), 1.0f, 50.0f});
    no_ret.push_back({1.0f, 1.0f, std::numeric_limits<float>::infinity()});
    no_ret.push_back({std::numeric_limits<float>::infinity(), 0.0f, 1.0f});
    const double want = reference_top(pts, no_ret);
    ASSERT_EQ(want > 0.0, rising);
    EXPECT_NEAR(top_of(pts, no_ret), want, 1e-12 * std::fabs(want) + 1e-15) << "trial " << trial;
  }
}

TEST(BeamTop, NoValidBeamGivesTheSentinel) {
  EXPECT_EQ(top_of({}, {}), -1e300);
  EXPECT_EQ(top_of({{0.0f, 0.0f, 1.0f}, {std::nanf(""), 0.0f, 0.0f}}, {{0.0f, 0.0f, -1.0f}}), -1e300);
}

}  // namespace
}  // namespace skyray
