// POSIX serial port (termios): raw 8N1, no flow control, non-blocking, with
// reconnect. A USB receiver that is unplugged, or a pty whose master closes,
// reports POLLHUP / EIO / a 0-byte read; the port then closes the descriptor
// and reopens the device every reopen_interval_ms (reads return kTimeout
// meanwhile), because a car ECU must keep running through a connector glitch.
#pragma once
#include <cstdint>
#include <string>

#include "ports/posix/byte_port.hpp"

namespace skyray::ports {

struct SerialConfig {
  std::string device;          ///< /dev/ttyACM0, /dev/pts/3, ...
  int baud = 115200;
  int reopen_interval_ms = 500;
};

/// termios speed constant for a baud rate, or 0 if the rate is not supported.
unsigned serial_speed_constant(int baud);

class SerialPort final : public BytePort {
 public:
  explicit SerialPort(SerialConfig config);
  ~SerialPort() override;
  /// First open; false (error() says why) if the device cannot be opened now.
  /// A port that fails later is reopened by read().
  bool open();
  bool is_open() const { return fd_ >= 0; }
  std::uint32_t reconnects() const { return reconnects_; }
  std::uint32_t hangups() const { return hangups_; }

 private:
  ReadChunk do_read(std::uint8_t* buf, std::size_t capacity, int timeout_ms) override;
  bool do_write(const std::uint8_t* data, std::size_t size) override;
  double wire_s_per_byte() const override { return 10.0 / static_cast<double>(config_.baud); }  // start+8+stop
  bool open_device();
  void hang_up();

  SerialConfig config_;
  int fd_ = -1;
  std::int64_t next_reopen_ns_ = 0;
  std::uint32_t reconnects_ = 0, hangups_ = 0;
};

}  // namespace skyray::ports
