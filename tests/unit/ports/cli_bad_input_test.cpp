// The CLI contract for bad input: exit status 2 and one line on stderr naming
// the file (and line/field where there is one); never a crash.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/common/test_data.hpp"
#include "tests/unit/cli_decode/cli_run.hpp"

namespace {

namespace fs = std::filesystem;

using skyray::test::CliResult;
using skyray::test::run_cli;

std::string write_tmp(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("skyray_bad_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p) << text;
  return p.string();
}

TEST(CliBadInput, ExitTwoWithMessage) {
  const std::string obs = skyray::test::bundled_data("rtklib-test-rinex/07590920.05o");
  const std::string nav = skyray::test::bundled_data("rtklib-test-rinex/07590920.05n");
  const std::string out = (fs::temp_directory_path() / "skyray_bad_out.csv").string();
  const std::string empty = write_tmp("empty.obs", "");
  const std::string header_only = write_tmp("hdr.obs",
      "     2.10           OBSERVATION DATA    G (GPS)             RINEX VERSION / TYPE\n"
      "     2    C1    L1                                          # / TYPES OF OBSERV\n"
      "                                                            END OF HEADER\n");
  const std::string nan_nav = write_tmp("nan.nav",
      "     2.10           N: GPS NAV DATA                         RINEX VERSION / TYPE\n"
      "                                                            END OF HEADER\n"
      " 3 05  4  2  0  0  0.0     nan         0.0                 0.0\n");
  struct Case {
    std::string args, expect;
  } cases[] = {
      {"spp '" + empty + "' '" + nav + "' --out '" + out + "'", "empty file"},
      {"spp '" + header_only + "' '" + nav + "' --out '" + out + "'", "no observation epochs"},
      {"spp '" + obs + "' '" + nan_nav + "' --out '" + out + "'", "nan.nav:3"},
      {"spp '" + obs + "' /nonexistent.nav --out '" + out + "'", "cannot open"},
      {"spp '" + obs + "' --out '" + out + "'", "navigation file"},
      {"spp '" + obs + "' '" + nav + "'", "--out"},
      {"spp '" + obs + "' '" + nav + "' --mask-deg nan --out '" + out + "'", "--mask-deg"},
      {"spp '" + obs + "' '" + nav + "' --systems X --out '" + out + "'", "--systems"},
      {"frobnicate", "unknown command"},
  };
  for (const Case& c : cases) {
    const CliResult r = run_cli(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << "\n" << r.err;
  }
  // And the good case exits 0.
  EXPECT_EQ(run_cli("spp '" + obs + "' '" + nav + "' --out '" + out + "'").status, 0);
  fs::remove(empty);
  fs::remove(header_only);
  fs::remove(nan_nav);
}

// Asked-for help is not bad usage: usage on stdout, exit 0; an unknown command
// with --help is still a usage error.
TEST(CliHelp, HelpGoesToStdoutWithExitZero) {
  for (const char* a : {"--help", "-h", "help"}) {
    const CliResult r = run_cli(a);
    EXPECT_EQ(r.status, 0) << a;
    EXPECT_NE(r.out.find("usage: skyray"), std::string::npos) << a << "\n" << r.out;
    for (const char* cmd : {"spp <obs.rnx>", "run <dataset-dir>", "eval <dataset-dir>", "sim <", "decode ", "live "})
      EXPECT_NE(r.out.find(cmd), std::string::npos) << a << " lacks " << cmd << "\n" << r.out;
  }
  const CliResult run_help = run_cli("run --help");
  EXPECT_EQ(run_help.status, 0);
  EXPECT_NE(run_help.out.find("usage: skyray run <dataset-dir>"), std::string::npos) << run_help.out;
  EXPECT_EQ(run_help.out.find("spp <obs.rnx>"), std::string::npos) << "only the asked command";
  const CliResult unknown = run_cli("frobnicate --help");
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.err.find("unknown command"), std::string::npos) << unknown.err;
}

// skyray run on raw-stream datasets whose streams are unusable: exit 2 and
// exactly one stderr line naming the stream file (checked before any LiDAR
// or map work, so no real drive is needed).
TEST(CliBadInput, RunRefusesUnusableRawStreamsInOneLine) {
  const fs::path dir = fs::temp_directory_path() / ("skyray_bad_streams_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "noise.ubx") << std::string(4000, 'x');
  std::ofstream(dir / "noise.pcap") << std::string(4000, 'y');
  std::ofstream(dir / "noise.bin") << std::string(4000, 'z');
  std::ofstream(dir / "poses.tum") << "0 0 0 0 0 0 0 1\n";
  const std::string good_gnss = "gnss: {obs: '" + skyray::test::bundled_data("rtklib-test-rinex/07590920.05o") +
                                "', nav: '" + skyray::test::bundled_data("rtklib-test-rinex/07590920.05n") + "'}\n";
  struct Case {
    std::string gnss, lidar, att, expect;
  } cases[] = {
      {"gnss: {ubx: noise.ubx}\n", "lidar: {pcap: noise.pcap, model: VLP-16}\n", "xsens: noise.bin\n",
       "noise.ubx: no UBX frame"},
      {good_gnss, "lidar: {pcap: noise.pcap, model: VLP-16}\n", "xsens: noise.bin\n", "noise.pcap: byte offset 4: not a readable pcap"},
      {good_gnss, "lidar: {frames: f.csv}\n", "xsens: noise.bin\n", "noise.bin: no Xbus frame"},
      {"gnss: {ubx: missing.ubx}\n", "", "", "gnss.ubx': file not found"},
  };
  for (const Case& c : cases) {
    std::ofstream(dir / "frames.csv") << "t,file\n";
    std::ofstream(dir / "f.csv") << "t,file\n";
    std::ofstream(dir / "dataset.yaml") << "format: skyray-dataset/1\n" << c.gnss << c.lidar << c.att
                                        << "odometry: poses.tum\n";
    const CliResult r = run_cli("run '" + dir.string() + "' --out '" + (dir / "run").string() + "'");
    EXPECT_EQ(r.status, 2) << c.expect << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  fs::remove_all(dir);
}

}  // namespace
