// The dataset's raw-stream keys end to end (label realdata: the simulator
// needs the Hong Kong broadcast ephemerides of ../shared/data, and the last
// test reads the real u-blox fixture). One 15 s `medium` drive (seed 1) is
// simulated once with --pcap --ubx --xsens; `skyray run` on its raw streams
// must give what the run on its decoded files gives.
//
// Tolerances (why they are not zero):
//  * C/N0: RAWX carries whole dB-Hz, obs.rnx three decimals, and goGPS weights
//    depend on it (metres of difference in this geometry). The reference run
//    therefore uses obs.rnx with its S fields rounded the same way; with that,
//    UBX doubles vs RINEX text (1 mm, 0.001 Hz) and re-encoded ephemerides
//    leave < 1 cm. Attitude: float32 quaternions vs 9 decimals: < 1e-7 rad.
//    So ubx + xsens with the PCD frames: every class equal, every position
//    of every method within 1 cm.
//  * LiDAR: Velodyne packets quantise azimuth to 0.01 deg and range to 2 mm
//    (the decoder's points differ from the PCD floats by up to 2.7e-4 x range,
//    docs/simulator.md), which moves some points across 0.5 m voxel faces, so a
//    few satellites near a decision threshold change class. With the pcap:
//    at least 98.5 % of satellite-epochs keep their class; WLS (which does not
//    use the classes) stays within 1 cm everywhere, and every method within
//    1 cm at every epoch whose classes all agree (CR-WLS within 0.1 m there:
//    its NLOS delays come from the reflector points themselves).
//    Measured (68b717a): 298/300 classes (99.3 %); a 60 s drive gives
//    1152/1165 (98.9 %): free-space carving and the reflector search's
//    specular check are sensitive to mm-level point changes (median 0.9 mm,
//    p99 6 mm between the PCD and decoded points; docs/hal-io.md). In paper
//    mode (no carving, closest candidate) every class is equal: tested below.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "hal/xsens/mtdata2_writer.hpp"
#include "ports/report/run_driver.hpp"
#include "ports/rinex/rinex_obs_reader.hpp"
#include "ports/sim/sim_runner.hpp"
#include "ports/streams/ubx_log_reader.hpp"
#include "ports/streams/velodyne_capture_frames.hpp"
#include "tests/common/test_data.hpp"

namespace skyray {
namespace {

namespace fs = std::filesystem;

std::string g_root;  // the simulated drive and every run, under /tmp

// SKYRAY_STREAMS_E2E_DURATION_S=60 reruns the comparison on a longer drive and
// prints its figures (docs/hal-io.md); the asserted tolerances are those of
// the default 15 s drive, so other durations only print.
double drive_duration_s() {
  const char* e = std::getenv("SKYRAY_STREAMS_E2E_DURATION_S");
  return e != nullptr && e[0] != '\0' ? std::atof(e) : 15.0;
}
bool standard_drive() { return drive_duration_s() == 15.0; }

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
void spit(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

/// obs.rnx with every S field (4th observable of each record) rounded to
/// whole dB-Hz, as RXM-RAWX carries it.
std::string round_cn0(const std::string& rinex) {
  std::istringstream in(rinex);
  std::string line, out;
  bool header = true;
  while (std::getline(in, line)) {
    if (!header && line.size() >= 65 && std::string("GRECJ").find(line[0]) != std::string::npos) {
      const std::string f = line.substr(51, 14);
      if (f.find_first_not_of(' ') != std::string::npos) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%14.3f", std::floor(std::stod(f) + 0.5));
        line.replace(51, 14, buf);
      }
    }
    if (line.find("END OF HEADER") != std::string::npos) header = false;
    out += line + "\n";
  }
  return out;
}

/// A dataset folder `name` whose yaml names the given gnss/lidar/attitude
/// lines (paths absolute into the simulated drive).
std::string make_dataset(const std::string& name, const std::string& gnss, const std::string& lidar,
                         const std::string& attitude) {
  const std::string dir = g_root + "/" + name;
  fs::create_directories(dir);
  const std::string d = g_root + "/data/";
  std::string yaml = slurp(d + "dataset.yaml");
  // Keep enu_origin and extrinsics from the simulator's yaml; replace the inputs.
  std::string ext = yaml.substr(yaml.find("extrinsics:"));
  ext = ext.substr(0, ext.find("truth:"));
  spit(dir + "/dataset.yaml", "format: skyray-dataset/1\nname: " + name +
                                  "\nenu_origin: {lat_deg: 22.2999154, lon_deg: 114.1777075, height_m: 3.000}\n" + gnss +
                                  lidar + attitude + "odometry: " + d + "odom/poses.tum\n" + ext);
  return dir;
}

struct Fix {
  double lat = 0, lon = 0, h = 0;
  bool ok = false;
};
using Track = std::map<std::string, Fix>;                      // by the t column text
using Classes = std::map<std::pair<std::string, std::string>, std::string>;  // (t, sat) -> class
using Delays = std::map<std::pair<std::string, std::string>, double>;   // (t, sat) -> delay of NLOS_CORRECTED

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> f;
  std::stringstream ss(s);
  std::string x;
  while (std::getline(ss, x, ',')) f.push_back(x);
  return f;
}

Track read_track(const std::string& file) {
  Track t;
  std::istringstream in(slurp(file));
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    const auto f = split(line);
    if (f.size() < 7) continue;
    Fix x;
    x.ok = f[6] == "ok";
    if (x.ok) x.lat = std::stod(f[1]), x.lon = std::stod(f[2]), x.h = std::stod(f[3]);
    t[f[0]] = x;
  }
  return t;
}

/// The class of every satellite-epoch, with "/residual" appended when the CR-WLS
/// residual test (not the map) de-weighted it (sats_source.csv): sats.csv shows
/// NLOS_DEWEIGHTED either way, but only a map verdict removes the satellite from
/// WLS-NE and de-weights it in R-WLS, so the two do not give the same fixes.
Classes read_classes(const std::string& run, Delays* delays = nullptr) {
  Classes c;
  std::istringstream in(slurp(run + "/sats.csv"));
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    const auto f = split(line);
    if (f.size() >= 6) c[{f[0], f[1]}] = f[5];
    if (delays != nullptr && f.size() >= 7 && f[5] == "NLOS_CORRECTED" && !f[6].empty()) (*delays)[{f[0], f[1]}] = std::stod(f[6]);
  }
  std::istringstream src(slurp(run + "/sats_source.csv"));
  std::getline(src, line);
  while (std::getline(src, line)) {
    const auto f = split(line);
    if (f.size() >= 3 && f[2] == "residual" && c.count({f[0], f[1]}) != 0) c[{f[0], f[1]}] += "/residual";
  }
  return c;
}

double distance_m(const Fix& a, const Fix& b) {
  const double dn = (a.lat - b.lat) * 111320.0, de = (a.lon - b.lon) * 111320.0 * std::cos(a.lat * M_PI / 180.0);
  return std::sqrt(dn * dn + de * de + (a.h - b.h) * (a.h - b.h));
}

ports::RunSummary run(const std::string& dataset, const std::string& name, bool expect_ok = true,
                      std::string* err_out = nullptr, const PipelineParams& params = PipelineParams::skyray_mode()) {
  ports::RunOptions ro;
  ro.params = params;
  ro.dataset_dir = dataset;
  ro.out_dir = g_root + "/run-" + name;
  ports::RunSummary rs;
  std::string err;
  const bool ok = ports::run_dataset(ro, &rs, &err);
  EXPECT_EQ(ok, expect_ok) << name << ": " << err;
  if (err_out != nullptr) *err_out = err;
  for (const auto& w : rs.input_warnings) std::printf("[%s] warning: %s\n", name.c_str(), w.c_str());
  return rs;
}

struct Comparison {
  long sats = 0, same_class = 0;
  double worst_wls_m = 0, worst_agreeing_m = 0;  // worst over all epochs / over epochs with equal classes
  double worst_agreeing_crwls_m = 0;             // CR-WLS on epochs with equal classes (and delays)
  int epochs = 0, agreeing_epochs = 0;
  // Satellite-epochs both runs corrected, and of those the ones whose delays agree within 5 cm.
  // A reflector chosen differently is a hard decision tipped by mm-level point
  // differences, like a class flip: its epoch does not count as agreeing.
  long both_corrected = 0, same_delay = 0;
};

Comparison compare(const std::string& ref, const std::string& other) {
  Comparison c;
  Delays da, db;
  const Classes a = read_classes(ref, &da), b = read_classes(other, &db);
  std::map<std::string, bool> epoch_agrees;
  for (const auto& [key, cls] : a) {
    ++c.sats;
    const auto it = b.find(key);
    const bool same = it != b.end() && it->second == cls;
    c.same_class += same ? 1 : 0;
    if (!epoch_agrees.count(key.first)) epoch_agrees[key.first] = true;
    if (!same) epoch_agrees[key.first] = false;
    const auto ia = da.find(key), ib = db.find(key);
    if (ia != da.end() && ib != db.end()) {
      ++c.both_corrected;
      const bool same_d = std::fabs(ia->second - ib->second) <= 0.05;
      c.same_delay += same_d ? 1 : 0;
      if (!same_d) epoch_agrees[key.first] = false;
    }
  }
  EXPECT_EQ(a.size(), b.size());
  for (const char* m : {"wls", "wls-ne", "r-wls", "cr-wls"}) {
    const Track ta = read_track(ref + "/" + m + ".csv"), tb = read_track(other + "/" + m + ".csv");
    EXPECT_EQ(ta.size(), tb.size()) << m;
    for (const auto& [t, fa] : ta) {
      const auto it = tb.find(t);
      EXPECT_TRUE(it != tb.end()) << m << " epoch " << t;
      if (it == tb.end()) continue;
      const bool agree = epoch_agrees.count(t) == 0 || epoch_agrees[t];
      if (std::string(m) == "wls") {
        ++c.epochs;
        c.agreeing_epochs += agree ? 1 : 0;
      }
      EXPECT_EQ(fa.ok, it->second.ok) << m << " epoch " << t << (agree ? "" : " (classes differ)");
      if (!fa.ok || !it->second.ok) continue;
      const double d = distance_m(fa, it->second);
      if (std::string(m) == "wls") c.worst_wls_m = std::max(c.worst_wls_m, d);
      if (agree && std::string(m) == "cr-wls") c.worst_agreeing_crwls_m = std::max(c.worst_agreeing_crwls_m, d);
      else if (agree) c.worst_agreeing_m = std::max(c.worst_agreeing_m, d);
    }
  }
  return c;
}

class StreamsE2e : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    g_root = "/tmp/skyray_streams_e2e_" + std::to_string(getpid());
    fs::remove_all(g_root);
    sim::SimOptions so;
    so.preset = "medium";
    so.seed = 1;
    so.duration_s = drive_duration_s();
    so.pcap = so.ubx = so.xsens = true;
    so.out_dir = g_root + "/data";
    so.shared_data_dir = test::shared_data_dir();
    sim::SimSummary ss;
    std::string err;
    ASSERT_TRUE(sim::run_sim(so, &ss, &err)) << err;
    if (standard_drive()) {
      ASSERT_EQ(ss.gnss_epochs, 16);
      ASSERT_EQ(ss.xsens_frames, 1501);
    }
    spit(g_root + "/obs_cn0_rounded.rnx", round_cn0(slurp(g_root + "/data/gnss/obs.rnx")));
  }
  static void TearDownTestSuite() { fs::remove_all(g_root); }

  static std::string d(const std::string& rel) { return g_root + "/data/" + rel; }
  static std::string rinex_gnss(const std::string& obs) {
    std::string nav;
    for (const char* f : {"hksc155c.20n", "hksc155d.20n", "hksc155c.20b", "hksc155d.20b", "hksc155c.20l", "hksc155d.20l"})
      nav += std::string(nav.empty() ? "" : ", ") + d("gnss/") + f;
    return "gnss:\n  obs: " + obs + "\n  nav: [" + nav + "]\n";
  }
  static std::string ubx_gnss(const std::string& f) { return "gnss:\n  ubx: " + f + "\n"; }
  static std::string pcd_lidar() { return "lidar:\n  frames: " + d("lidar/frames.csv") + "\n"; }
  static std::string pcap_lidar(const std::string& f) { return "lidar:\n  pcap: " + f + "\n  model: HDL-32E\n"; }
  static std::string csv_attitude() { return "attitude: " + d("ahrs/attitude.csv") + "\n"; }
  static std::string xsens_attitude(const std::string& f) { return "xsens: " + f + "\n"; }

  /// A damaged copy of a stream file: `edit` changes the bytes.
  template <class Edit>
  static std::string damaged(const std::string& src, const std::string& name, Edit edit) {
    std::string b = slurp(src);
    edit(&b);
    const std::string path = g_root + "/" + name;
    spit(path, b);
    return path;
  }

  static std::string reference() {
    static std::string ref;
    if (ref.empty()) {
      const std::string ds = make_dataset("files-cn0", rinex_gnss(g_root + "/obs_cn0_rounded.rnx"), pcd_lidar(),
                                          csv_attitude());
      const ports::RunSummary rs = run(ds, "files-cn0");
      if (standard_drive()) {
        EXPECT_EQ(rs.epochs, 16);
        EXPECT_EQ(rs.frames_inserted, 150);
      }
      ref = g_root + "/run-files-cn0";
    }
    return ref;
  }
};

TEST_F(StreamsE2e, UbxAndXsensGiveTheDecodedFilesRunExactly) {
  const std::string ds =
      make_dataset("ubx-xsens", ubx_gnss(d("gnss/raw.ubx")), pcd_lidar(), xsens_attitude(d("ahrs/mt.bin")));
  const ports::RunSummary rs = run(ds, "ubx-xsens");
  if (standard_drive()) {
    EXPECT_EQ(rs.epochs, 16);
  }
  EXPECT_EQ(rs.extrapolation_warnings, 0);
  EXPECT_TRUE(rs.input_warnings.empty());
  const Comparison c = compare(reference(), g_root + "/run-ubx-xsens");
  std::printf("ubx+xsens vs files: classes %ld/%ld, worst wls %.4f m, worst (all methods) %.4f m\n", c.same_class,
              c.sats, c.worst_wls_m, c.worst_agreeing_m);
  EXPECT_GT(c.sats, 200);
  EXPECT_EQ(c.same_class, c.sats);
  EXPECT_EQ(c.same_delay, c.both_corrected);
  EXPECT_EQ(c.agreeing_epochs, c.epochs);
  EXPECT_LT(c.worst_agreeing_m, 0.01);
  EXPECT_LT(c.worst_agreeing_crwls_m, 0.01);
}

TEST_F(StreamsE2e, TheSimulatorsStreamsDatasetMatchesWithinLidarQuantisation) {
  // streams/dataset.yaml as the simulator wrote it: ubx + pcap + xsens.
  const ports::RunSummary rs = run(d("streams"), "streams");
  std::printf("streams run: %d epochs, %d frames, %.1f s\n", rs.epochs, rs.frames_inserted, rs.seconds);
  const Comparison c = compare(reference(), g_root + "/run-streams");
  std::printf("streams vs files: classes %ld/%ld, delays %ld/%ld, %d/%d epochs with all classes and delays equal, "
              "worst wls %.4f m, worst on agreeing epochs %.4f m (cr-wls %.4f m)\n",
              c.same_class, c.sats, c.same_delay, c.both_corrected, c.agreeing_epochs, c.epochs, c.worst_wls_m,
              c.worst_agreeing_m, c.worst_agreeing_crwls_m);
  if (!standard_drive()) return;  // other durations only print (docs/hal-io.md)
  EXPECT_EQ(rs.epochs, 16);
  EXPECT_EQ(rs.frames_inserted, 150);
  EXPECT_EQ(rs.extrapolation_warnings, 0);
  EXPECT_TRUE(rs.input_warnings.empty());
  EXPECT_GE(static_cast<double>(c.same_class), 0.985 * static_cast<double>(c.sats));
  // Reflector choices flip with mm-level point changes as classes do (docs/hal-io.md):
  // 1 of 14 on the 15 s drive since the sweeps are motion-compensated (0 of 15 rigid).
  EXPECT_GE(static_cast<double>(c.same_delay), 0.85 * static_cast<double>(c.both_corrected));
  EXPECT_GT(c.both_corrected, 5);
  EXPECT_LT(c.worst_wls_m, 0.01);
  EXPECT_LT(c.worst_agreeing_m, 0.01);
  EXPECT_LT(c.worst_agreeing_crwls_m, 0.1);
  EXPECT_GT(c.agreeing_epochs, 0);
}

// Paper mode has no free-space carving, and then the mm-level LiDAR
// differences move no decision: the raw-stream run equals the decoded-file
// run in every class, and every method within 1 cm (measured: CR-WLS 4.6 mm
// worst on the 60 s drive, from the reflector points behind its delays).
TEST_F(StreamsE2e, InPaperModeTheStreamsRunEqualsTheFilesRun) {
  const std::string ref_ds = make_dataset("files-cn0-paper", rinex_gnss(g_root + "/obs_cn0_rounded.rnx"), pcd_lidar(),
                                          csv_attitude());
  run(ref_ds, "files-cn0-paper", true, nullptr, PipelineParams::paper_mode());
  const ports::RunSummary rs = run(d("streams"), "streams-paper", true, nullptr, PipelineParams::paper_mode());
  EXPECT_TRUE(rs.input_warnings.empty());
  const Comparison c = compare(g_root + "/run-files-cn0-paper", g_root + "/run-streams-paper");
  std::printf("paper mode, streams vs files: classes %ld/%ld, delays %ld/%ld, worst wls %.4f m, worst others %.4f m "
              "(cr-wls %.4f m)\n",
              c.same_class, c.sats, c.same_delay, c.both_corrected, c.worst_wls_m, c.worst_agreeing_m,
              c.worst_agreeing_crwls_m);
  if (!standard_drive()) return;  // other durations only print: 1164 / 1165 classes on the 60 s drive
  EXPECT_GT(c.sats, 200);
  EXPECT_EQ(c.same_class, c.sats);
  EXPECT_EQ(c.same_delay, c.both_corrected);
  EXPECT_EQ(c.agreeing_epochs, c.epochs);
  EXPECT_LT(c.worst_agreeing_m, 0.01);
  EXPECT_LT(c.worst_agreeing_crwls_m, 0.01);
}

TEST_F(StreamsE2e, DamagedUbxLogsAreFlaggedOrRefusedNeverACrash) {
  if (!standard_drive()) GTEST_SKIP() << "damage cases are sized for the 15 s drive";
  const std::string ubx = d("gnss/raw.ubx");
  const std::string lidar = pcd_lidar(), att = csv_attitude();
  // A flipped byte in the middle: one frame fails its checksum, the run goes on.
  const std::string flipped = damaged(ubx, "flip.ubx", [](std::string* b) { (*b)[b->size() / 2] ^= 0x5A; });
  ports::RunSummary rs = run(make_dataset("ubx-flip", ubx_gnss(flipped), lidar, att), "ubx-flip");
  ASSERT_FALSE(rs.input_warnings.empty());
  EXPECT_NE(rs.input_warnings[0].find("checksum"), std::string::npos) << rs.input_warnings[0];
  EXPECT_NE(rs.input_warnings[0].find("byte offset"), std::string::npos);
  EXPECT_GE(rs.epochs, 14);
  EXPECT_LE(rs.epochs, 16);
  // Cut inside a frame: the epochs before the cut, and the cut is said.
  const std::string cut = damaged(ubx, "cut.ubx", [](std::string* b) { b->resize(b->size() * 6 / 10 + 3); });
  rs = run(make_dataset("ubx-cut", ubx_gnss(cut), lidar, att), "ubx-cut");
  EXPECT_LT(rs.epochs, 16);
  EXPECT_GT(rs.epochs, 0);
  bool said = false;
  for (const auto& w : rs.input_warnings) said |= w.find("cut off") != std::string::npos;
  EXPECT_TRUE(said);
  // Not a UBX log at all: refused with the file named.
  const std::string noise = damaged(ubx, "noise.ubx", [](std::string* b) {
    for (std::size_t i = 0; i < b->size(); ++i) (*b)[i] = static_cast<char>((i * 7919u) % 251u);
  });
  std::string err;
  run(make_dataset("ubx-noise", ubx_gnss(noise), lidar, att), "ubx-noise", false, &err);
  EXPECT_NE(err.find("noise.ubx"), std::string::npos) << err;
  EXPECT_NE(err.find("no UBX frame"), std::string::npos) << err;
  // Empty file.
  const std::string empty = damaged(ubx, "empty.ubx", [](std::string* b) { b->clear(); });
  run(make_dataset("ubx-empty", ubx_gnss(empty), lidar, att), "ubx-empty", false, &err);
  EXPECT_NE(err.find("empty.ubx"), std::string::npos) << err;
}

TEST_F(StreamsE2e, DamagedCapturesAreFlaggedOrRefusedNeverACrash) {
  if (!standard_drive()) GTEST_SKIP() << "damage cases are sized for the 15 s drive";
  const std::string pcap = d("lidar/drive.pcap");
  const std::string gnss = rinex_gnss(d("gnss/obs.rnx")), att = csv_attitude();
  // Cut inside a record at 40 %: the frames before it, and a warning naming the offset.
  const std::string cut = damaged(pcap, "cut.pcap", [](std::string* b) { b->resize(b->size() * 4 / 10 + 17); });
  ports::RunSummary rs = run(make_dataset("pcap-cut", gnss, pcap_lidar(cut), att), "pcap-cut");
  EXPECT_GT(rs.frames_inserted, 40);
  EXPECT_LT(rs.frames_inserted, 80);
  ASSERT_FALSE(rs.input_warnings.empty());
  EXPECT_NE(rs.input_warnings[0].find("broken capture record"), std::string::npos) << rs.input_warnings[0];
  // A bad block flag in one packet (record 1000: 24-byte file header, then
  // 16-byte record headers + 42 bytes of Ethernet/IPv4/UDP + 1206 of payload).
  const std::string flag = damaged(pcap, "flag.pcap", [](std::string* b) {
    const std::size_t rec = 24 + 1000 * (16 + 42 + 1206);
    (*b)[rec + 16 + 42] = 0x00;  // FF EE -> 00 EE
  });
  rs = run(make_dataset("pcap-flag", gnss, pcap_lidar(flag), att), "pcap-flag");
  EXPECT_EQ(rs.frames_inserted, 150);
  ASSERT_EQ(rs.input_warnings.size(), 1u);
  EXPECT_NE(rs.input_warnings[0].find("1 Velodyne data packet(s) dropped"), std::string::npos) << rs.input_warnings[0];
  // 100 records (55 ms of packets) lost from the middle: the revolution they
  // fall in is dropped, not smeared over the gap, and the gap is reported.
  const std::string gap = damaged(pcap, "gap.pcap", [](std::string* b) {
    const std::size_t rec = 16 + 42 + 1206;
    b->erase(24 + 5000 * rec, 100 * rec);
  });
  rs = run(make_dataset("pcap-gap", gnss, pcap_lidar(gap), att), "pcap-gap");
  EXPECT_GE(rs.frames_inserted, 148);
  EXPECT_LE(rs.frames_inserted, 149);
  ASSERT_EQ(rs.input_warnings.size(), 1u);
  EXPECT_NE(rs.input_warnings[0].find("1 time gap(s)"), std::string::npos) << rs.input_warnings[0];
  // The wrong model in dataset.yaml: the packet timing says HDL-32E.
  {
    std::string err;
    run(make_dataset("pcap-model", gnss, "lidar:\n  pcap: " + pcap + "\n  model: VLP-16\n", att), "pcap-model", false,
        &err);
    EXPECT_NE(err.find("packet timing is an HDL-32E's"), std::string::npos) << err;
    EXPECT_NE(err.find("lidar.model"), std::string::npos) << err;
  }
  // Not a capture.
  const std::string noise = damaged(pcap, "noise.pcap", [](std::string* b) { b->assign(5000, '\x42'); });
  std::string err;
  run(make_dataset("pcap-noise", gnss, pcap_lidar(noise), att), "pcap-noise", false, &err);
  EXPECT_NE(err.find("noise.pcap"), std::string::npos) << err;
}

TEST_F(StreamsE2e, DamagedXsensStreamsAreFlaggedOrRefusedNeverACrash) {
  if (!standard_drive()) GTEST_SKIP() << "damage cases are sized for the 15 s drive";
  const std::string mt = d("ahrs/mt.bin");
  const std::string gnss = rinex_gnss(d("gnss/obs.rnx")), lidar = pcd_lidar();
  const std::string flipped = damaged(mt, "flip.bin", [](std::string* b) { (*b)[b->size() / 3] ^= 0x01; });
  ports::RunSummary rs = run(make_dataset("xsens-flip", gnss, lidar, xsens_attitude(flipped)), "xsens-flip");
  ASSERT_EQ(rs.input_warnings.size(), 1u);
  EXPECT_NE(rs.input_warnings[0].find("damaged Xbus frame"), std::string::npos) << rs.input_warnings[0];
  EXPECT_EQ(rs.extrapolation_warnings, 0);  // one 10 ms sample lost is no gap
  // Cut at 50 %: the second half of the drive has no attitude, which the run counts.
  const std::string cut = damaged(mt, "cut.bin", [](std::string* b) { b->resize(b->size() / 2 + 5); });
  rs = run(make_dataset("xsens-cut", gnss, lidar, xsens_attitude(cut)), "xsens-cut");
  EXPECT_GT(rs.extrapolation_warnings, 5);
  // A stream without UtcTime cannot be put on GPST: refused, saying why.
  std::string no_utc;
  for (std::uint32_t k = 0; k < 50; ++k) {
    std::uint8_t payload[64], frame[96];
    hal::MtData2Writer w(payload, sizeof payload);
    w.sample_time_fine(k * 100u);
    const double q[4] = {1, 0, 0, 0};
    w.quaternion(q, hal::XsensPrecision::kFloat32, hal::XsensCoordinates::kEnu);
    const auto n = hal::write_xbus_frame(0xFF, 0x36, payload, w.size(), frame, sizeof frame);
    no_utc.append(reinterpret_cast<const char*>(frame), n.value());
  }
  spit(g_root + "/no_utc.bin", no_utc);
  std::string err;
  run(make_dataset("xsens-no-utc", gnss, lidar, xsens_attitude(g_root + "/no_utc.bin")), "xsens-no-utc", false, &err);
  EXPECT_NE(err.find("UtcTime"), std::string::npos) << err;
  const std::string noise = damaged(mt, "noise.bin", [](std::string* b) { b->assign(3000, '\x11'); });
  run(make_dataset("xsens-noise", gnss, lidar, xsens_attitude(noise)), "xsens-noise", false, &err);
  EXPECT_NE(err.find("no Xbus frame"), std::string::npos) << err;
}

// The real u-blox fixture (pyubx2's RAWX log, 14 epochs, no SFRBX) forms a
// valid gnss.ubx input; the reader's epochs equal RTKLIB convbin's RINEX of
// the same log. `skyray run` itself needs LiDAR, attitude and odometry (and
// this log carries no ephemeris), so only the GNSS input is checked here.
TEST(StreamsRealUbx, FixtureEpochsEqualConvbinsRinex) {
  const std::string dir = test::shared_data("ubx-rawx-fixtures");
  ports::NavData nav;
  ports::ParseError err;
  ports::UbxLogReader ubx;
  ASSERT_TRUE(ubx.open(dir + "/pygpsdata-RXMRAWX.ubx", &nav, &err)) << err.to_string();
  EXPECT_TRUE(nav.eph.empty());
  ASSERT_EQ(ubx.warnings().size(), 1u);
  EXPECT_NE(ubx.warnings()[0].find("no broadcast ephemeris"), std::string::npos);
  ports::RinexObsReader rinex;
  ASSERT_TRUE(rinex.open(dir + "/pygpsdata-RXMRAWX.obs", &err)) << err.to_string();
  auto a = std::make_unique<ObsEpoch>(), b = std::make_unique<ObsEpoch>();
  int epochs = 0, compared = 0;
  while (rinex.next(a.get(), &err)) {
    ASSERT_TRUE(ubx.next(b.get())) << "epoch " << epochs;
    EXPECT_NEAR(diff_s(a->time, b->time), 0.0, 1e-7);  // RINEX keeps 0.1 us of the epoch
    for (int i = 0; i < a->n; ++i) {
      const SatObs& ra = a->sats[i];
      const SatObs* rb = nullptr;
      for (int j = 0; j < b->n; ++j)
        if (b->sats[j].sat == ra.sat) rb = &b->sats[j];
      ASSERT_NE(rb, nullptr) << "satellite missing from the UBX epoch";
      for (const SignalObs& sa : ra.sig) {
        if (sa.pr_m == 0.0) continue;
        for (const SignalObs& sb : rb->sig) {
          if (sb.code.band != sa.code.band || sb.code.attr != sa.code.attr) continue;
          EXPECT_NEAR(sa.pr_m, sb.pr_m, 0.0015);      // RINEX F14.3
          EXPECT_NEAR(sa.dop_hz, sb.dop_hz, 0.0015);
          EXPECT_NEAR(sa.cn0_dbhz, sb.cn0_dbhz, 0.0015);
          ++compared;
        }
      }
    }
    ++epochs;
  }
  EXPECT_FALSE(err.set) << err.to_string();
  EXPECT_EQ(epochs, 14);
  EXPECT_FALSE(ubx.next(b.get()));
  EXPECT_GT(compared, 14 * 15);
  std::printf("real RAWX fixture: %d epochs, %d pseudoranges equal to convbin's RINEX\n", epochs, compared);
}

// Real Velodyne captures through the LiDAR stream reader.
// * TIER IV's VLP-16 (dual return, 603 packets): its sensor clock is not UTC
//   (140 s into its hour vs 1671 s of the capture's), so the frames go on the
//   capture clock; frame 3 holds the 14 881 points `skyray decode` gives, and
//   nebula's stamp of that scan (1673400472.138016708 UTC, the scan's end) is
//   where our next frame starts.
// * The HDL-32E cut (VeloView sample, PPS-synchronised): its own time is UTC
//   (no warning); the first frame starts 1.07 s after the time its $GPRMC
//   names (21:46:16 UTC; the sentence lags the packets), i.e. the right hour
//   and second, with 2012's 16 leap seconds.
TEST(StreamsRealVelodyne, CaptureClocksAndFrames) {
  ports::ParseError err;
  {
    ports::VelodyneCaptureFrameReader r;
    ASSERT_TRUE(r.open(test::shared_data("velodyne-vlp16-decoded-reference/vlp16_from_db3.pcap"), "VLP-16", &err))
        << err.to_string();
    std::vector<double> t;
    std::vector<std::size_t> n;
    double ts;
    std::vector<LidarPoint> pts;
    while (r.next(&ts, &pts)) {
      t.push_back(ts);
      n.push_back(pts.size());
    }
    ASSERT_EQ(t.size(), 5u);  // 4 revolutions + the 40-point start of a fifth
    EXPECT_EQ(n[3], 14881u);
    const double nebula_gpst = utc_to_gpst(GnssTime{1673400472 - 315964800, 0.138016708}).to_seconds();
    EXPECT_NEAR(t[4] - nebula_gpst, 0.0, 0.001);
    EXPECT_NEAR(t[3] - t[2], 0.1, 0.001);
    ASSERT_EQ(r.warnings().size(), 1u);
    EXPECT_NE(r.warnings()[0].find("not synchronised"), std::string::npos);
  }
  {
    ports::VelodyneCaptureFrameReader r;
    ASSERT_TRUE(r.open(test::shared_data("velodyne-pcap-small/hdl32e_lidarutils.pcap"), "HDL-32E", &err))
        << err.to_string();
    double ts;
    std::vector<LidarPoint> pts;
    ASSERT_TRUE(r.next(&ts, &pts));
    const double rmc_gpst = utc_to_gpst(from_calendar(2012, 12, 11, 21, 46, 16.0)).to_seconds();
    EXPECT_NEAR(ts - rmc_gpst, 0.0, 2.0) << std::fixed << ts << " vs " << rmc_gpst;  // measured: +1.07 s
    EXPECT_TRUE(r.warnings().empty());
  }
}

}  // namespace
}  // namespace skyray
