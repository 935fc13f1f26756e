// Same seed -> byte-identical dataset folder; different seed -> different
// city and different files. LiDAR + poses only (no shared data needed); the
// GNSS part is covered in sim_realdata_test.cpp.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <fstream>
#include <sstream>

#include "ports/sim/sim_runner.hpp"
#include "tests/unit/sim/scratch_dir.hpp"

namespace fs = std::filesystem;

namespace skyray::sim {
namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Relative path -> contents of every file below dir.
std::map<std::string, std::string> tree(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = slurp(e.path());
  return out;
}

SimOptions small(const fs::path& out, std::uint64_t seed, int threads) {
  SimOptions o;
  o.preset = "medium";
  o.seed = seed;
  o.duration_s = 1.5;
  o.out_dir = out.string();
  o.lidar_model = "VLP-16";
  o.gnss = false;
  o.pcap = true;   // packets are handed over in frame order whatever the thread count
  o.xsens = true;  // ahrs/mt.bin and streams/dataset.yaml
  o.threads = threads;
  return o;
}

TEST(Determinism, SameSeedSameBytesDifferentSeedDifferentCity) {
  const fs::path base = test::scratch_path("skyray_sim_det");
  fs::remove_all(base);
  SimSummary s;
  std::string err;
  // Thread count must not matter either.
  ASSERT_TRUE(run_sim(small(base / "a", 42, 2), &s, &err)) << err;
  ASSERT_TRUE(run_sim(small(base / "b", 42, 1), &s, &err)) << err;
  ASSERT_TRUE(run_sim(small(base / "c", 43, 2), &s, &err)) << err;
  const auto a = tree(base / "a"), b = tree(base / "b"), c = tree(base / "c");
  ASSERT_GT(a.size(), 15u);  // dataset.yaml, 5 csv/tum files, 15 PCD frames
  EXPECT_EQ(a.size(), b.size());
  for (const auto& [name, bytes] : a) {
    ASSERT_TRUE(b.count(name)) << name;
    EXPECT_TRUE(bytes == b.at(name)) << name << " differs between two runs with the same seed";
  }
  EXPECT_NE(a.at("sim/objects.csv"), c.at("sim/objects.csv"));
  EXPECT_NE(a.at("lidar/frames/000003.pcd"), c.at("lidar/frames/000003.pcd"));
  EXPECT_NE(a.at("truth/truth.csv"), c.at("truth/truth.csv"));
  EXPECT_NE(a.at("ahrs/mt.bin"), c.at("ahrs/mt.bin"));
  EXPECT_TRUE(a.count("lidar/drive.pcap") && a.count("streams/dataset.yaml"));
  fs::remove_all(base);
}

}  // namespace
}  // namespace skyray::sim
