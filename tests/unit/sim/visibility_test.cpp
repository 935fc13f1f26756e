// NLOS labels of the simulator against the independent brute-force oracle,
// on a generated deep-canyon city with moving buses (synthetic satellites,
// so this runs without the shared data; the real-ephemeris run is in
// tests/unit/sim/sim_realdata_test.cpp).
#include <gtest/gtest.h>

#include <cmath>

#include "ports/sim/city_builder.hpp"
#include "ports/sim/pose_sensors.hpp"
#include "ports/sim/signal_path.hpp"
#include "tests/unit/sim/brute_force_visibility.hpp"

namespace skyray::sim {
namespace {

constexpr double kDeg = 3.141592653589793 / 180.0;

struct Tally {
  int los = 0, reflected = 0, diffracted = 0, blocked = 0, mismatches = 0;
};

Tally compare_city(const char* preset_name, std::uint64_t seed, int epochs) {
  PresetParams preset;
  EXPECT_TRUE(preset_by_name(preset_name, &preset));
  const Scene scene = build_city(preset, seed, 120.0);
  const VehicleRig rig = VehicleRig::standard();
  QueryScratch scratch;
  scene.make_scratch(&scratch);
  const SignalPathOptions opt;
  Tally tally;
  for (int k = 0; k < epochs; ++k) {
    const double t = 120.0 * k / epochs;
    const Eigen::Vector3d a = antenna_enu(scene.ego, rig, t);
    const std::vector<ConvexPrism> buses = scene.buses_at(t);
    for (int az = 0; az < 360; az += 20) {
      for (int el = 8; el < 90; el += 9) {
        const double azr = (az + 3.7 * k) * kDeg, elr = el * kDeg;
        const Eigen::Vector3d s =
            a + 2.02e7 * Eigen::Vector3d(std::sin(azr) * std::cos(elr), std::cos(azr) * std::cos(elr), std::sin(elr));
        const SignalPath sp = trace_signal(scene, buses, a, s, opt, &scratch);
        const test::BruteForceResult bf =
            test::brute_force_trace(scene.statics, buses, a, s, opt.reflector_radius_m, opt.diffraction_edge_m);
        const int kind = static_cast<int>(sp.kind);
        bool ok = kind == bf.kind;
        if (ok && (sp.kind == PathKind::kReflected || sp.kind == PathKind::kDiffracted)) {
          ok = std::fabs(sp.delay_m - bf.delay_m) < 1e-3;
          // Reflected minus direct path length, from the reported reflection point.
          const Eigen::Vector3d& r = sp.reflection_point;
          const double geometric = (s - r).norm() + (r - a).norm() - (s - a).norm();
          EXPECT_NEAR(sp.delay_m, geometric, 1e-3);
        }
        if (ok && sp.kind != PathKind::kLos) ok = std::fabs(sp.block_height_m - bf.block_height_m) < 1e-6;
        if (!ok) {
          ++tally.mismatches;
          ADD_FAILURE() << preset_name << " t=" << t << " az=" << az << " el=" << el << " sim kind " << kind
                        << " delay " << sp.delay_m << " bh " << sp.block_height_m << " | brute kind " << bf.kind
                        << " delay " << bf.delay_m << " bh " << bf.block_height_m;
        }
        switch (sp.kind) {
          case PathKind::kLos: ++tally.los; break;
          case PathKind::kReflected: ++tally.reflected; break;
          case PathKind::kDiffracted: ++tally.diffracted; break;
          case PathKind::kBlocked: ++tally.blocked; break;
        }
      }
    }
  }
  return tally;
}

TEST(Visibility, DeepCityAgreesWithBruteForce) {
  const Tally t = compare_city("deep", 11, 40);
  EXPECT_EQ(t.mismatches, 0);
  // The comparison must have exercised every kind.
  EXPECT_GT(t.los, 50);
  EXPECT_GT(t.reflected, 200);
  EXPECT_GT(t.blocked, 200);
  EXPECT_GT(t.diffracted, 0);
  std::printf("deep: los %d reflected %d diffracted %d blocked %d\n", t.los, t.reflected, t.diffracted, t.blocked);
}

TEST(Visibility, BusOnlyCityAgreesWithBruteForce) {
  const Tally t = compare_city("bus", 5, 60);
  EXPECT_EQ(t.mismatches, 0);
  EXPECT_GT(t.reflected + t.blocked + t.diffracted, 20);  // buses do block
  std::printf("bus: los %d reflected %d diffracted %d blocked %d\n", t.los, t.reflected, t.diffracted, t.blocked);
}

}  // namespace
}  // namespace skyray::sim
