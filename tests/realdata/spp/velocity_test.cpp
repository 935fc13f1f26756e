// Doppler velocity (RTKLIB estvel model) on the real static F9P recording: the
// receiver does not move, so the estimated speed must be close to zero.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "core/solver/spp_solver.hpp"
#include "ports/rinex/rinex_nav_reader.hpp"
#include "ports/rinex/rinex_obs_reader.hpp"
#include "tests/common/test_data.hpp"

namespace skyray {
namespace {

TEST(DopplerVelocity, StaticF9pIsStill) {
  const std::string d = test::shared_data("hk-tst-2020-f9p-static/");
  ports::NavData nav;
  ports::ParseError err;
  for (const char* f : {"hksc155c.20n", "hksc155d.20n", "hksc155c.20b", "hksc155d.20b"})
    ASSERT_TRUE(ports::read_rinex_nav(d + f, &nav, &err)) << err.to_string();
  nav.finalize();
  ports::RinexObsReader r;
  ASSERT_TRUE(r.open(d + "2020_06_03_TST_03.obs", &err)) << err.to_string();
  SppOptions o;
  o.systems = system_bit(GnssSystem::kGps) | system_bit(GnssSystem::kBeidou);
  o.weighting = WeightingMode::kGoGps;
  o.gate = GateMode::kNone;
  SppSolver solver(o);
  auto e = std::make_unique<ObsEpoch>();
  auto sol = std::make_unique<SppSolution>();
  std::vector<double> speeds;
  while (r.next(e.get(), &err)) {
    int m = 0;
    for (int i = 0; i < e->n; ++i)
      if (system_bit(e->sats[i].sat.sys) & o.systems) e->sats[m++] = e->sats[i];
    e->n = m;
    if (solver.solve(*e, nav.view(), {}, sol.get()) == Status::kOk && sol->velocity_ok) speeds.push_back(sol->vel_ecef_mps.norm());
  }
  ASSERT_GT(speeds.size(), 900u);
  std::sort(speeds.begin(), speeds.end());
  const double median = speeds[speeds.size() / 2];
  std::printf("static F9P: %zu velocity solutions, median speed %.3f m/s, p95 %.3f m/s\n", speeds.size(), median,
              speeds[speeds.size() * 95 / 100]);
  EXPECT_LT(median, 0.10);
}

}  // namespace
}  // namespace skyray

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/geo/wgs84.hpp"

namespace skyray {
namespace {

// RTKLIB's own Doppler velocity (out-outvel=on) on the M8T drive, compared epoch by
// epoch with ours in the same (rtklib) mode: same model, so they must agree closely.
TEST(DopplerVelocity, M8tDriveMatchesRtklibEstvel) {
  namespace fs = std::filesystem;
  const std::string d = test::shared_data("hk-tst-2019-m8t-drive/");
  const fs::path tmp = fs::temp_directory_path() / ("skyray_vel_" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  {
    std::ifstream in(d + "spp.conf");
    std::ofstream out(tmp / "vel.conf");
    out << in.rdbuf() << "\nout-outvel         =on\n";
  }
  const std::string cmd = "rnx2rtkp -k '" + (tmp / "vel.conf").string() + "' -p 0 -m 15 -o '" + (tmp / "vel.pos").string() +
                          "' '" + d + "COM3_190428_124409.obs' '" + d + "hksc1180.19n' '" + d + "hksc1180.19b' 2>/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::map<long, Eigen::Vector3d> ref_enu;  // (ve, vn, vu)
  std::ifstream pos(tmp / "vel.pos");
  std::string line;
  while (std::getline(pos, line)) {
    if (line.empty() || line[0] == '%') continue;
    std::istringstream ls(line);
    std::vector<double> v;
    double x;
    while (ls >> x) v.push_back(x);
    ASSERT_GE(v.size(), 18u);
    ref_enu[std::lround(GnssTime::from_week_tow(static_cast<int>(v[0]), v[1]).to_seconds())] = {v[16], v[15], v[17]};
  }
  fs::remove_all(tmp);
  ASSERT_GT(ref_enu.size(), 600u);

  ports::NavData nav;
  ports::ParseError err;
  for (const char* f : {"hksc1180.19n", "hksc1180.19b"}) ASSERT_TRUE(ports::read_rinex_nav(d + f, &nav, &err));
  nav.finalize();
  ports::RinexObsReader r;
  ASSERT_TRUE(r.open(d + "COM3_190428_124409.obs", &err));
  SppOptions o;
  o.systems = system_bit(GnssSystem::kGps) | system_bit(GnssSystem::kBeidou);
  SppSolver solver(o);
  auto e = std::make_unique<ObsEpoch>();
  auto sol = std::make_unique<SppSolution>();
  int compared = 0;
  double worst = 0.0, max_speed = 0.0;
  while (r.next(e.get(), &err)) {
    int m = 0;
    for (int i = 0; i < e->n; ++i)
      if (system_bit(e->sats[i].sat.sys) & o.systems) e->sats[m++] = e->sats[i];
    e->n = m;
    if (solver.solve(*e, nav.view(), {}, sol.get()) != Status::kOk || !sol->velocity_ok) continue;
    auto it = ref_enu.find(std::lround(sol->time.to_seconds()));
    if (it == ref_enu.end()) continue;
    const Eigen::Vector3d v = ecef_to_enu_rotation(ecef_to_geodetic(sol->pos_ecef_m)) * sol->vel_ecef_mps;
    worst = std::max(worst, (v - it->second).norm());
    if (getenv("VDBG")) std::printf("%ld d=%.4f ours %.3f %.3f %.3f ref %.3f %.3f %.3f\n", std::lround(sol->time.to_seconds()), (v - it->second).norm(), v.x(), v.y(), v.z(), it->second.x(), it->second.y(), it->second.z());
    max_speed = std::max(max_speed, it->second.head<2>().norm());
    ++compared;
  }
  std::printf("M8T drive: velocity compared on %d epochs, worst |v - v_rtklib| %.5f m/s, max speed %.1f m/s\n", compared,
              worst, max_speed);
  EXPECT_GT(compared, 600);
  EXPECT_GT(max_speed, 3.0);  // the vehicle really moves
  EXPECT_LT(worst, 0.01);     // rnx2rtkp prints 5 decimals
}

}  // namespace
}  // namespace skyray
