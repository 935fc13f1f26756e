#include "ports/posix/byte_port.hpp"

#include <time.h>

#include <cmath>

namespace skyray::ports {

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

ReadChunk BytePort::read(std::uint8_t* buf, std::size_t capacity, int timeout_ms) {
  if (buf == nullptr || capacity == 0) {
    ReadChunk bad;
    bad.status = PortStatus::kError;
    return bad;
  }
  if (timeout_ms < 0) timeout_ms = 0;
  ReadChunk c = do_read(buf, capacity, timeout_ms);
  if (c.status != PortStatus::kOk) c.size = 0;
  if (c.size > capacity) c.size = capacity;  // never trust an implementation past the buffer
  const std::int64_t now = monotonic_ns();
  const double wire_ns = wire_s_per_byte() * 1e9 * static_cast<double>(c.size);
  c.start_bound_ns = now - static_cast<std::int64_t>(std::llround(wire_ns));
  bytes_read_ += c.size;
  return c;
}

bool BytePort::write(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return true;
  if (data == nullptr) return false;
  const bool ok = do_write(data, size);
  if (ok) bytes_written_ += size;
  return ok;
}

}  // namespace skyray::ports
