// `skyray live` side inputs: a Velodyne capture replayed from pcap and an
// Xsens Xbus file are decoded and counted (the LiDAR pipeline does not exist
// yet, so counting is all live does with them). Counts are the ones
// velodyne-pcap-small/PROVENANCE.md gives: 84 data + 16 position packets.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/geo/wgs84.hpp"
#include "tests/common/test_data.hpp"
#include "tests/unit/posix/ubx_stream_from_rinex.hpp"

namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string xbus_packet_counter_frame(unsigned counter) {
  // FA FF 36 05 | 10 20 02 hi lo | CS  (MTData2 with one PacketCounter item, docs/protocols.md 3)
  std::vector<unsigned char> f = {0xFA, 0xFF, 0x36, 0x05, 0x10, 0x20, 0x02,
                                  static_cast<unsigned char>(counter >> 8), static_cast<unsigned char>(counter)};
  unsigned sum = 0;
  for (std::size_t i = 1; i < f.size(); ++i) sum += f[i];
  f.push_back(static_cast<unsigned char>(0x100 - (sum & 0xFF)));
  return std::string(f.begin(), f.end());
}

TEST(LiveInputs, PcapLidarAndXbusImuAreDecodedAndCounted) {
  const fs::path d = fs::temp_directory_path() / ("skyray_live_in_" + std::to_string(::getpid()));
  fs::create_directories(d);
  const auto s = skyray::test::ubx_stream_from_rinex(skyray::test::bundled_data("rtklib-test-rinex/07590920.05o"),
                                                     skyray::test::bundled_data("rtklib-test-rinex/07590920.05n"));
  ASSERT_TRUE(s.error.empty());
  std::ofstream(d / "g.ubx", std::ios::binary).write(reinterpret_cast<const char*>(s.bytes.data()), static_cast<std::streamsize>(s.bytes.size()));
  std::string imu;
  for (unsigned k = 0; k < 5; ++k) imu += xbus_packet_counter_frame(1000 + k);
  std::ofstream(d / "imu.xbus", std::ios::binary) << imu;
  const std::string pcap = skyray::test::shared_data("velodyne-pcap-small/vlp16_lidarutils.pcap");
  ASSERT_TRUE(fs::exists(pcap)) << "missing shared data: " << pcap;
  std::ofstream(d / "in.yaml") << "gnss:\n  port: file\n  path: " << (d / "g.ubx").string() << "\nnmea:\n  port: file\n  path: "
                               << (d / "o.nmea").string() << "\nlidar:\n  port: pcap\n  path: " << pcap
                               << "\n  realtime: false\nimu:\n  port: file\n  path: " << (d / "imu.xbus").string() << "\n";
  const std::string cmd = std::string("'") + SKYRAY_CLI_PATH + "' live --config '" + (d / "in.yaml").string() + "' 2>'" +
                          (d / "err.txt").string() + "'";
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 0);
  const std::string err = read_text(d / "err.txt");
  EXPECT_NE(err.find("lidar 84 data + 16 position packets"), std::string::npos) << err;
  EXPECT_NE(err.find("imu 5 MTData2 (0 bad"), std::string::npos) << err;
  EXPECT_NE(err.find("120 epochs"), std::string::npos) << err;
}

TEST(LiveInputs, ReplayNmeaMatchesRtklibSppOfTheSameRinex) {
  // RTKLIB rnx2rtkp on 07590920.05o/.05n (shared rtklib-test-rinex/PROVENANCE.md),
  // ECEF, GPST week/TOW. Our path goes RINEX -> UBX frames -> decoder -> SPP ->
  // NMEA, so agreement to the NMEA resolution (1e-5 arc-min ~ 1.9 cm, 0.1 m
  // altitude) says the UBX round trip and the live loop lose nothing.
  const std::string pos = skyray::test::shared_data("rtklib-test-rinex/rtklib_spp_07590920.pos");
  std::ifstream in(pos);
  ASSERT_TRUE(in.good()) << "missing shared data: " << pos;
  std::map<long, Eigen::Vector3d> ref;  // GPST second of day -> ECEF
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '%') continue;
    std::istringstream ls(line);
    int week = 0;
    double tow = 0, x = 0, y = 0, z = 0;
    ls >> week >> tow >> x >> y >> z;
    ref[std::lround(tow) % 86400] = Eigen::Vector3d(x, y, z);
  }
  ASSERT_EQ(ref.size(), 115u);  // PROVENANCE: 115 solved epochs of 120

  const fs::path d = fs::temp_directory_path() / ("skyray_live_rtk_" + std::to_string(::getpid()));
  fs::create_directories(d);
  const auto s = skyray::test::ubx_stream_from_rinex(skyray::test::bundled_data("rtklib-test-rinex/07590920.05o"),
                                                     skyray::test::bundled_data("rtklib-test-rinex/07590920.05n"));
  ASSERT_TRUE(s.error.empty());
  std::ofstream(d / "g.ubx", std::ios::binary).write(reinterpret_cast<const char*>(s.bytes.data()), static_cast<std::streamsize>(s.bytes.size()));
  std::ofstream(d / "f.yaml") << "gnss:\n  port: file\n  path: " << (d / "g.ubx").string() << "\nnmea:\n  port: file\n  path: "
                              << (d / "o.nmea").string() << "\nspp:\n  systems: G\n  mask_deg: 15\n";
  const std::string cmd = std::string("'") + SKYRAY_CLI_PATH + "' live --config '" + (d / "f.yaml").string() + "' 2>/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream nmea(d / "o.nmea");
  int n = 0;
  double worst_h = 0, worst_v = 0;
  while (std::getline(nmea, line)) {
    if (line.rfind("$GNGGA,", 0) != 0) continue;
    std::vector<std::string> f;
    std::string cur;
    for (char c : line) {
      if (c == ',' || c == '*') {
        f.push_back(cur);
        cur.clear();
      } else {
        cur += c;
      }
    }
    ASSERT_GE(f.size(), 12u);
    // UTC hhmmss.ss -> GPST second of day (+13 s: GPST - UTC in 2005, IERS Bulletin C).
    const long sod = (std::stol(f[1].substr(0, 2)) * 3600 + std::stol(f[1].substr(2, 2)) * 60 + std::lround(std::stod(f[1].substr(4))) + 13) % 86400;
    const double lat = std::stod(f[2].substr(0, 2)) + std::stod(f[2].substr(2)) / 60.0;
    const double lon = std::stod(f[4].substr(0, 3)) + std::stod(f[4].substr(3)) / 60.0;
    const double h = std::stod(f[9]) + std::stod(f[11]);
    const auto it = ref.find(sod);
    ASSERT_NE(it, ref.end()) << "RTKLIB has no solution at " << sod << ": " << line;
    const skyray::Geodetic g{lat * skyray::kDegToRad, lon * skyray::kDegToRad, h};
    const Eigen::Vector3d enu = skyray::ecef_to_enu(skyray::geodetic_to_ecef(g), skyray::ecef_to_geodetic(it->second));
    worst_h = std::max(worst_h, std::hypot(enu.x(), enu.y()));
    worst_v = std::max(worst_v, std::abs(enu.z()));
    ++n;
  }
  EXPECT_GE(n, static_cast<int>(ref.size()) - 1);  // the first epoch has no ephemeris yet in a live stream
  EXPECT_LT(worst_h, 0.03);
  EXPECT_LT(worst_v, 0.08);
}

}  // namespace
