// LiDAR frames: beam tables against protocols.md, and every noise-free point,
// read back from the PCD file and moved into ENU with the truth pose at its
// own firing time and the published extrinsics, must lie on a scene surface.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "ports/sim/city_builder.hpp"
#include "ports/sim/lidar_sim.hpp"
#include "tests/unit/sim/scratch_dir.hpp"

namespace fs = std::filesystem;

namespace skyray::sim {
namespace {

TEST(LidarModel, BeamTablesMatchTheProtocolNotes) {
  const LidarModel h = hdl32e_model();
  ASSERT_EQ(h.elevation_deg.size(), 32u);
  EXPECT_NEAR(h.elevation_deg[0], -30.67, 1e-9);
  EXPECT_NEAR(h.elevation_deg[1], -9.33, 1e-9);
  EXPECT_NEAR(h.elevation_deg[30], -10.675, 1e-3);  // -30.67 + 15 * 1.333
  EXPECT_NEAR(h.elevation_deg[31], 10.665, 1e-3);   // -9.33 + 15 * 1.333 (nominal +10.67)
  const LidarModel v = vlp16_model();
  ASSERT_EQ(v.elevation_deg.size(), 16u);
  EXPECT_EQ(v.elevation_deg[0], -15.0);
  EXPECT_EQ(v.elevation_deg[1], 1.0);
  EXPECT_EQ(v.elevation_deg[15], 15.0);
  EXPECT_NEAR(v.sequence_us, 55.296, 1e-12);
}

struct PcdPoint {
  float x, y, z, intensity, time;
  std::uint16_t ring;
};

std::vector<PcdPoint> read_pcd(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::string line;
  std::size_t n = 0;
  bool binary = false;
  while (std::getline(in, line)) {
    if (line.rfind("POINTS ", 0) == 0) n = static_cast<std::size_t>(std::stoul(line.substr(7)));
    if (line.rfind("FIELDS", 0) == 0) {
      EXPECT_EQ(line, "FIELDS x y z intensity ring time");
    }
    if (line.rfind("DATA", 0) == 0) {
      binary = line == "DATA binary";
      break;
    }
  }
  EXPECT_TRUE(binary);
  std::vector<char> buf(n * 22);
  in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
  EXPECT_EQ(static_cast<std::size_t>(in.gcount()), buf.size());
  std::vector<PcdPoint> out(n);
  for (std::size_t k = 0; k < n; ++k) {
    const char* b = buf.data() + 22 * k;
    std::memcpy(&out[k].x, b, 4);
    std::memcpy(&out[k].y, b + 4, 4);
    std::memcpy(&out[k].z, b + 8, 4);
    std::memcpy(&out[k].intensity, b + 12, 4);
    std::memcpy(&out[k].ring, b + 16, 2);
    std::memcpy(&out[k].time, b + 18, 4);
  }
  return out;
}

// Distance outside the prism (0 inside or on it), by its half-spaces.
double outside_m(const ConvexPrism& p, const Eigen::Vector3d& x) {
  double worst = std::max(p.z_bottom_m - x.z(), x.z() - p.z_top_m);
  const int n = p.vertex_count();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d a = p.footprint[static_cast<std::size_t>(i)];
    const Eigen::Vector2d b = p.footprint[static_cast<std::size_t>((i + 1) % n)];
    const Eigen::Vector2d nrm = Eigen::Vector2d(b.y() - a.y(), a.x() - b.x()).normalized();
    worst = std::max(worst, nrm.dot(x.head<2>() - a));
  }
  return std::max(worst, 0.0);
}

TEST(LidarSim, NoiseFreePointsLieOnSceneSurfacesInEnu) {
  PresetParams preset;
  ASSERT_TRUE(preset_by_name("medium", &preset));
  const Scene scene = build_city(preset, 3, 20.0);
  const VehicleRig rig = VehicleRig::standard();
  QueryScratch scratch;
  scene.make_scratch(&scratch);
  LidarFrameSpec spec;
  spec.t_start_s = 7.0;
  spec.seed = 3;
  spec.index = 70;
  spec.noise = false;
  const fs::path file = test::scratch_path("skyray_sim_frame.pcd");
  const LidarModel model = hdl32e_model();
  ASSERT_TRUE(write_pcd_binary(file.string(), simulate_lidar_frame(scene, rig, model, spec, &scratch)));
  const std::vector<PcdPoint> pts = read_pcd(file);
  fs::remove(file);
  ASSERT_GT(pts.size(), 30000u);  // 2170 x 32 firings, minus sky and > 100 m
  int ground = 0, objects = 0, bad = 0;
  for (std::size_t k = 0; k < pts.size(); k += 7) {
    const PcdPoint& p = pts[k];
    ASSERT_LT(p.time, 0.1f);
    ASSERT_LT(p.ring, 32);
    const double t = spec.t_start_s + p.time;
    const BodyPose bp = scene.ego.pose(t);
    const Eigen::Vector3d enu = bp.pos_enu_m + bp.q_enu_body * (rig.lidar_in_body_m + rig.q_body_lidar * Eigen::Vector3d(p.x, p.y, p.z));
    const double r = Eigen::Vector3d(p.x, p.y, p.z).norm();
    const double tol = 1e-3 + 2e-6 * r;  // float32 storage
    if (std::fabs(enu.z()) < tol) {
      ++ground;
      continue;
    }
    double best = 1e9;
    for (const ConvexPrism& o : scene.statics) best = std::min(best, outside_m(o, enu));
    // Buses stand still for 16 sequences of the sensor's global firing grid.
    const double seq = model.sequence_us * 1e-6;
    const double g_begin = std::ceil(spec.t_start_s / seq - 1e-9);
    const double c = std::floor((spec.t_start_s + p.time) / seq + 1e-6) - g_begin;
    for (const ConvexPrism& o : scene.buses_at((g_begin + 16.0 * std::floor(c / 16.0)) * seq))
      best = std::min(best, outside_m(o, enu));
    if (best < tol) ++objects;
    else ++bad;
  }
  EXPECT_EQ(bad, 0);
  EXPECT_GT(ground, 100);
  EXPECT_GT(objects, 100);
}

}  // namespace
}  // namespace skyray::sim
