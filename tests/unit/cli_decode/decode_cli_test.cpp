// `skyray decode` on the real fixtures of ../shared/data, against references
// that do not come from our decoders: RTKLIB convbin's RINEX of the same UBX
// bytes, Xsens MT Manager's printout of the golden packets, the facts in the
// PROVENANCE.md of the Velodyne captures, nebula's reference cloud size.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/common/test_data.hpp"
#include "tests/unit/cli_decode/cli_run.hpp"

namespace {

using namespace skyray::test;

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// ---- UBX vs convbin RINEX 3.04 ------------------------------------------------
struct RinexValue {
  double pr = 0, dop = 0, snr = 0;
  bool has_pr = false;
};

// key "second-of-day|sat|code" -> values
std::map<std::string, RinexValue> read_rinex3(const std::string& path, int* epochs) {
  std::map<char, std::vector<std::string>> types;
  std::map<std::string, RinexValue> out;
  std::ifstream in(path);
  std::string l;
  while (std::getline(in, l) && l.find("END OF HEADER") == std::string::npos) {
    if (l.find("SYS / # / OBS TYPES") != std::string::npos) {
      const int n = std::stoi(l.substr(3, 3));
      for (int k = 0; k < n; ++k) types[l[0]].push_back(l.substr(7 + 4 * static_cast<std::size_t>(k), 3));
    }
  }
  long sod = 0;
  *epochs = 0;
  while (std::getline(in, l)) {
    if (!l.empty() && l[0] == '>') {
      sod = std::stol(l.substr(13, 2)) * 3600 + std::stol(l.substr(16, 2)) * 60 + std::lround(std::stod(l.substr(18, 11)));
      ++*epochs;
      continue;
    }
    if (l.size() < 3) continue;
    const auto& t = types[l[0]];
    for (std::size_t k = 0; k < t.size(); ++k) {
      const std::size_t col = 3 + 16 * k;
      if (col >= l.size()) break;
      const std::string num = l.substr(col, 14);
      if (num.find_first_not_of(' ') == std::string::npos) continue;
      RinexValue& v = out[std::to_string(sod) + "|" + l.substr(0, 3) + "|" + t[k].substr(1, 2)];
      const double x = std::stod(num);
      if (t[k][0] == 'C') {
        v.pr = x;
        v.has_pr = true;
      } else if (t[k][0] == 'D') {
        v.dop = x;
      } else if (t[k][0] == 'S') {
        v.snr = x;
      }
    }
  }
  return out;
}

TEST(DecodeUbx, RawxRowsMatchConvbinRinex) {
  const std::string ubx = shared_data("ubx-rawx-fixtures/pygpsdata-RXMRAWX.ubx");
  const auto out = temp_path("rawx.csv");
  const CliResult r = run_cli("decode ubx '" + ubx + "' --out '" + out.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const Csv csv = read_csv(out);
  ASSERT_EQ(csv.header, (std::vector<std::string>{"t", "sat", "sig", "pr_m", "cp_cyc", "do_hz", "cn0_dbhz", "lock_ms"}));
  int epochs = 0;
  const auto ref = read_rinex3(shared_data("ubx-rawx-fixtures/pygpsdata-RXMRAWX.obs"), &epochs);
  ASSERT_EQ(epochs, 14);  // PROVENANCE: convbin writes 14 epochs
  std::set<std::string> times, matched;
  for (const auto& row : csv.rows) {
    ASSERT_EQ(row.size(), 8u);
    times.insert(row[0]);
    // t is GPST seconds since 1980; the RINEX epoch is GPST calendar time.
    const double t = std::stod(row[0]);
    const long sod = std::lround(std::fmod(t, 86400.0));
    const auto it = ref.find(std::to_string(sod) + "|" + row[1] + "|" + row[2]);
    if (it == ref.end() || row[3].empty()) continue;
    matched.insert(it->first);
    EXPECT_NEAR(std::stod(row[3]), it->second.pr, 0.0011) << row[1] << " " << row[2];
    EXPECT_NEAR(std::stod(row[5]), it->second.dop, 0.0011) << row[1];
    EXPECT_NEAR(std::stod(row[6]), it->second.snr, 0.5) << row[1];
  }
  EXPECT_EQ(times.size(), 14u);
  // Every pseudorange convbin wrote has its row.
  int ref_pr = 0;
  for (const auto& [k, v] : ref)
    if (v.has_pr) {
      ++ref_pr;
      EXPECT_TRUE(matched.count(k) == 1) << "no row for " << k;
    }
  EXPECT_GT(ref_pr, 14 * 20);  // 20-23 satellites per epoch (PROVENANCE)
  // First epoch: GPS week 2327, TOW 223793 (PROVENANCE) -> 2327*604800 + 223793 s.
  EXPECT_EQ(*times.begin(), "1407593393.000000");
  // No SFRBX ephemeris / NAV-PVT in this log: no side files.
  EXPECT_FALSE(std::filesystem::exists(temp_path("rawx.ephemeris.csv")));
  EXPECT_FALSE(std::filesystem::exists(temp_path("rawx.pvt.csv")));
}

TEST(DecodeUbx, OtherRxmMessagesAreCountedNotFatal) {
  const auto out = temp_path("rxm.csv");
  const CliResult r = run_cli("decode ubx '" + shared_data("ubx-rawx-fixtures/pygpsdata-RXM.ubx") + "' --out '" + out.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("5 frames"), std::string::npos) << r.err;  // PROVENANCE: five frames
  EXPECT_EQ(read_csv(out).rows.size(), 0u);
  EXPECT_EQ(read_csv(out).header.size(), 8u);
}

TEST(DecodeUbx, CorruptFrameIsExitTwoWithItsByteOffset) {
  std::string bytes = slurp(shared_data("ubx-rawx-fixtures/pygpsdata-RXMRAWX.ubx"));
  ASSERT_GT(bytes.size(), 5000u);
  // Find the 5th frame start by its sync bytes and length field, flip a payload byte.
  std::size_t p = 0;
  for (int k = 0; k < 4; ++k) {
    ASSERT_EQ(static_cast<unsigned char>(bytes[p]), 0xB5u);
    p += 8 + static_cast<std::size_t>(static_cast<unsigned char>(bytes[p + 4]) | (static_cast<unsigned char>(bytes[p + 5]) << 8));
  }
  const std::size_t len = static_cast<std::size_t>(static_cast<unsigned char>(bytes[p + 4]) | (static_cast<unsigned char>(bytes[p + 5]) << 8));
  bytes[p + 30] = static_cast<char>(bytes[p + 30] ^ 0x40);
  const auto bad = temp_path("corrupt.ubx");
  std::ofstream(bad, std::ios::binary) << bytes;
  const CliResult r = run_cli("decode ubx '" + bad.string() + "' --out '" + temp_path("c.csv").string() + "'");
  EXPECT_EQ(r.status, 2);
  const std::size_t end = p + 8 + len - 1;  // last checksum byte of the damaged frame
  EXPECT_NE(r.err.find("byte offset " + std::to_string(end)), std::string::npos) << r.err << " want " << end;
  EXPECT_NE(r.err.find(bad.string()), std::string::npos);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
}

// ---- Xsens vs MT Manager -------------------------------------------------------
std::vector<std::uint8_t> hex_bytes(const std::string& text) {
  std::vector<std::uint8_t> out;
  std::istringstream in(text);
  std::string h;
  while (in >> h) out.push_back(static_cast<std::uint8_t>(std::stoul(h, nullptr, 16)));
  return out;
}

TEST(DecodeXsens, GoldenPacketsMatchMtManager) {
  const std::string md = slurp(shared_data("xsens-mti300-packets/mtmanager_packets.md"));
  ASSERT_FALSE(md.empty());
  std::string stream;
  std::vector<std::string> decoded;
  std::size_t p = 0;
  while ((p = md.find("## Raw Data", p)) != std::string::npos) {
    const std::size_t a = md.find("```", p) + 3, b = md.find("```", a);
    const std::size_t c = md.find("## Decoded Info", b), d = md.find("```", c) + 3, e = md.find("```", d);
    const auto payload = hex_bytes(md.substr(a, b - a));
    // Xbus framing (docs/protocols.md 3.1): FA FF 36 LEN [ext] data CS, sum(BID..CS) = 0 mod 256.
    std::vector<std::uint8_t> f = {0xFA, 0xFF, 0x36};
    if (payload.size() < 0xFF) f.push_back(static_cast<std::uint8_t>(payload.size()));
    else f.insert(f.end(), {0xFF, static_cast<std::uint8_t>(payload.size() >> 8), static_cast<std::uint8_t>(payload.size())});
    f.insert(f.end(), payload.begin(), payload.end());
    unsigned sum = 0;
    for (std::size_t i = 1; i < f.size(); ++i) sum += f[i];
    f.push_back(static_cast<std::uint8_t>(0x100 - (sum & 0xFF)));
    stream.append("noise\r\n");  // bytes between frames are skipped, not fatal
    stream.append(reinterpret_cast<const char*>(f.data()), f.size());
    decoded.push_back(md.substr(d, e - d));
    p = e;
  }
  ASSERT_GE(decoded.size(), 6u);  // PROVENANCE: six golden packets
  const auto in = temp_path("golden.xbus");
  std::ofstream(in, std::ios::binary) << stream;
  const auto out = temp_path("xsens.csv");
  const CliResult r = run_cli("decode xsens '" + in.string() + "' --out '" + out.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const Csv csv = read_csv(out);
  ASSERT_EQ(csv.header, (std::vector<std::string>{"t", "packet_counter", "qw", "qx", "qy", "qz", "acc_x", "acc_y", "acc_z",
                                                  "gyr_x", "gyr_y", "gyr_z"}));
  ASSERT_EQ(csv.rows.size(), decoded.size());
  const std::regex counter(R"(\(PacketCounter, 2 bytes, (\d+)\))");
  const std::regex fine(R"(\(SampleTimeFine, 4 bytes, (\d+)\))");
  const std::regex quat(R"(q0:\s*(\S+), q1:\s*(\S+), q2:\s*(\S+), q3:\s*([^\)\s]+)\))");
  const std::regex acc(R"(accX:\s*(\S+), accY:\s*(\S+), accZ:\s*([^\)\s]+)\))");
  const std::regex gyr(R"(gyrX:\s*(\S+), gyrY:\s*(\S+), gyrZ:\s*([^\)\s]+)\))");
  int checked = 0;
  for (std::size_t i = 0; i < decoded.size(); ++i) {
    const auto& row = csv.rows[i];
    ASSERT_EQ(row.size(), 12u);
    std::smatch m;
    if (std::regex_search(decoded[i], m, counter)) {
      EXPECT_EQ(row[1], m[1].str()) << i;
    } else {
      EXPECT_EQ(row[1], "") << i;  // empty where the packet lacks the field
    }
    if (std::regex_search(decoded[i], m, fine)) {
      EXPECT_NEAR(std::stod(row[0]), std::stod(m[1]) * 1e-4, 1e-4) << i;
    }
    // MT Manager prints the orientation quaternion first (DeltaQ also has q0..q3, later).
    if (decoded[i].find("(Quaternion") != std::string::npos && std::regex_search(decoded[i], m, quat)) {
      for (int k = 0; k < 4; ++k) EXPECT_NEAR(std::stod(row[2 + static_cast<std::size_t>(k)]), std::stod(m[static_cast<std::size_t>(k) + 1]), 1e-7) << i;
      ++checked;
    } else {
      EXPECT_EQ(row[2], "") << i;
    }
    if (std::regex_search(decoded[i], m, acc)) {
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(std::stod(row[6 + static_cast<std::size_t>(k)]), std::stod(m[static_cast<std::size_t>(k) + 1]), 1e-6) << i;
    }
    if (std::regex_search(decoded[i], m, gyr)) {
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(std::stod(row[9 + static_cast<std::size_t>(k)]), std::stod(m[static_cast<std::size_t>(k) + 1]), 1e-7) << i;
    }
  }
  EXPECT_GE(checked, 1);
}

// ---- Velodyne ------------------------------------------------------------------
struct PointSummary {
  std::set<long> frames;
  int max_ring = -1;
  double t_min = 1e300, t_max = -1e300;
  std::map<long, long> per_frame;
  std::size_t rows = 0;
};

PointSummary summarize(const Csv& csv) {
  PointSummary s;
  for (const auto& r : csv.rows) {
    const long f = std::stol(r[0]);
    s.frames.insert(f);
    ++s.per_frame[f];
    s.max_ring = std::max(s.max_ring, std::stoi(r[6]));
    const double t = std::stod(r[1]);
    s.t_min = std::min(s.t_min, t);
    s.t_max = std::max(s.t_max, t);
    const double az = std::stod(r[7]);
    EXPECT_TRUE(az >= 0.0 && az < 360.0) << az;
  }
  s.rows = csv.rows.size();
  return s;
}

TEST(DecodeVelodyne, Hdl32eCaptureMatchesItsProvenance) {
  const auto out = temp_path("hdl.csv");
  const CliResult r = run_cli("decode pcap '" + shared_data("velodyne-pcap-small/hdl32e_lidarutils.pcap") + "' --out '" + out.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("91 data packets"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("HDL-32E"), std::string::npos) << r.err;
  const Csv csv = read_csv(out);
  ASSERT_EQ(csv.header, (std::vector<std::string>{"frame", "t", "x", "y", "z", "intensity", "ring", "azimuth_deg"}));
  const PointSummary s = summarize(csv);
  EXPECT_EQ(s.max_ring, 31);
  EXPECT_LE(s.rows, 91u * 384u);
  EXPECT_GT(s.rows, 91u * 384u / 2);
  // $GPRMC,214616,...,111212 in the position packets: 2012-12-11 21:46:16 UTC,
  // Unix 1355262376. Point times lie in that hour and span the 0.050 s capture.
  EXPECT_GT(s.t_min, 1355262376.0 - 60.0);
  EXPECT_LT(s.t_max, 1355262376.0 + 60.0);
  EXPECT_NEAR(s.t_max - s.t_min, 0.050, 0.005);
  // ~215 deg starting at ~221 deg crosses 0 deg once: two frames.
  EXPECT_EQ(s.frames, (std::set<long>{0, 1}));
}

TEST(DecodeVelodyne, Vlp16CaptureIsDetectedDespiteItsProductId) {
  const auto out = temp_path("vlp.csv");
  const CliResult r = run_cli("decode pcap '" + shared_data("velodyne-pcap-small/vlp16_lidarutils.pcap") + "' --out '" + out.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("84 data packets"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("VLP-16"), std::string::npos) << r.err;  // byte 1205 says HDL-32E (PROVENANCE)
  const PointSummary s = summarize(read_csv(out));
  EXPECT_EQ(s.max_ring, 15);
  EXPECT_NEAR(s.t_max - s.t_min, 0.110, 0.005);
  EXPECT_EQ(s.frames.size(), 2u);  // ~400 deg of azimuth
}

TEST(DecodeVelodyne, NebulaScanSizeAndRawStreamEqualsPcap) {
  const std::string pcap = shared_data("velodyne-vlp16-decoded-reference/vlp16_from_db3.pcap");
  const auto out = temp_path("neb.csv");
  const CliResult r = run_cli("decode pcap '" + pcap + "' --min-range-m 0.3 --max-range-m 300 --out '" + out.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const Csv csv = read_csv(out);
  const PointSummary s = summarize(csv);
  // Nebula's reference cloud of the 4th bag scan (wrap to wrap, our frame 3) has
  // 14,831 points; nebula also drops azimuths above 359 deg (cloud_max_angle),
  // which we keep, so allow that sliver (~0.3 %).
  ASSERT_TRUE(s.per_frame.count(3));
  EXPECT_NEAR(static_cast<double>(s.per_frame.at(3)), 14831.0, 75.0);

  // The same payloads as a raw 1206-byte stream (cut at the fixed 42-byte
  // Ethernet/IPv4/UDP offset, valid for this plain capture) decode to the same
  // points; t is then seconds since the top of the hour.
  const std::string bytes = slurp(pcap);
  std::string raw;
  std::size_t p = 24;
  while (p + 16 <= bytes.size()) {
    const auto u32 = [&](std::size_t o) {
      return static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[o])) |
             (static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[o + 1])) << 8) |
             (static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[o + 2])) << 16) |
             (static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[o + 3])) << 24);
    };
    const std::uint32_t incl = u32(p + 8);
    if (incl == 1248) raw.append(bytes, p + 16 + 42, 1206);
    p += 16 + incl;
  }
  ASSERT_EQ(raw.size(), 603u * 1206u);  // 151+151+151+150 packets (PROVENANCE)
  const auto rawf = temp_path("neb.raw");
  std::ofstream(rawf, std::ios::binary) << raw;
  const auto out2 = temp_path("neb_raw.csv");
  const CliResult r2 = run_cli("decode velodyne '" + rawf.string() + "' --model VLP-16 --min-range-m 0.3 --max-range-m 300 --out '" + out2.string() + "'");
  ASSERT_EQ(r2.status, 0) << r2.err;
  const Csv csv2 = read_csv(out2);
  ASSERT_EQ(csv2.rows.size(), csv.rows.size());
  for (std::size_t i = 0; i < csv.rows.size(); i += 97) {
    for (int k : {0, 2, 3, 4, 5, 6, 7}) ASSERT_EQ(csv2.rows[i][static_cast<std::size_t>(k)], csv.rows[i][static_cast<std::size_t>(k)]) << i;
    EXPECT_NEAR(std::stod(csv2.rows[i][1]), std::fmod(std::stod(csv.rows[i][1]), 3600.0), 1e-4) << i;
  }
}

}  // namespace
