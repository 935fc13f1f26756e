// Non-blocking IPv4 UDP socket: bound for receiving (Velodyne 2368 data /
// 8308 position, or any port) and/or aimed at one destination for sending
// (NMEA out). recvmsg() with SO_TIMESTAMPNS gives the kernel receive time of
// each datagram, which is closer to the wire than the user-space read time.
#pragma once
#include <cstdint>
#include <string>

#include "ports/posix/byte_port.hpp"

namespace skyray::ports {

/// "a.b.c.d:port" -> host-order address and port. False if malformed.
bool parse_ipv4_endpoint(const std::string& text, std::uint32_t* addr, std::uint16_t* port);

struct UdpConfig {
  std::string bind_address = "0.0.0.0";  ///< receive side; empty = do not bind
  std::uint16_t bind_port = 0;           ///< 0 with a bind address: any free port
  std::string destination;               ///< "a.b.c.d:port" for write(); empty = receive only
  int receive_buffer_bytes = 1 << 20;    ///< SO_RCVBUF: a LiDAR sends ~0.75 MB/s
};

class UdpSocket final : public BytePort {
 public:
  explicit UdpSocket(UdpConfig config);
  ~UdpSocket() override;
  bool open();
  /// Port actually bound (useful with bind_port = 0).
  std::uint16_t local_port() const { return local_port_; }
  std::uint32_t datagrams() const { return datagrams_; }
  std::uint32_t truncated() const { return truncated_; }

 private:
  ReadChunk do_read(std::uint8_t* buf, std::size_t capacity, int timeout_ms) override;
  bool do_write(const std::uint8_t* data, std::size_t size) override;

  UdpConfig config_;
  int fd_ = -1;
  std::uint16_t local_port_ = 0;
  std::uint32_t dest_addr_ = 0;
  std::uint16_t dest_port_ = 0;
  std::uint32_t datagrams_ = 0, truncated_ = 0;
};

}  // namespace skyray::ports
