// One small interface for every host byte source/sink the live and replay
// paths use (serial, UDP, plain files, pcap replay). Non-virtual public
// read()/write() check arguments and stamp times; implementations override
// the private do_read()/do_write() (NVI), so every port reports time the same way.
//
// Receive-time bound, as ArduPilot's UARTDriver::receive_time_constraint_us():
// `start_bound_ns` is a time (CLOCK_MONOTONIC) the first byte of the chunk did
// NOT start arriving after. It is the read completion time minus the wire time
// of the chunk (10 bit times per byte for 8N1 serial); the bytes may have
// waited in an OS buffer before that, so it is an upper bound, not an estimate.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

namespace skyray::ports {

enum class PortStatus : std::uint8_t {
  kOk = 0,       ///< `size` bytes delivered
  kTimeout,      ///< nothing arrived within the timeout (also: reconnecting)
  kEnd,          ///< end of a file / replay: no more data will ever come
  kError,        ///< the port is unusable (open failed, fatal OS error)
};

struct ReadChunk {
  PortStatus status = PortStatus::kTimeout;
  std::size_t size = 0;
  std::int64_t start_bound_ns = 0;  ///< CLOCK_MONOTONIC, see the file comment
  /// Source clock of the data, CLOCK_REALTIME ns: the kernel receive stamp
  /// (SO_TIMESTAMPNS) for UDP, the capture stamp for pcap replay; 0 if none.
  std::int64_t source_time_ns = 0;
  std::uint16_t src_port = 0, dst_port = 0;  ///< datagram ports (UDP, pcap), else 0
  bool truncated = false;                    ///< a datagram larger than the buffer was cut
};

/// CLOCK_MONOTONIC now, ns.
std::int64_t monotonic_ns();

class BytePort {
 public:
  BytePort() = default;
  BytePort(const BytePort&) = delete;
  BytePort& operator=(const BytePort&) = delete;
  virtual ~BytePort() = default;

  /// Wait at most timeout_ms (0 = poll) for data; datagram ports return one
  /// datagram per call.
  ReadChunk read(std::uint8_t* buf, std::size_t capacity, int timeout_ms);
  /// Write all bytes (datagram ports: one datagram). False on error.
  bool write(const std::uint8_t* data, std::size_t size);
  bool write(const char* text, std::size_t size) { return write(reinterpret_cast<const std::uint8_t*>(text), size); }

  const std::string& name() const { return name_; }
  /// Last OS error text, empty if none.
  const std::string& error() const { return error_; }
  std::uint64_t bytes_read() const { return bytes_read_; }
  std::uint64_t bytes_written() const { return bytes_written_; }

 protected:
  void set_name(std::string n) { name_ = std::move(n); }
  void set_error(std::string e) { error_ = std::move(e); }
  /// Seconds on the wire per byte (serial), 0 for sources without a wire rate.
  virtual double wire_s_per_byte() const { return 0.0; }

 private:
  virtual ReadChunk do_read(std::uint8_t* buf, std::size_t capacity, int timeout_ms) = 0;
  virtual bool do_write(const std::uint8_t* data, std::size_t size) = 0;

  std::string name_;
  std::string error_;
  std::uint64_t bytes_read_ = 0, bytes_written_ = 0;
};

}  // namespace skyray::ports
