// `skyray live` side inputs: a Velodyne capture replayed from pcap and an
// Xsens Xbus file are decoded and counted (the LiDAR pipeline does not exist
// yet, so counting is all live does with them). Counts are the ones
// velodyne-pcap-small/PROVENANCE.md gives: 84 data + 16 position packets.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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

}  // namespace
