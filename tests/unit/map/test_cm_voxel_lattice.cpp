// CmVoxelLattice (the insert's integer voxelisation of packed points) against
// exact rational arithmetic, and against the double floor/round formula the
// insert used before it (origin + 0.01 cm offsets, floor per axis, round the
// in-voxel offset to cm).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/map/cm_voxel_lattice.hpp"
#include "core/map/sliding_window_map.hpp"

namespace skyray {
namespace {

/// The former double arithmetic of the insert, per axis.
void double_locate(double origin_m, std::int16_t pp_cm, double voxel_m, std::int32_t* k, std::int32_t* off) {
  const double c = origin_m + 0.01 * pp_cm;
  *k = static_cast<std::int32_t>(std::floor(c / voxel_m));
  *off = static_cast<std::int32_t>(std::lround((c - *k * voxel_m) * 100.0));
}

std::int64_t floor_div(std::int64_t a, std::int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

TEST(CmVoxelLattice, MatchesExactArithmeticForEveryOffsetOnHalfCentimetreOrigins) {
  // Origins j/8 m are exact in binary and 12.5 j cm: twice the point's cm
  // coordinate is an integer, so voxel and rounded offset have exact values.
  for (const std::int32_t v_cm : {5, 25, 30, 50, 100, 137, 200}) {
    for (const std::int32_t j : {0, 1, 3, 4, -1, -4, -5, 7, 123457, -98765, 4194301}) {
      const double origin_m = j / 8.0;
      const std::int64_t o2 = 25LL * j;  // 2 * origin [cm]
      const VoxelKey key0{static_cast<std::int32_t>(floor_div(o2, 2 * v_cm)), 0, 0};
      CmVoxelLattice lat;
      lat.init(Eigen::Vector3d(origin_m, 0.0, 0.0), key0, v_cm);
      int wrong = 0;
      for (std::int32_t pp = -32768; pp <= 32767; ++pp) {
        const std::int64_t c2 = o2 + 2LL * pp;
        const std::int64_t k = floor_div(c2, 2 * v_cm);
        const std::int64_t off = floor_div(c2 - 2 * v_cm * k + 1, 2);  // round half up
        VoxelKey got;
        std::int32_t got_off[3];
        lat.locate(PackedPoint{static_cast<std::int16_t>(pp), 0, 0}, &got, got_off);
        if (got.x != k || got_off[0] != off) ++wrong;
      }
      EXPECT_EQ(wrong, 0) << "voxel " << v_cm << " cm, origin " << origin_m << " m";
    }
  }
}

TEST(CmVoxelLattice, AgreesWithTheDoubleFormulaOnRandomOrigins) {
  std::mt19937_64 rng(20);
  std::uniform_real_distribution<double> origin(-5000.0, 5000.0);
  std::uniform_int_distribution<int> cm(-30000, 30000);
  int compared = 0, wrong = 0;
  for (const std::int32_t v_cm : {5, 25, 50, 100, 200}) {
    const double v_m = v_cm / 100.0;
    for (int f = 0; f < 200; ++f) {
      const Eigen::Vector3d o(origin(rng), origin(rng), origin(rng) * 0.01);
      const VoxelKey key0{static_cast<std::int32_t>(std::floor(o.x() / v_m)),
                          static_cast<std::int32_t>(std::floor(o.y() / v_m)),
                          static_cast<std::int32_t>(std::floor(o.z() / v_m))};
      CmVoxelLattice lat;
      lat.init(o, key0, v_cm);
      for (int i = 0; i < 500; ++i) {
        const PackedPoint pp{static_cast<std::int16_t>(cm(rng)), static_cast<std::int16_t>(cm(rng)),
                             static_cast<std::int16_t>(cm(rng))};
        VoxelKey k;
        std::int32_t off[3];
        lat.locate(pp, &k, off);
        const std::int16_t c[3] = {pp.x_cm, pp.y_cm, pp.z_cm};
        const std::int32_t got_k[3] = {k.x, k.y, k.z};
        for (int a = 0; a < 3; ++a) {
          std::int32_t want_k = 0, want_off = 0;
          double_locate(o[a], c[a], v_m, &want_k, &want_off);
          ++compared;
          if (want_k != got_k[a] || want_off != off[a]) ++wrong;
          // The offset is inside the voxel (rounded to cm, so V itself may occur).
          if (off[a] < 0 || off[a] > v_cm) ++wrong;
        }
      }
    }
  }
  EXPECT_EQ(compared, 5 * 200 * 500 * 3);
  EXPECT_EQ(wrong, 0);
}

TEST(CmVoxelLattice, WholeCentimetreVoxelsOnly) {
  EXPECT_EQ(whole_voxel_cm(0.5), 50);
  EXPECT_EQ(whole_voxel_cm(0.3), 30);  // 0.3 * 100 is 30.000000000000004 in double
  EXPECT_EQ(whole_voxel_cm(0.05), 5);
  EXPECT_EQ(whole_voxel_cm(2.0), 200);
  EXPECT_EQ(whole_voxel_cm(0.333), 0);
  EXPECT_EQ(whole_voxel_cm(0.04), 0);
  EXPECT_EQ(whole_voxel_cm(2.01), 0);
  EXPECT_EQ(whole_voxel_cm(std::nan("")), 0);
  MapParams p;
  p.voxel_size_m = 0.333;  // packed points would not fall on the voxel lattice
  ASSERT_NE(map_params_problem(p), nullptr);
  EXPECT_NE(std::string(map_params_problem(p)).find("whole number of cm"), std::string::npos);
  p.voxel_size_m = 0.3;
  EXPECT_EQ(map_params_problem(p), nullptr);
}

}  // namespace
}  // namespace skyray
