// Motion compensation of the map insert (core/map/sweep_motion.hpp,
// docs/map.md "Motion compensation"): returns fired while the sensor turns and
// moves land where the world has them, carving beams start where the sensor
// was, and unusable timing is refused or counted, never silently rigid.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "tests/unit/map/map_fixture.hpp"

namespace skyray::test {
namespace {

using Fx = MapFixture<4, 4096, 1 << 14>;

VoxelKey key_at(const Eigen::Vector3d& w) {
  const double inv = 1.0 / MapParams().voxel_size_m;
  return VoxelKey{voxel_index(w.x(), inv), voxel_index(w.y(), inv), voxel_index(w.z(), inv)};
}

/// The sensor of one sweep: turning at omega about z and driving at v along
/// its start x axis (start pose = map origin, height 1.9 m).
struct TurningSensor {
  double omega_rad_s = 0.8;
  double v_m_s = 5.0;
  Eigen::Vector3d start{0.0, 0.0, 1.9};
  Eigen::Matrix3d rot(double dt) const { return Eigen::AngleAxisd(omega_rad_s * dt, Eigen::Vector3d::UnitZ()).matrix(); }
  Eigen::Vector3d origin(double dt) const { return start + Eigen::Vector3d(v_m_s * dt, 0.0, 0.0); }
  /// World point w as the sensor measured it at firing time dt.
  LidarPoint measure(const Eigen::Vector3d& w, double dt) const {
    const Eigen::Vector3d p = rot(dt).transpose() * (w - origin(dt));
    return LidarPoint{static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
  }
  SweepMotion motion() const {
    SweepMotion m;
    m.omega_rad_s = Eigen::Vector3d(0.0, 0.0, omega_rad_s);
    m.velocity_m_s = Eigen::Vector3d(v_m_s, 0.0, 0.0);
    return m;
  }
};

/// A timed frame and the world points it measured: a pole 60 m to the left
/// (a tree trunk of the kind that smeared on corners), fired late in the sweep.
struct TimedSweep {
  std::vector<Eigen::Vector3d> world;
  std::vector<LidarPoint> points;
  std::vector<float> times;
  LidarFrameInput input(const TurningSensor& s, bool with_times) const {
    LidarFrameInput in;
    in.points = Span<const LidarPoint>(points.data(), points.size());
    in.t_map_lidar_m = s.start;
    if (with_times) {
      in.point_time_s = Span<const float>(times.data(), times.size());
      in.motion = s.motion();
    }
    return in;
  }
};

TimedSweep pole_sweep(const TurningSensor& s) {
  TimedSweep f;
  for (int i = 0; i < 40; ++i) {
    // Voxel centres (0.5 m voxels), so any sub-centimetre error keeps the voxel.
    const Eigen::Vector3d w(0.25, 60.25, 2.25 + 0.5 * (i % 10));
    const float dt = 0.06f + 0.001f * static_cast<float>(i);
    f.world.push_back(w);
    f.points.push_back(s.measure(w, dt));
    f.times.push_back(dt);
  }
  return f;
}

double worst_error_m(const SlidingWindowMap& map, const TimedSweep& f, const LidarFrameInput& in) {
  std::vector<PackedPoint> packed(f.points.size());
  const std::uint32_t n = map.filter_points(in, Span<PackedPoint>(packed.data(), packed.size()));
  EXPECT_EQ(n, f.points.size());
  FrameRecord rec;
  rec.origin_m = in.t_map_lidar_m;
  double worst = 0.0;
  for (std::uint32_t i = 0; i < n; ++i)
    worst = std::fmax(worst, (SlidingWindowMap::unpack(rec, packed[i]) - f.world[i]).norm());
  return worst;
}

TEST(SweepMotion, BetweenTwoPosesGivesTheirRatesInTheStartFrame) {
  const Eigen::Matrix3d r0 = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).matrix();
  const Eigen::Matrix3d r1 = r0 * Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()).matrix();
  const Eigen::Vector3d t0(1, 2, 3);
  const Eigen::Vector3d t1 = t0 + r0 * Eigen::Vector3d(0.5, 0.0, 0.0);
  const SweepMotion m = sweep_motion_between(r0, t0, r1, t1, 0.1);
  EXPECT_NEAR((m.omega_rad_s - Eigen::Vector3d(0, 0, 0.5)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((m.velocity_m_s - Eigen::Vector3d(5, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_TRUE(sweep_motion_plausible(m));
  SweepMotion bad = m;
  bad.omega_rad_s.z() = kMaxSweepOmega_rad_s + 0.1;
  EXPECT_FALSE(sweep_motion_plausible(bad));
  bad = m;
  bad.velocity_m_s.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(sweep_motion_plausible(bad));
}

TEST(SweepMotion, SecondOrderDeskewStaysWithinItsCubicBound) {
  SweepMotion m;
  m.omega_rad_s = Eigen::Vector3d(0.1, -0.2, 1.0);
  m.velocity_m_s = Eigen::Vector3d(3, 1, 0);
  const SweepDeskew d(m);
  const Eigen::Vector3d p(80.0, -40.0, 5.0);
  for (const double dt : {0.0, 0.02, 0.05, 0.1, -0.1}) {
    const double th = m.omega_rad_s.norm() * std::fabs(dt);
    const Eigen::Vector3d exact =
        (th > 0.0 ? Eigen::AngleAxisd(th, m.omega_rad_s.normalized() * (dt < 0 ? -1.0 : 1.0)).matrix()
                  : Eigen::Matrix3d::Identity()) * p + m.velocity_m_s * dt;
    EXPECT_LE((d.point(p, dt) - exact).norm(), th * th * th / 6.0 * p.norm() * 1.01 + 1e-12) << dt;
  }
}

/// 100 R (SweepDeskew::point(p, dt)): the insert's de-skew then rotation, in cm.
Eigen::Vector3d deskew_then_rotate_cm(const Eigen::Matrix3d& r, const SweepMotion& m, const Eigen::Vector3d& p,
                                      double dt) {
  return 100.0 * (r * SweepDeskew(m).point(p, dt));
}

Eigen::Vector3d apply(SweepMapTransform* t, const Eigen::Vector3d& p, double dt) {
  Eigen::Vector3d o;
  t->apply(p.x(), p.y(), p.z(), dt, &o.x(), &o.y(), &o.z());
  return o;
}

TEST(SweepMapTransform, EvaluatedAtEachTimeItIsTheDeskewThenTheRotation) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  SweepMotion m;
  m.omega_rad_s = Eigen::Vector3d(0.3, -0.5, 2.0);
  m.velocity_m_s = Eigen::Vector3d(20.0, -3.0, 1.0);
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
  SweepMapTransform t(r, m, 100.0, 0.0);  // hold 0: a new map at every new time
  double worst_cm = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d p(100.0 * u(rng), 100.0 * u(rng), 20.0 * u(rng));
    const double dt = 0.25 * u(rng);
    worst_cm = std::max(worst_cm, (apply(&t, p, dt) - deskew_then_rotate_cm(r, m, p, dt)).norm());
  }
  EXPECT_LT(worst_cm, 1e-8);  // the same series, only the operations' order differs
  EXPECT_EQ(t.evaluations(), 2000u);
}

TEST(SweepMapTransform, ReusedWithinItsHoldNoReturnMovesMoreThanTheBudget) {
  const double budget_m = 0.002, max_range_m = 120.0, max_abs_s = 0.25;
  const Eigen::Matrix3d r = Eigen::AngleAxisd(-1.2, Eigen::Vector3d(0.1, 0.2, 1.0).normalized()).matrix();
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  struct Case { Eigen::Vector3d w, v; };
  // A corner at 0.6 rad/s and 8 m/s; the plausibility bounds (3 rad/s, 70 m/s).
  for (const Case& c : {Case{{0.02, -0.01, 0.6}, {8.0, 0.3, 0.0}}, Case{{0.0, 1.0, 2.8}, {69.0, 5.0, 0.0}}}) {
    SweepMotion m;
    m.omega_rad_s = c.w;
    m.velocity_m_s = c.v;
    const double hold_s = SweepMapTransform::hold_for_error_s(m, budget_m, max_range_m, max_abs_s);
    ASSERT_GT(hold_s, 0.0);
    // HDL-32E order: a firing of 32 lasers 1.152 us apart every 55.3 us, over
    // the whole allowed time span, at ranges up to max_range in every direction.
    std::vector<double> times;
    for (double tc = -max_abs_s; tc + 32 * 1.152e-6 <= max_abs_s; tc += 55.3e-6)
      for (int l = 0; l < 32; ++l) times.push_back(tc + l * 1.152e-6);
    // ...and once more in random order (no reuse to speak of, still within budget).
    std::vector<double> shuffled = times;
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    for (const std::vector<double>* ts : {&times, &shuffled}) {
      SweepMapTransform held(r, m, 100.0, hold_s);
      double worst_cm = 0.0;
      for (const double dt : *ts) {
        Eigen::Vector3d p(u(rng), u(rng), u(rng));
        p *= max_range_m / p.norm();
        worst_cm = std::max(worst_cm, (apply(&held, p, dt) - deskew_then_rotate_cm(r, m, p, dt)).norm());
      }
      EXPECT_LE(worst_cm, 100.0 * budget_m) << c.w.norm() << " rad/s, shuffled " << (ts == &shuffled);
      if (ts == &times && c.w.norm() < 1.0) {
        // In firing order one evaluation serves half a firing or more (at this
        // corner's rate the hold is 22 us of the firing's 37).
        EXPECT_LE(held.evaluations(), times.size() / 16) << held.evaluations();
      }
    }
    // The hold is what keeps it there: ten times longer and the budget is exceeded.
    SweepMapTransform loose(r, m, 100.0, 10.0 * hold_s);
    double worst_cm = 0.0;
    for (const double dt : times) {
      const Eigen::Vector3d p = max_range_m * Eigen::Vector3d(0.0, 1.0, 0.0);
      worst_cm = std::max(worst_cm, (apply(&loose, p, dt) - deskew_then_rotate_cm(r, m, p, dt)).norm());
    }
    EXPECT_GT(worst_cm, 100.0 * budget_m) << c.w.norm() << " rad/s";
  }
}

TEST(SweepMapTransform, AtRestOneEvaluationServesTheSweep) {
  const SweepMotion rest;
  const double hold_s = SweepMapTransform::hold_for_error_s(rest, 0.002, 120.0, 0.25);
  EXPECT_TRUE(std::isinf(hold_s));
  SweepMapTransform t(Eigen::Matrix3d::Identity(), rest, 100.0, hold_s);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d p(i, -i, 0.5 * i);
    EXPECT_LT((apply(&t, p, 0.001 * i) - 100.0 * p).norm(), 1e-9);
  }
  EXPECT_EQ(t.evaluations(), 1u);
}

TEST(MapMotionCompensation, TurningSweepLandsWhereTheWorldIs) {
  const TurningSensor s;
  const TimedSweep f = pole_sweep(s);
  Fx fx;
  ASSERT_EQ(fx.status, Status::kOk);
  // Rigid, the pole's returns land metres beside it (0.8 rad/s x 0.1 s at 60 m)...
  EXPECT_GT(worst_error_m(fx.map, f, f.input(s, false)), 2.0);
  // ...compensated, within the packing's centimetre (plus the series' cubic term).
  EXPECT_LT(worst_error_m(fx.map, f, f.input(s, true)), 0.02);

  const InsertReport rep = fx.map.insert_frame(f.input(s, true));
  EXPECT_EQ(rep.status, Status::kOk);
  EXPECT_TRUE(rep.motion_compensated);
  EXPECT_EQ(rep.stored_points, f.points.size());
  for (const Eigen::Vector3d& w : f.world) EXPECT_TRUE(fx.map.grid().voxel_occupied(key_at(w))) << w.transpose();
  EXPECT_EQ(fx.map.grid().stats().occupied_voxels, 10u);  // the pole's ten voxels, nothing smeared beside them
}

TEST(MapMotionCompensation, SwitchedOffTheTimesAreIgnored) {
  const TurningSensor s;
  const TimedSweep f = pole_sweep(s);
  MapParams p;
  p.motion_compensation = false;
  Fx fx(p);
  std::vector<PackedPoint> timed(f.points.size()), rigid(f.points.size());
  ASSERT_EQ(fx.map.filter_points(f.input(s, true), Span<PackedPoint>(timed.data(), timed.size())), f.points.size());
  ASSERT_EQ(fx.map.filter_points(f.input(s, false), Span<PackedPoint>(rigid.data(), rigid.size())), f.points.size());
  for (std::size_t i = 0; i < timed.size(); ++i) {
    EXPECT_EQ(timed[i].x_cm, rigid[i].x_cm);
    EXPECT_EQ(timed[i].y_cm, rigid[i].y_cm);
    EXPECT_EQ(timed[i].z_cm, rigid[i].z_cm);
  }
  EXPECT_FALSE(fx.map.insert_frame(f.input(s, true)).motion_compensated);
}

TEST(MapMotionCompensation, HeldTransformPacksAsThePerReturnOneWithinACentimetre) {
  // A dense turning sweep in firing order (32 returns per firing, 55 us apart)
  // over 0.1 s, with returns out to 110 m: the default hold against a map
  // evaluated at every return's own time (deskew_hold_error_m = 0).
  const TurningSensor s;
  TimedSweep f;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> az(-3.1, 3.1), el(-0.3, 0.15), range(3.0, 110.0);
  for (int c = 0; c < 1800; ++c) {
    for (int l = 0; l < 32; ++l) {
      const double a = az(rng), e = el(rng), d = range(rng);
      f.points.push_back(LidarPoint{static_cast<float>(d * std::cos(e) * std::cos(a)),
                                    static_cast<float>(d * std::cos(e) * std::sin(a)), static_cast<float>(d * std::sin(e))});
      f.times.push_back(static_cast<float>(c * 55.3e-6 + l * 1.152e-6));
    }
  }
  MapParams exact_p;
  exact_p.deskew_hold_error_m = 0.0;
  Fx held_fx, exact_fx(exact_p);
  std::vector<PackedPoint> held(f.points.size()), exact(f.points.size());
  const std::uint32_t n = held_fx.map.filter_points(f.input(s, true), Span<PackedPoint>(held.data(), held.size()));
  ASSERT_EQ(exact_fx.map.filter_points(f.input(s, true), Span<PackedPoint>(exact.data(), exact.size())), n);
  ASSERT_GT(n, f.points.size() / 4);  // the rest: ground band and ego box
  std::size_t moved = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const int dx = held[i].x_cm - exact[i].x_cm, dy = held[i].y_cm - exact[i].y_cm, dz = held[i].z_cm - exact[i].z_cm;
    // 2 mm can tip an axis's rounding to the next centimetre, never further.
    EXPECT_LE(std::max({std::abs(dx), std::abs(dy), std::abs(dz)}), 1) << i;
    moved += (dx != 0 || dy != 0 || dz != 0) ? 1u : 0u;
  }
  EXPECT_LT(moved, n / 20u) << moved;  // most returns pack to the same centimetre
  MapParams bad;
  bad.deskew_hold_error_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(map_params_problem(bad), nullptr);
  bad.deskew_hold_error_m = 0.1;
  EXPECT_NE(map_params_problem(bad), nullptr);
}

TEST(MapMotionCompensation, CarvingBeamStartsWhereTheSensorWas) {
  // An old return sits on the beam the moving sensor fires at 0.1 s (from
  // x = 1 m, 10 m/s) toward a wall 40 m to the left; a rigid sweep would cast
  // that beam from x = 0 and pass 1 m beside it.
  MapParams p;
  p.transient_removal = false;
  Fx fx(p);
  ASSERT_EQ(fx.status, Status::kOk);
  TurningSensor s;
  s.omega_rad_s = 0.0;
  s.v_m_s = 10.0;
  const Eigen::Vector3d stale(1.25, 10.25, 1.9);
  const Eigen::Vector3d beside(0.25, 10.25, 1.9);
  ASSERT_EQ(fx.insert(frame_at({0, 0, 1.9}, {{1.25f, 10.25f, 0.0f}, {0.25f, 10.25f, 0.0f}})).status, Status::kOk);
  TimedSweep f;
  const Eigen::Vector3d wall(1.25, 40.25, 1.9);
  f.world.push_back(wall);
  f.points.push_back(s.measure(wall, 0.1));
  f.times.push_back(0.1f);
  ASSERT_EQ(fx.map.insert_frame(f.input(s, true)).status, Status::kOk);
  EXPECT_EQ(fx.map.grid().effective_count(key_at(stale)), 0u);   // carved: the beam went through it
  EXPECT_EQ(fx.map.grid().effective_count(key_at(beside)), 1u);  // not on any beam that was fired
}

TEST(MapMotionCompensation, UnusableTimingIsRefusedOrCounted) {
  const TurningSensor s;
  TimedSweep f = pole_sweep(s);
  Fx fx;
  // One time per point, or the frame is refused (not inserted rigid).
  LidarFrameInput in = f.input(s, true);
  in.point_time_s = Span<const float>(f.times.data(), f.times.size() - 1);
  EXPECT_EQ(fx.map.insert_frame(in).status, Status::kInvalidArgument);
  // A motion no road vehicle makes (or NaN) is refused too.
  in = f.input(s, true);
  in.motion.omega_rad_s.z() = 10.0;
  EXPECT_EQ(fx.map.insert_frame(in).status, Status::kInvalidArgument);
  in.motion.omega_rad_s.z() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(fx.map.insert_frame(in).status, Status::kInvalidArgument);
  EXPECT_EQ(fx.map.ring().size(), 0u);
  EXPECT_EQ(fx.map.stats().frames_rejected, 3u);
  // A NaN or far-off firing time drops that return only, counted.
  f.times[0] = std::numeric_limits<float>::quiet_NaN();
  f.times[1] = 0.3f;   // beyond max_point_time_s = 0.25
  f.times[2] = -0.3f;
  const InsertReport rep = fx.map.insert_frame(f.input(s, true));
  EXPECT_EQ(rep.status, Status::kOk);
  EXPECT_EQ(rep.bad_time, 3u);
  EXPECT_EQ(rep.stored_points, f.points.size() - 3);
}

TEST(MapMotionCompensation, ReturnMovedBeyondMaxRangeIsOutOfRange) {
  // 119.9 m ahead, fired 0.25 s into a sweep driving forwards at 20 m/s: in
  // the start frame it is 124.9 m away, past max_range (and the cm packing
  // must never see it).
  MapParams p;
  Fx fx(p);
  std::vector<LidarPoint> pts{{119.9f, 0.0f, 0.0f}};
  std::vector<float> times{0.25f};
  LidarFrameInput in;
  in.points = Span<const LidarPoint>(pts.data(), pts.size());
  in.t_map_lidar_m = Eigen::Vector3d(0, 0, 1.9);
  in.point_time_s = Span<const float>(times.data(), times.size());
  in.motion.velocity_m_s = Eigen::Vector3d(20.0, 0.0, 0.0);
  const InsertReport rep = fx.map.insert_frame(in);
  EXPECT_EQ(rep.status, Status::kOk);
  EXPECT_EQ(rep.out_of_range, 1u);
  EXPECT_EQ(rep.stored_points, 0u);
}

TEST(SweepSpan, LatestUsableTimeIsTheRunningMaximumForEveryLengthAndHostileTimes) {
  // The span scan keeps four maxima; it must equal one running max over the
  // same times, for every tail length, with NaN, infinities, negative times,
  // times beyond the bound and -0.0 mixed in.
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> t(-0.2f, 0.2f);
  std::uniform_int_distribution<int> kind(0, 9);
  const double max_abs_s = 0.15;
  int nonzero = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<float> times(static_cast<std::size_t>(trial % 37));
    for (float& x : times) {
      switch (kind(rng)) {
        case 0: x = std::numeric_limits<float>::quiet_NaN(); break;
        case 1: x = (trial & 1) ? std::numeric_limits<float>::infinity() : -std::numeric_limits<float>::infinity(); break;
        case 2: x = -0.0f; break;
        case 3: x = 0.15f + 0.01f * t(rng); break;  // around the bound
        default: x = t(rng);
      }
    }
    double want = 0.0;
    for (const float x : times)
      if (std::fabs(x) <= max_abs_s && x > want) want = x;
    const double got = latest_usable_time_s(Span<const float>(times.data(), times.size()), max_abs_s);
    ASSERT_EQ(std::memcmp(&want, &got, sizeof got), 0) << "trial " << trial << ": " << want << " vs " << got;
    nonzero += got > 0.0 ? 1 : 0;
  }
  EXPECT_GT(nonzero, 2000);  // most trials have a usable time after the start
  EXPECT_EQ(latest_usable_time_s(Span<const float>(), max_abs_s), 0.0);
}

}  // namespace
}  // namespace skyray::test
