// The CLI contract for bad input: exit status 2 and one line on stderr naming
// the file (and line/field where there is one); never a crash.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/common/test_data.hpp"

namespace {

namespace fs = std::filesystem;

struct RunResult {
  int status = -1;
  std::string err;
};

RunResult run_cli(const std::string& args) {
  const fs::path errf = fs::temp_directory_path() / ("skyray_cli_err_" + std::to_string(::getpid()));
  const std::string cmd = std::string("'") + SKYRAY_CLI_PATH + "' " + args + " 2>'" + errf.string() + "' >/dev/null";
  const int rc = std::system(cmd.c_str());
  RunResult r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : 128 + WTERMSIG(rc);
  std::ifstream in(errf);
  std::getline(in, r.err, '\0');
  fs::remove(errf);
  return r;
}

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
    const RunResult r = run_cli(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << "\n" << r.err;
  }
  // And the good case exits 0.
  EXPECT_EQ(run_cli("spp '" + obs + "' '" + nav + "' --out '" + out + "'").status, 0);
  fs::remove(empty);
  fs::remove(header_only);
  fs::remove(nan_nav);
}

}  // namespace
