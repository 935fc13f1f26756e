// `skyray live` end to end. The input is a UBX stream made from the bundled
// GEONET RINEX (station 0759, see ubx_stream_from_rinex.hpp). The same bytes
// go in three ways: a file (replay), a pseudo-terminal pair (the serial path:
// openpty, raw termios) and loopback UDP; the NMEA of the serial and UDP runs
// must equal the file replay's sentence for sentence, and the replay's
// positions must lie at the station's surveyed position (RINEX header
// APPROX POSITION, cm-accurate for GEONET) within single-point accuracy.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <pty.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <netinet/in.h>
#include <arpa/inet.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/geo/wgs84.hpp"
#include "ports/posix/udp_socket.hpp"
#include "tests/common/test_data.hpp"
#include "tests/unit/posix/ubx_stream_from_rinex.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using skyray::test::UbxStream;

const UbxStream& stream() {
  static const UbxStream s = skyray::test::ubx_stream_from_rinex(
      skyray::test::bundled_data("rtklib-test-rinex/07590920.05o"), skyray::test::bundled_data("rtklib-test-rinex/07590920.05n"));
  return s;
}

fs::path work_dir() {
  const fs::path d = fs::temp_directory_path() / ("skyray_live_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

void write_text(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string l;
  while (std::getline(in, l)) out.push_back(l);
  return out;
}

int count_gga(const fs::path& p) {
  int n = 0;
  for (const auto& l : lines_of(read_text(p)))
    if (l.rfind("$GNGGA", 0) == 0) ++n;
  return n;
}

struct Child {
  pid_t pid = -1;
  fs::path err;
};

Child spawn_live(const fs::path& config, const std::vector<std::string>& extra = {}) {
  Child c;
  c.err = config;
  c.err += ".stderr";
  std::vector<std::string> args = {SKYRAY_CLI_PATH, "live", "--config", config.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, c.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  EXPECT_EQ(posix_spawn(&c.pid, SKYRAY_CLI_PATH, &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  return c;
}

/// Exit status, or -1 after timeout (the child is then killed).
int wait_exit(const Child& c, double timeout_s) {
  for (int i = 0; i < static_cast<int>(timeout_s * 100); ++i) {
    int st = 0;
    const pid_t r = waitpid(c.pid, &st, WNOHANG);
    if (r == c.pid) return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    usleep(10000);
  }
  kill(c.pid, SIGKILL);
  waitpid(c.pid, nullptr, 0);
  return -1;
}

/// Runs the file replay once; its NMEA is the reference of the other inputs.
const std::string& replay_nmea() {
  static std::string nmea;
  if (!nmea.empty()) return nmea;
  const fs::path d = work_dir();
  const fs::path ubx = d / "geonet.ubx";
  std::ofstream(ubx, std::ios::binary).write(reinterpret_cast<const char*>(stream().bytes.data()),
                                             static_cast<std::streamsize>(stream().bytes.size()));
  write_text(d / "file.yaml", "gnss:\n  port: file\n  path: " + ubx.string() + "\nnmea:\n  port: file\n  path: " +
                                  (d / "file.nmea").string() + "\nspp:\n  systems: G\n");
  const Child c = spawn_live(d / "file.yaml");
  EXPECT_EQ(wait_exit(c, 30.0), 0) << read_text(c.err);
  nmea = read_text(d / "file.nmea");
  return nmea;
}

/// Waits until `path` holds `want` GGA sentences (or 20 s), then SIGTERMs the child.
int stop_when_done(const Child& c, const fs::path& path, int want) {
  for (int i = 0; i < 2000 && count_gga(path) < want; ++i) usleep(10000);
  kill(c.pid, SIGTERM);
  return wait_exit(c, 10.0);
}

double dm_to_deg(const std::string& v, int deg_digits) {
  return std::stod(v.substr(0, static_cast<std::size_t>(deg_digits))) + std::stod(v.substr(static_cast<std::size_t>(deg_digits))) / 60.0;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> f;
  std::string cur;
  for (char ch : s) {
    if (ch == ',' || ch == '*') {
      f.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  f.push_back(cur);
  return f;
}

TEST(LiveReplay, FilePositionsLieAtTheSurveyedStation) {
  ASSERT_TRUE(stream().error.empty()) << stream().error;
  ASSERT_EQ(stream().epochs, 120);  // 1 h at 30 s (PROVENANCE.md)
  const auto lines = lines_of(replay_nmea());
  const skyray::Geodetic truth = skyray::ecef_to_geodetic(
      Eigen::Vector3d(stream().approx_pos_ecef_m[0], stream().approx_pos_ecef_m[1], stream().approx_pos_ecef_m[2]));
  int gga = 0, rmc = 0;
  for (const auto& l : lines) {
    ASSERT_GE(l.size(), 10u);
    // Checksum: XOR of everything between '$' and '*' (NMEA 0183), computed here independently.
    const std::size_t star = l.find('*');
    ASSERT_NE(star, std::string::npos) << l;
    unsigned x = 0;
    for (std::size_t i = 1; i < star; ++i) x ^= static_cast<unsigned char>(l[i]);
    EXPECT_EQ(std::stoul(l.substr(star + 1, 2), nullptr, 16), x) << l;
    const auto f = split(l);
    if (f[0] == "$GNRMC") {
      ++rmc;
      EXPECT_EQ(f[2], "A");
      EXPECT_EQ(f[9], "020405");  // 2005-04-02 (RINEX TIME OF FIRST OBS)
      continue;
    }
    ASSERT_EQ(f[0], "$GNGGA") << l;
    ++gga;
    const double lat = dm_to_deg(f[2], 2) * (f[3] == "S" ? -1 : 1);
    const double lon = dm_to_deg(f[4], 3) * (f[5] == "W" ? -1 : 1);
    const double h = std::stod(f[9]) + std::stod(f[11]);
    const Eigen::Vector3d ecef = skyray::geodetic_to_ecef(skyray::Geodetic{lat * skyray::kDegToRad, lon * skyray::kDegToRad, h});
    const Eigen::Vector3d enu = skyray::ecef_to_enu(ecef, truth);
    EXPECT_LT(std::hypot(enu.x(), enu.y()), 10.0) << l;  // GPS L1 SPP, open sky
    EXPECT_LT(std::abs(enu.z()), 25.0) << l;
    EXPECT_EQ(f[6], "1");
  }
  EXPECT_EQ(gga, rmc);
  // RTKLIB solves 115 of the 120 epochs (PROVENANCE.md); the first epoch has no
  // ephemeris yet in a live stream (SFRBX follows the RAWX), so one fewer at most.
  EXPECT_GE(gga, 110);
  EXPECT_LE(gga, 120);
}

TEST(LiveSerial, PtyInputGivesTheReplayNmea) {
  const std::string& want = replay_nmea();
  ASSERT_FALSE(want.empty());
  int master = -1, slave = -1;
  char name[128];
  ASSERT_EQ(openpty(&master, &slave, name, nullptr, nullptr), 0);
  // Raw before anything is written, so no byte is echoed or translated while
  // skyray opens the device (it sets raw mode itself too).
  termios tio{};
  tcgetattr(slave, &tio);
  cfmakeraw(&tio);
  tcsetattr(slave, TCSANOW, &tio);
  const fs::path d = work_dir();
  write_text(d / "pty.yaml", std::string("gnss:\n  port: serial\n  device: ") + name +
                                 "\n  baud: 115200\nnmea:\n  port: file\n  path: " + (d / "pty.nmea").string() +
                                 "\nspp:\n  systems: G\n");
  const Child c = spawn_live(d / "pty.yaml");
  usleep(200000);
  const auto& bytes = stream().bytes;
  for (std::size_t p = 0; p < bytes.size(); p += 256) {
    const std::size_t n = std::min<std::size_t>(256, bytes.size() - p);
    ASSERT_EQ(::write(master, bytes.data() + p, n), static_cast<ssize_t>(n));
    usleep(500);
  }
  const int want_gga = static_cast<int>(std::count(want.begin(), want.end(), '\n') / 2);
  EXPECT_EQ(stop_when_done(c, d / "pty.nmea", want_gga), 0) << read_text(c.err);
  EXPECT_EQ(read_text(d / "pty.nmea"), want);
  EXPECT_NE(read_text(c.err).find("[signal]"), std::string::npos) << read_text(c.err);
  ::close(master);
  ::close(slave);
}

TEST(LiveSerial, NmeaOutToASerialPortGivesTheReplayNmea) {
  const std::string& want = replay_nmea();
  ASSERT_FALSE(want.empty());
  int in_m = -1, in_s = -1, out_m = -1, out_s = -1;
  char in_name[128], out_name[128];
  ASSERT_EQ(openpty(&in_m, &in_s, in_name, nullptr, nullptr), 0);
  ASSERT_EQ(openpty(&out_m, &out_s, out_name, nullptr, nullptr), 0);
  for (int fd : {in_s, out_s}) {
    termios tio{};
    tcgetattr(fd, &tio);
    cfmakeraw(&tio);
    tcsetattr(fd, TCSANOW, &tio);
  }
  fcntl(out_m, F_SETFL, fcntl(out_m, F_GETFL) | O_NONBLOCK);
  const fs::path d = work_dir();
  write_text(d / "ser.yaml", std::string("gnss:\n  port: serial\n  device: ") + in_name + "\nnmea:\n  port: serial\n  device: " +
                                 out_name + "\n  baud: 38400\nspp:\n  systems: G\n");
  const Child c = spawn_live(d / "ser.yaml");
  usleep(200000);
  std::string got;
  char buf[4096];
  const auto drain = [&] {
    ssize_t n;
    while ((n = ::read(out_m, buf, sizeof buf)) > 0) got.append(buf, static_cast<std::size_t>(n));
  };
  const auto& bytes = stream().bytes;
  for (std::size_t p = 0; p < bytes.size(); p += 256) {
    const std::size_t n = std::min<std::size_t>(256, bytes.size() - p);
    ASSERT_EQ(::write(in_m, bytes.data() + p, n), static_cast<ssize_t>(n));
    usleep(500);
    drain();
  }
  for (int i = 0; i < 2000 && got.size() < want.size(); ++i) {
    usleep(10000);
    drain();
  }
  kill(c.pid, SIGTERM);
  EXPECT_EQ(wait_exit(c, 10.0), 0) << read_text(c.err);
  EXPECT_EQ(got, want);  // raw output: no LF -> CR LF translation by the tty layer
  for (int fd : {in_m, in_s, out_m, out_s}) ::close(fd);
}

bool port_in_use(std::uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(port);
  sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const bool in_use = ::bind(fd, reinterpret_cast<sockaddr*>(&sa), sizeof sa) != 0 && errno == EADDRINUSE;
  ::close(fd);
  return in_use;
}

TEST(LiveUdp, LoopbackInputAndNmeaOutputGiveTheReplayNmea) {
  const std::string& want = replay_nmea();
  ASSERT_FALSE(want.empty());
  // NMEA comes back over UDP to this socket, one sentence per datagram.
  skyray::ports::UdpSocket nmea_rx(skyray::ports::UdpConfig{"127.0.0.1", 0, "", 1 << 20});
  ASSERT_TRUE(nmea_rx.open());
  // A free port for skyray to bind: take one from the kernel and release it.
  std::uint16_t in_port = 0;
  {
    skyray::ports::UdpSocket probe(skyray::ports::UdpConfig{"127.0.0.1", 0, "", 0});
    ASSERT_TRUE(probe.open());
    in_port = probe.local_port();
  }
  const fs::path d = work_dir();
  write_text(d / "udp.yaml", "gnss:\n  port: udp\n  bind: 127.0.0.1:" + std::to_string(in_port) +
                                 "\nnmea:\n  port: udp\n  destination: 127.0.0.1:" + std::to_string(nmea_rx.local_port()) +
                                 "\nspp:\n  systems: G\n");
  const Child c = spawn_live(d / "udp.yaml");
  for (int i = 0; i < 500 && !port_in_use(in_port); ++i) usleep(10000);
  ASSERT_TRUE(port_in_use(in_port)) << read_text(c.err);
  skyray::ports::UdpSocket tx(skyray::ports::UdpConfig{"", 0, "127.0.0.1:" + std::to_string(in_port), 0});
  ASSERT_TRUE(tx.open());
  const auto& bytes = stream().bytes;
  std::string got;
  std::uint8_t buf[256];
  const long want_lines = std::count(want.begin(), want.end(), '\n');
  long got_lines = 0;
  for (std::size_t p = 0; p < bytes.size(); p += 1000) {
    ASSERT_TRUE(tx.write(bytes.data() + p, std::min<std::size_t>(1000, bytes.size() - p)));
    usleep(1000);  // loopback does not drop, but do not race the receiver's buffer
    skyray::ports::ReadChunk r;
    while ((r = nmea_rx.read(buf, sizeof buf, 0)).status == skyray::ports::PortStatus::kOk) {
      got.append(reinterpret_cast<const char*>(buf), r.size);
      ++got_lines;
    }
  }
  for (int i = 0; i < 2000 && got_lines < want_lines; ++i) {
    const skyray::ports::ReadChunk r = nmea_rx.read(buf, sizeof buf, 10);
    if (r.status == skyray::ports::PortStatus::kOk) {
      got.append(reinterpret_cast<const char*>(buf), r.size);
      ++got_lines;
    }
  }
  kill(c.pid, SIGTERM);
  EXPECT_EQ(wait_exit(c, 10.0), 0) << read_text(c.err);
  EXPECT_EQ(got, want);
}

TEST(LiveCli, DurationEndsASilentSerialSession) {
  int master = -1, slave = -1;
  char name[128];
  ASSERT_EQ(openpty(&master, &slave, name, nullptr, nullptr), 0);
  const fs::path d = work_dir();
  write_text(d / "dur.yaml", std::string("gnss:\n  port: serial\n  device: ") + name + "\nnmea:\n  port: file\n  path: " +
                                 (d / "dur.nmea").string() + "\n");
  const Child c = spawn_live(d / "dur.yaml", {"--duration-s", "0.3"});
  EXPECT_EQ(wait_exit(c, 5.0), 0) << read_text(c.err);
  EXPECT_EQ(count_gga(d / "dur.nmea"), 0);
  ::close(master);
  ::close(slave);
}

TEST(LiveCli, BadConfigExitsTwoNamingFileAndLine) {
  const fs::path d = work_dir();
  struct Case {
    const char* name;
    const char* yaml;
    const char* needle;
  } cases[] = {
      {"nognss.yaml", "nmea:\n  port: file\n  path: /tmp/x.nmea\n", "gnss"},
      {"badbaud.yaml", "gnss:\n  port: serial\n  device: /dev/null\n  baud: 12345\nnmea:\n  port: file\n  path: /tmp/x\n", "line 4"},
      {"badudp.yaml", "gnss:\n  port: udp\n  bind: 127.0.0.1\nnmea:\n  port: file\n  path: /tmp/x\n", "gnss.bind"},
      {"badkind.yaml", "gnss:\n  port: carrier-pigeon\nnmea:\n  port: file\n  path: /tmp/x\n", "gnss.port"},
      {"badsys.yaml", "gnss:\n  port: file\n  path: /tmp/x\nnmea:\n  port: file\n  path: /tmp/y\nspp:\n  systems: G,Q\n", "line 8"},
      {"syntax.yaml", "gnss: [\n", "line"},
  };
  for (const Case& k : cases) {
    write_text(d / k.name, k.yaml);
    const Child c = spawn_live(d / k.name);
    EXPECT_EQ(wait_exit(c, 5.0), 2) << k.name;
    const std::string err = read_text(c.err);
    EXPECT_NE(err.find(k.name), std::string::npos) << err;
    EXPECT_NE(err.find(k.needle), std::string::npos) << k.name << ": " << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  }
  const Child missing = spawn_live(d / "does-not-exist.yaml");
  EXPECT_EQ(wait_exit(missing, 5.0), 2);
}

}  // namespace
