// `skyray decode` bad input: exit 2 and ONE stderr line naming the file and a
// byte offset (cli.md). Inputs are synthetic, so this test needs no shared data.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <random>
#include <string>

#include "tests/unit/cli_decode/cli_run.hpp"

namespace {

using namespace skyray::test;

std::string write_file(const std::string& name, const std::string& bytes) {
  const auto p = temp_path(name);
  std::ofstream(p, std::ios::binary) << bytes;
  return p.string();
}

std::string noise(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::string s(n, '\0');
  for (auto& c : s) c = static_cast<char>(rng() & 0xFF);
  // No accidental pcap magic or UBX sync at the start.
  s[0] = 'x';
  return s;
}

void expect_one_line(const CliResult& r, const std::string& file, const std::string& what) {
  EXPECT_EQ(r.status, 2) << what << ": " << r.err;
  EXPECT_NE(r.err.find(file), std::string::npos) << what << ": " << r.err;
  EXPECT_NE(r.err.find("byte offset"), std::string::npos) << what << ": " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << what << ": " << r.err;
}

TEST(DecodeBadInput, NoiseIsRejectedByEveryKind) {
  const std::string f = write_file("noise.bin", noise(4000, 7));
  for (const char* kind : {"ubx", "xsens", "velodyne", "pcap"}) expect_one_line(run_cli(std::string("decode ") + kind + " '" + f + "'"), f, kind);
}

TEST(DecodeBadInput, EmptyFile) {
  const std::string f = write_file("empty.bin", "");
  for (const char* kind : {"ubx", "xsens", "velodyne", "pcap"}) expect_one_line(run_cli(std::string("decode ") + kind + " '" + f + "'"), f, kind);
}

TEST(DecodeBadInput, RawVelodyneStreamWithAPartialPayloadNamesWhereItStarts) {
  // Two whole 1206-byte payloads then 100 bytes: the bad part starts at 2412.
  const std::string f = write_file("partial.vel", std::string(2 * 1206 + 100, '\0'));
  const CliResult r = run_cli("decode velodyne '" + f + "' --model VLP-16");
  expect_one_line(r, f, "partial");
  EXPECT_NE(r.err.find("byte offset 2412"), std::string::npos) << r.err;
}

TEST(DecodeBadInput, RawVelodynePayloadWithABadBlockFlag) {
  std::string pkt(1206, '\0');
  for (int b = 0; b < 12; ++b) {
    pkt[static_cast<std::size_t>(b * 100)] = static_cast<char>(0xFF);
    pkt[static_cast<std::size_t>(b * 100 + 1)] = static_cast<char>(0xEE);
  }
  pkt[1204] = 0x37;
  pkt[1205] = 0x22;
  std::string second = pkt;
  second[0] = 0x12;  // second packet: first block flag broken (protocols.md 2.3)
  const std::string f = write_file("flag.vel", pkt + second);
  const CliResult r = run_cli("decode velodyne '" + f + "' --model VLP-16");
  expect_one_line(r, f, "flag");
  EXPECT_NE(r.err.find("byte offset 1206"), std::string::npos) << r.err;
}

TEST(DecodeBadInput, TruncatedXbusFrameAndBadChecksum) {
  // FA FF 36 02 | 10 20 | CS wrong.
  const std::string bad = std::string("\xFA\xFF\x36\x02\x10\x20\x00", 7);
  const std::string f = write_file("badcs.xbus", bad);
  const CliResult r = run_cli("decode xsens '" + f + "'");
  expect_one_line(r, f, "xbus");
  EXPECT_NE(r.err.find("byte offset 6"), std::string::npos) << r.err;
}

TEST(DecodeBadInput, UsageErrorsAndMissingFile) {
  EXPECT_EQ(run_cli("decode").status, 2);
  EXPECT_EQ(run_cli("decode gpx /dev/null").status, 2);
  const CliResult r = run_cli("decode ubx /nonexistent/file.ubx");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("/nonexistent/file.ubx"), std::string::npos);
  EXPECT_EQ(run_cli("decode velodyne /dev/null --model HDL-64").status, 2);
}

TEST(DecodeBadInput, EvalSkyplotTimesMustBeNumbers) {
  // Parsed before any file is read: the dataset and run folders need not exist.
  for (const char* bad : {"12x", "nan", "1,,2", "inf"}) {
    const CliResult r = run_cli(std::string("eval /nonexistent/d /nonexistent/r --skyplot-t ") + bad + " --out /tmp/x");
    EXPECT_EQ(r.status, 2) << bad;
    EXPECT_NE(r.err.find("--skyplot-t"), std::string::npos) << bad << ": " << r.err;
  }
  const CliResult ok = run_cli("eval /nonexistent/d /nonexistent/r --skyplot-t 100.5,200 --out /tmp/x");
  EXPECT_EQ(ok.status, 2);  // the times parse; the missing dataset is what fails
  EXPECT_EQ(ok.err.find("--skyplot-t"), std::string::npos) << ok.err;
  EXPECT_NE(ok.err.find("/nonexistent/d"), std::string::npos) << ok.err;
}

}  // namespace
