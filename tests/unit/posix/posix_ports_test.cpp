// ports/posix byte ports against the OS: a pty pair stands in for a serial
// receiver, loopback UDP for the LiDAR/NMEA network, the small real pcap
// captures (velodyne-pcap-small, MIT) for replay; expected packet counts and
// spans are the ones PROVENANCE.md gives for those files.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <pty.h>
#include <sys/socket.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "ports/posix/file_port.hpp"
#include "ports/posix/pcap_replay_port.hpp"
#include "ports/posix/serial_port.hpp"
#include "ports/posix/udp_socket.hpp"
#include "tests/common/test_data.hpp"

namespace {

using namespace skyray::ports;
namespace fs = std::filesystem;

std::int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

// Reads until `want` bytes arrived or ~2 s passed.
std::vector<std::uint8_t> read_all(BytePort& port, std::size_t want) {
  std::vector<std::uint8_t> got;
  std::uint8_t buf[512];
  for (int turn = 0; turn < 200 && got.size() < want; ++turn) {
    const ReadChunk c = port.read(buf, sizeof buf, 10);
    if (c.status == PortStatus::kOk) got.insert(got.end(), buf, buf + c.size);
  }
  return got;
}

TEST(SerialPort, RawModePassesEveryByteValueThroughAPty) {
  int master = -1, slave = -1;
  char name[128];
  ASSERT_EQ(openpty(&master, &slave, name, nullptr, nullptr), 0);
  SerialPort port(SerialConfig{name, 115200, 100});
  ASSERT_TRUE(port.open()) << port.error();
  // All 256 values, including CR/LF (ICRNL), XON/XOFF (IXON), ^C (ISIG), ^D (ICANON EOF):
  // a cooked terminal would translate or swallow some of them.
  std::vector<std::uint8_t> sent(256);
  for (int i = 0; i < 256; ++i) sent[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(i);
  ASSERT_EQ(::write(master, sent.data(), sent.size()), 256);
  EXPECT_EQ(read_all(port, sent.size()), sent);
  // Writes go out unchanged too (no OPOST NL -> CR NL).
  const std::uint8_t nl[2] = {'\n', 0xB5};
  ASSERT_TRUE(port.write(nl, 2));
  std::uint8_t back[4] = {};
  usleep(20000);
  EXPECT_EQ(::read(master, back, sizeof back), 2);
  EXPECT_EQ(back[0], '\n');
  EXPECT_EQ(back[1], 0xB5);
  ::close(master);
  ::close(slave);
}

TEST(SerialPort, ReceiveTimeBoundPrecedesReadCompletionByTheWireTime) {
  int master = -1, slave = -1;
  char name[128];
  ASSERT_EQ(openpty(&master, &slave, name, nullptr, nullptr), 0);
  SerialPort port(SerialConfig{name, 9600, 100});
  ASSERT_TRUE(port.open());
  std::vector<std::uint8_t> data(96, 0x55);
  ASSERT_EQ(::write(master, data.data(), data.size()), 96);
  usleep(20000);
  std::uint8_t buf[256];
  const ReadChunk c = port.read(buf, sizeof buf, 100);
  const std::int64_t after = monotonic_ns();
  ASSERT_EQ(c.status, PortStatus::kOk);
  ASSERT_EQ(c.size, 96u);
  // 96 bytes x 10 bits at 9600 baud = 100 ms on the wire: the first byte began
  // at least that long before the read returned.
  EXPECT_LE(c.start_bound_ns, after - 100000000LL);
  EXPECT_GE(c.start_bound_ns, after - 100000000LL - 500000000LL);  // loose: scheduling delay on a loaded machine
  ::close(master);
  ::close(slave);
}

TEST(SerialPort, HangUpIsDetectedAndReopenIsRetried) {
  int master = -1, slave = -1;
  char name[128];
  ASSERT_EQ(openpty(&master, &slave, name, nullptr, nullptr), 0);
  SerialPort port(SerialConfig{name, 115200, 50});
  ASSERT_TRUE(port.open());
  ::close(slave);
  ::close(master);  // the "cable" is gone: the slave reads EIO / POLLHUP
  std::uint8_t buf[16];
  for (int i = 0; i < 5; ++i) {
    const ReadChunk c = port.read(buf, sizeof buf, 10);
    EXPECT_EQ(c.status, PortStatus::kTimeout);  // never an error or a crash: keep trying
  }
  EXPECT_EQ(port.hangups(), 1u);
  EXPECT_FALSE(port.is_open());
  EXPECT_FALSE(port.error().empty());
}

TEST(SerialPort, ReconnectsWhenTheDeviceComesBack) {
  // The device path is a symlink, as udev's /dev/serial/by-id names are: the
  // first pty goes away, the link is pointed at a second one, and the port
  // must find it by reopening the same path.
  const fs::path link = fs::temp_directory_path() / ("skyray_tty_" + std::to_string(::getpid()));
  int m1 = -1, s1 = -1, m2 = -1, s2 = -1;
  char n1[128], n2[128];
  ASSERT_EQ(openpty(&m1, &s1, n1, nullptr, nullptr), 0);
  fs::remove(link);
  fs::create_symlink(n1, link);
  SerialPort port(SerialConfig{link.string(), 115200, 20});
  ASSERT_TRUE(port.open());
  ASSERT_EQ(::write(m1, "A", 1), 1);
  EXPECT_EQ(read_all(port, 1), std::vector<std::uint8_t>{'A'});
  ::close(s1);
  ::close(m1);
  std::uint8_t buf[16];
  for (int i = 0; i < 3; ++i) port.read(buf, sizeof buf, 10);  // sees the hang-up
  EXPECT_EQ(port.hangups(), 1u);
  ASSERT_EQ(openpty(&m2, &s2, n2, nullptr, nullptr), 0);
  termios tio{};
  tcgetattr(s2, &tio);
  cfmakeraw(&tio);
  tcsetattr(s2, TCSANOW, &tio);
  fs::remove(link);
  fs::create_symlink(n2, link);
  ASSERT_EQ(::write(m2, "BC", 2), 2);
  EXPECT_EQ(read_all(port, 2), (std::vector<std::uint8_t>{'B', 'C'}));
  EXPECT_EQ(port.reconnects(), 1u);
  EXPECT_TRUE(port.is_open());
  ::close(m2);
  ::close(s2);
  fs::remove(link);
}

TEST(SerialPort, UnsupportedBaudAndMissingDeviceFailToOpen) {
  SerialPort a(SerialConfig{"/dev/null", 12345, 100});
  EXPECT_FALSE(a.open());
  SerialPort b(SerialConfig{"/nonexistent/tty", 115200, 100});
  EXPECT_FALSE(b.open());
  SerialPort c(SerialConfig{"/dev/null", 115200, 100});
  EXPECT_FALSE(c.open());  // not a terminal
}

TEST(UdpSocket, LoopbackDatagramsKeepBoundariesAndCarryKernelTimes) {
  UdpSocket rx(UdpConfig{"127.0.0.1", 0, "", 1 << 16});
  ASSERT_TRUE(rx.open()) << rx.error();
  ASSERT_NE(rx.local_port(), 0);
  UdpSocket tx(UdpConfig{"", 0, "127.0.0.1:" + std::to_string(rx.local_port()), 0});
  ASSERT_TRUE(tx.open()) << tx.error();
  const std::int64_t before = realtime_ns();
  std::vector<std::uint8_t> a(1206, 0xAA), b(512, 0xBB);
  ASSERT_TRUE(tx.write(a.data(), a.size()));
  ASSERT_TRUE(tx.write(b.data(), b.size()));
  std::uint8_t buf[2048];
  const ReadChunk c1 = rx.read(buf, sizeof buf, 500);
  ASSERT_EQ(c1.status, PortStatus::kOk);
  EXPECT_EQ(c1.size, 1206u);
  EXPECT_EQ(buf[0], 0xAA);
  const ReadChunk c2 = rx.read(buf, sizeof buf, 500);
  const std::int64_t after = realtime_ns();
  ASSERT_EQ(c2.status, PortStatus::kOk);
  EXPECT_EQ(c2.size, 512u);
  EXPECT_EQ(c2.dst_port, rx.local_port());
  // Kernel receive stamps inside the send..read window. Not their order: the
  // first datagram after SO_TIMESTAMPNS is enabled can be stamped at recvmsg
  // time instead of at arrival (Linux enables rx stamping through a deferred
  // static key, and an unstamped skb is stamped when read), so it may carry a
  // later time than the second one (seen once in CI under ASan: 36.5 us).
  for (const ReadChunk* c : {&c1, &c2}) {
    EXPECT_GE(c->source_time_ns, before);
    EXPECT_LE(c->source_time_ns, after);
  }
  // A datagram larger than the buffer is cut and flagged, not merged with the next.
  ASSERT_TRUE(tx.write(a.data(), a.size()));
  const ReadChunk c3 = rx.read(buf, 100, 500);
  EXPECT_EQ(c3.size, 100u);
  EXPECT_TRUE(c3.truncated);
  EXPECT_EQ(rx.read(buf, sizeof buf, 0).status, PortStatus::kTimeout);
}

TEST(UdpSocket, EndpointParser) {
  std::uint32_t a = 0;
  std::uint16_t p = 0;
  EXPECT_TRUE(parse_ipv4_endpoint("192.168.1.201:2368", &a, &p));
  EXPECT_EQ(a, 0xC0A801C9u);
  EXPECT_EQ(p, 2368);
  EXPECT_FALSE(parse_ipv4_endpoint("127.0.0.1", &a, &p));
  EXPECT_FALSE(parse_ipv4_endpoint("127.0.0.1:70000", &a, &p));
  EXPECT_FALSE(parse_ipv4_endpoint("localhost:80", &a, &p));
  EXPECT_FALSE(parse_ipv4_endpoint("127.0.0.1:0", &a, &p));
}

TEST(FilePort, ReadsEveryByteThenEnds) {
  const fs::path p = fs::temp_directory_path() / ("skyray_fileport_" + std::to_string(::getpid()));
  {
    FilePort w(p.string(), FilePort::Mode::kWrite);
    ASSERT_TRUE(w.open());
    std::vector<std::uint8_t> d(10000);
    for (std::size_t i = 0; i < d.size(); ++i) d[i] = static_cast<std::uint8_t>(i * 7);
    ASSERT_TRUE(w.write(d.data(), d.size()));
  }
  FilePort r(p.string(), FilePort::Mode::kRead);
  ASSERT_TRUE(r.open());
  std::vector<std::uint8_t> got;
  std::uint8_t buf[333];
  ReadChunk c;
  int turns = 0;
  while ((c = r.read(buf, sizeof buf, 0)).status == PortStatus::kOk && ++turns < 1000) got.insert(got.end(), buf, buf + c.size);
  EXPECT_EQ(c.status, PortStatus::kEnd);
  ASSERT_EQ(got.size(), 10000u);
  for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], static_cast<std::uint8_t>(i * 7)) << i;
  fs::remove(p);
  FilePort missing("/nonexistent/x.ubx", FilePort::Mode::kRead);
  EXPECT_FALSE(missing.open());
}

}  // namespace
