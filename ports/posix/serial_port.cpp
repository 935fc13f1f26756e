#include "ports/posix/serial_port.hpp"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cstring>

namespace skyray::ports {

unsigned serial_speed_constant(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 921600: return B921600;
    default: return 0;
  }
}

SerialPort::SerialPort(SerialConfig config) : config_(std::move(config)) { set_name(config_.device); }

SerialPort::~SerialPort() {
  if (fd_ >= 0) ::close(fd_);
}

bool SerialPort::open() {
  if (serial_speed_constant(config_.baud) == 0) {
    set_error("unsupported baud rate " + std::to_string(config_.baud));
    return false;
  }
  return open_device();
}

bool SerialPort::open_device() {
  // O_NOCTTY: a GNSS receiver must never become our controlling terminal.
  const int fd = ::open(config_.device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    set_error(config_.device + ": " + std::strerror(errno));
    return false;
  }
  termios tio{};
  if (tcgetattr(fd, &tio) != 0) {
    set_error(config_.device + ": not a terminal: " + std::strerror(errno));
    ::close(fd);
    return false;
  }
  cfmakeraw(&tio);  // no echo, no CR/LF translation, no signals: binary UBX must pass untouched
  tio.c_cflag &= ~static_cast<tcflag_t>(PARENB | CSTOPB | CSIZE | CRTSCTS);
  tio.c_cflag |= CS8 | CLOCAL | CREAD;
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  const speed_t speed = static_cast<speed_t>(serial_speed_constant(config_.baud));
  cfsetispeed(&tio, speed);
  cfsetospeed(&tio, speed);
  if (tcsetattr(fd, TCSANOW, &tio) != 0) {
    set_error(config_.device + ": tcsetattr: " + std::strerror(errno));
    ::close(fd);
    return false;
  }
  fd_ = fd;
  set_error("");
  return true;
}

void SerialPort::hang_up() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ++hangups_;
  next_reopen_ns_ = monotonic_ns() + static_cast<std::int64_t>(config_.reopen_interval_ms) * 1000000LL;
}

ReadChunk SerialPort::do_read(std::uint8_t* buf, std::size_t capacity, int timeout_ms) {
  ReadChunk c;
  if (fd_ < 0) {
    const std::int64_t now = monotonic_ns();
    if (now < next_reopen_ns_ || !open_device()) {
      if (now >= next_reopen_ns_)
        next_reopen_ns_ = now + static_cast<std::int64_t>(config_.reopen_interval_ms) * 1000000LL;
      // Sleep out the timeout so a caller's loop does not spin while unplugged.
      if (timeout_ms > 0) ::usleep(static_cast<useconds_t>(timeout_ms) * 1000u);
      return c;  // kTimeout
    }
    ++reconnects_;
  }
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r < 0) {
    if (errno != EINTR) set_error(std::string("poll: ") + std::strerror(errno));
    return c;
  }
  if (r == 0) return c;
  if ((p.revents & POLLIN) != 0) {
    const ssize_t n = ::read(fd_, buf, capacity);
    if (n > 0) {
      c.status = PortStatus::kOk;
      c.size = static_cast<std::size_t>(n);
      return c;
    }
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) return c;
    set_error(config_.device + (n == 0 ? ": hang-up" : std::string(": ") + std::strerror(errno)));
    hang_up();
    return c;
  }
  if ((p.revents & (POLLHUP | POLLERR | POLLNVAL)) != 0) {
    set_error(config_.device + ": hang-up");
    hang_up();
  }
  return c;
}

bool SerialPort::do_write(const std::uint8_t* data, std::size_t size) {
  if (fd_ < 0 && (monotonic_ns() < next_reopen_ns_ || !open_device())) return false;
  std::size_t done = 0;
  int stalls = 0;
  while (done < size) {
    const ssize_t n = ::write(fd_, data + done, size - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EINTR) && stalls < 100) {
      // Output buffer full: wait for room, bounded (100 x 10 ms), never forever.
      pollfd p{fd_, POLLOUT, 0};
      ::poll(&p, 1, 10);
      ++stalls;
      continue;
    }
    set_error(config_.device + ": write: " + std::strerror(errno));
    if (n < 0 && errno != EAGAIN) hang_up();
    return false;
  }
  return true;
}

}  // namespace skyray::ports
