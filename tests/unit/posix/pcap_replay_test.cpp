// PcapReplayPort on the small real captures of velodyne-pcap-small (MIT,
// rust-lidar-utils): datagram counts and capture span as PROVENANCE.md gives them.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "ports/posix/pcap_replay_port.hpp"
#include "tests/common/test_data.hpp"

namespace {

using namespace skyray::ports;
namespace fs = std::filesystem;

struct ReplayCount {
  int data = 0, position = 0, other = 0;
  std::int64_t first_ns = 0, last_ns = 0;
};

ReplayCount replay(const std::string& file, std::uint16_t port, PcapReplayConfig::Pacing pacing) {
  PcapReplayPort p(PcapReplayConfig{skyray::test::shared_data("velodyne-pcap-small/" + file), port, pacing});
  ReplayCount n;
  EXPECT_TRUE(p.open()) << "missing shared data: " << file;
  std::uint8_t buf[2048];
  for (int turn = 0; turn < 100000; ++turn) {
    const ReadChunk c = p.read(buf, sizeof buf, 50);
    if (c.status == PortStatus::kEnd || c.status == PortStatus::kError) break;
    if (c.status != PortStatus::kOk) continue;
    if (n.first_ns == 0) n.first_ns = c.source_time_ns;
    n.last_ns = c.source_time_ns;
    if (c.dst_port == 2368 && c.size == 1206) ++n.data;
    else if (c.dst_port == 8308 && c.size == 512) ++n.position;
    else ++n.other;
  }
  EXPECT_EQ(p.capture_status(), skyray::Status::kOk);
  return n;
}

TEST(PcapReplayPort, RealCapturesGiveTheDatagramCountsOfTheirProvenance) {
  const ReplayCount hdl = replay("hdl32e_lidarutils.pcap", 0, PcapReplayConfig::Pacing::kFast);
  EXPECT_EQ(hdl.data, 91);
  EXPECT_EQ(hdl.position, 9);
  EXPECT_EQ(hdl.other, 0);
  const ReplayCount vlp = replay("vlp16_lidarutils.pcap", 0, PcapReplayConfig::Pacing::kFast);
  EXPECT_EQ(vlp.data, 84);
  EXPECT_EQ(vlp.position, 16);
  // The port filter keeps only the data port.
  const ReplayCount only = replay("vlp16_lidarutils.pcap", 2368, PcapReplayConfig::Pacing::kFast);
  EXPECT_EQ(only.data, 84);
  EXPECT_EQ(only.position, 0);
}

TEST(PcapReplayPort, RealTimePacingTakesAtLeastTheCaptureSpan) {
  const std::int64_t t0 = monotonic_ns();
  const ReplayCount vlp = replay("vlp16_lidarutils.pcap", 0, PcapReplayConfig::Pacing::kRealTime);
  const std::int64_t wall = monotonic_ns() - t0;
  const std::int64_t span = vlp.last_ns - vlp.first_ns;
  EXPECT_GT(span, 100000000LL);  // PROVENANCE: 0.110 s capture
  EXPECT_GE(wall, span);         // no datagram released before its capture offset
  EXPECT_EQ(vlp.data, 84);
}

TEST(PcapReplayPort, TruncatedCaptureIsAnError) {
  const auto bytes = [] {
    std::ifstream in(skyray::test::shared_data("velodyne-pcap-small/hdl32e_lidarutils.pcap"), std::ios::binary);
    return std::vector<char>(std::istreambuf_iterator<char>(in), {});
  }();
  ASSERT_GT(bytes.size(), 5000u);
  const fs::path p = fs::temp_directory_path() / ("skyray_badcap_" + std::to_string(::getpid()) + ".pcap");
  {
    std::ofstream out(p, std::ios::binary);
    out.write(bytes.data(), 24);       // good file header
    const char bad[16] = {0, 0, 0, 0, 0, 0, 0, 0, 0x7f, 0x7f, 0x7f, 0x7f, 0x7f, 0x7f, 0x7f, 0x7f};
    out.write(bad, sizeof bad);        // record claiming ~2 GB
  }
  PcapReplayPort port(PcapReplayConfig{p.string(), 0, PcapReplayConfig::Pacing::kFast});
  ASSERT_TRUE(port.open());
  std::uint8_t buf[2048];
  EXPECT_EQ(port.read(buf, sizeof buf, 0).status, PortStatus::kError);
  EXPECT_NE(port.capture_status(), skyray::Status::kOk);
  fs::remove(p);
}

}  // namespace
