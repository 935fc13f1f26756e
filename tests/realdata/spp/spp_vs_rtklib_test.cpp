// Runs Debian RTKLIB rnx2rtkp (2.4.3 b34) and `skyray spp --weighting rtklib
// --gate rtklib` on the same real files with equivalent settings and asserts the
// foundation issue's agreement criteria: horizontal difference < 0.10 m on
// >= 99 % of the epochs both solve, solved-epoch sets differing by <= 1 % of epochs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "ports/io/error_stats.hpp"
#include "ports/io/track_readers.hpp"
#include "tests/common/test_data.hpp"

namespace fs = std::filesystem;
using skyray::test::shared_data;

namespace {

struct Case {
  const char* name;
  const char* folder;
  const char* conf;    // conf file in the folder (RTKLIB side)
  int navsys;          // overrides pos1-navsys (RTKLIB bitmask), 0 = keep
  const char* systems; // skyray --systems
  std::vector<const char*> files;  // obs first, then nav
  int expected_epochs;
};

int run(const std::string& cmd) { return std::system(cmd.c_str()); }

std::string quote(const std::string& s) { return "'" + s + "'"; }

std::map<long, skyray::ports::TrackPoint> by_second(const std::vector<skyray::ports::TrackPoint>& v) {
  std::map<long, skyray::ports::TrackPoint> m;
  for (const auto& p : v) m[std::lround(p.t_s)] = p;
  return m;
}

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class SppVsRtklib : public ::testing::TestWithParam<Case> {};

TEST_P(SppVsRtklib, AgreesWithRnx2rtkp) {
  const Case& c = GetParam();
  const std::string dir = shared_data(c.folder);
  ASSERT_TRUE(fs::exists(dir + "/" + c.files[0])) << "real data missing: " << dir;
  const fs::path tmp = fs::temp_directory_path() / ("skyray_spp_" + std::string(c.name) + "_" + std::to_string(::getpid()));
  fs::create_directories(tmp);

  // RTKLIB side: the folder's conf, with pos1-navsys rewritten when asked.
  std::ifstream conf_in(dir + "/" + c.conf);
  ASSERT_TRUE(conf_in.good());
  std::ofstream conf_out(tmp / "rtk.conf");
  std::string line;
  while (std::getline(conf_in, line)) {
    if (c.navsys != 0 && line.rfind("pos1-navsys", 0) == 0) line = "pos1-navsys        =" + std::to_string(c.navsys);
    conf_out << line << "\n";
  }
  conf_out.close();
  std::string files;
  for (const char* f : c.files) files += " " + quote(dir + "/" + f);
  const std::string rtk_pos = (tmp / "rtklib.pos").string();
  ASSERT_EQ(run("rnx2rtkp -k " + quote((tmp / "rtk.conf").string()) + " -p 0 -m 15 -o " + quote(rtk_pos) + files +
                " 2>/dev/null"),
            0)
      << "rnx2rtkp failed (is Debian rtklib installed?)";

  const std::string sky_pos = (tmp / "skyray.pos").string();
  ASSERT_EQ(run(quote(SKYRAY_CLI_PATH) + " spp" + files + " --systems " + c.systems +
                " --mask-deg 15 --weighting rtklib --gate rtklib --out " + quote((tmp / "solution.csv").string()) +
                " --pos " + quote(sky_pos) + " 2>/dev/null"),
            0);

  std::vector<skyray::ports::TrackPoint> a, b;
  skyray::ports::ParseError err;
  ASSERT_TRUE(skyray::ports::read_rtklib_pos(sky_pos, &a, nullptr, &err)) << err.to_string();
  ASSERT_TRUE(skyray::ports::read_rtklib_pos(rtk_pos, &b, nullptr, &err)) << err.to_string();
  ASSERT_GT(b.size(), 10u) << "RTKLIB solved almost nothing: the comparison would be empty";
  const auto ma = by_second(a), mb = by_second(b);
  int common = 0, close = 0, only_a = 0, only_b = 0;
  double worst = 0.0;
  for (const auto& [t, p] : ma) {
    auto it = mb.find(t);
    if (it == mb.end()) {
      ++only_a;
      continue;
    }
    ++common;
    const double d = skyray::ports::horizontal_error_m(it->second.lat_deg, it->second.lon_deg, it->second.height_m,
                                                       p.lat_deg, p.lon_deg, p.height_m);
    worst = std::max(worst, d);
    if (d < 0.10) ++close;
  }
  for (const auto& [t, p] : mb)
    if (ma.find(t) == ma.end()) ++only_b;
  // Solution CSV has one row per epoch: count them for the 1 % criterion.
  std::ifstream csv(tmp / "solution.csv");
  int epochs = -1;  // header
  while (std::getline(csv, line)) ++epochs;
  EXPECT_EQ(epochs, c.expected_epochs);
  std::printf("[%s] epochs %d, skyray %zu, rtklib %zu, common %d, within 0.10 m %d (%.2f %%), worst %.4f m, "
              "only-skyray %d, only-rtklib %d\n",
              c.name, epochs, a.size(), b.size(), common, close, 100.0 * close / std::max(common, 1), worst, only_a, only_b);
  EXPECT_GE(close, static_cast<int>(std::ceil(0.99 * common)));
  EXPECT_LE(only_a + only_b, static_cast<int>(std::floor(0.01 * epochs)));
  fs::remove_all(tmp);
}

const Case kCases[] = {
    {"geonet0759", "rtklib-test-rinex", "spp.conf", 0, "G", {"07590920.05o", "07590920.05n"}, 120},
    {"geonet3040", "rtklib-test-rinex", "spp.conf", 0, "G", {"30400920.05o", "30400920.05n"}, 120},
    {"m8t_gps_bds", "hk-tst-2019-m8t-drive", "spp.conf", 0, "G,C",
     {"COM3_190428_124409.obs", "hksc1180.19n", "hksc1180.19b"}, 1760},
    {"f9p_gps", "hk-tst-2020-f9p-static", "spp_gps.conf", 0, "G",
     {"2020_06_03_TST_03.obs", "hksc155c.20n", "hksc155d.20n"}, 986},
    {"f9p_gps_bds", "hk-tst-2020-f9p-static", "spp.conf", 0, "G,C",
     {"2020_06_03_TST_03.obs", "hksc155c.20n", "hksc155d.20n", "hksc155c.20b", "hksc155d.20b"}, 986},
    {"f9p_all4", "hk-tst-2020-f9p-static", "spp.conf", 45, "G,R,E,C",
     {"2020_06_03_TST_03.obs", "hksc155c.20n", "hksc155d.20n", "hksc155c.20b", "hksc155d.20b", "hksc155c.20l",
      "hksc155d.20l", "hksc155c.20g", "hksc155d.20g"},
     986},
};

INSTANTIATE_TEST_SUITE_P(RealData, SppVsRtklib, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

}  // namespace

namespace {

// `--weighting gogps --gate none`: every epoch with enough satellites is solved;
// the others say why (few-sats), and each epoch has exactly one row.
TEST(SppNoGate, EveryEpochWithEnoughSatellitesIsSolved) {
  const std::string d = shared_data("hk-tst-2019-m8t-drive");
  const fs::path tmp = fs::temp_directory_path() / ("skyray_nogate_" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  const std::string csv = (tmp / "sol.csv").string();
  ASSERT_EQ(run(quote(SKYRAY_CLI_PATH) + " spp " + quote(d + "/COM3_190428_124409.obs") + " " + quote(d + "/hksc1180.19n") +
                " " + quote(d + "/hksc1180.19b") + " --systems G,C --weighting gogps --gate none --out " + quote(csv) +
                " --sats " + quote((tmp / "sats.csv").string()) + " 2>/dev/null"),
            0);
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t,lat_deg,lon_deg,height_m,n_sat,hdop,status");
  int rows = 0, ok = 0, few = 0;
  while (std::getline(in, line)) {
    ++rows;
    const std::string status = line.substr(line.rfind(',') + 1);
    if (status == "ok") {
      ++ok;
    } else {
      ASSERT_EQ(status, "few-sats") << line;
      // n_sat column: fewer than the 5 unknowns of a GPS+BDS solution.
      std::vector<std::string> f;
      std::stringstream ss(line);
      std::string x;
      while (std::getline(ss, x, ',')) f.push_back(x);
      EXPECT_LT(std::stoi(f[4]), 5) << line;
      ++few;
    }
  }
  std::printf("gogps/none on the M8T drive: %d rows, %d ok, %d few-sats\n", rows, ok, few);
  EXPECT_EQ(rows, 1760);
  EXPECT_GT(ok, 1700);

  // --sats: one row per satellite used in each fix. The leverages are the hat
  // matrix's diagonal, so per epoch they sum to its rank: 3 position + one clock
  // per constellation present (GPS and BDS: 5; an epoch with one system: 4).
  std::ifstream sats(tmp / "sats.csv");
  std::getline(sats, line);
  EXPECT_EQ(line, "t,sat,az_deg,el_deg,cn0_dbhz,residual_m,leverage,x_m,y_m,z_m");
  std::map<std::string, std::pair<double, std::set<char>>> per_epoch;
  while (std::getline(sats, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    ASSERT_EQ(f.size(), 10u) << line;
    const double h = std::stod(f[6]);
    EXPECT_GE(h, 0.0) << line;
    EXPECT_LE(h, 1.0) << line;
    EXPECT_GE(std::stod(f[3]), 15.0) << line;  // the 15 deg mask
    auto& e = per_epoch[f[0]];
    e.first += h;
    e.second.insert(f[1][0]);
  }
  EXPECT_GE(static_cast<int>(per_epoch.size()), ok);  // every ok epoch (and any converged one) has rows
  for (const auto& [t, e] : per_epoch)
    EXPECT_NEAR(e.first, 3.0 + static_cast<double>(e.second.size()), 0.01) << t;
  fs::remove_all(tmp);
}

}  // namespace
