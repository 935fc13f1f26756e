#include "ports/posix/file_port.hpp"

#include <errno.h>
#include <fcntl.h>
#include <unistd.h>

#include <cstring>

namespace skyray::ports {

FilePort::FilePort(std::string path, Mode mode) : path_(std::move(path)), mode_(mode) { set_name(path_); }

FilePort::~FilePort() {
  if (fd_ >= 0) ::close(fd_);
}

bool FilePort::open() {
  fd_ = mode_ == Mode::kRead ? ::open(path_.c_str(), O_RDONLY | O_CLOEXEC)
                             : ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    set_error(path_ + ": " + std::strerror(errno));
    return false;
  }
  return true;
}

ReadChunk FilePort::do_read(std::uint8_t* buf, std::size_t capacity, int /*timeout_ms*/) {
  ReadChunk c;
  if (fd_ < 0 || mode_ != Mode::kRead) {
    c.status = PortStatus::kError;
    return c;
  }
  ssize_t n;
  do {
    n = ::read(fd_, buf, capacity);
  } while (n < 0 && errno == EINTR);
  if (n < 0) {
    set_error(path_ + ": " + std::strerror(errno));
    c.status = PortStatus::kError;
  } else if (n == 0) {
    c.status = PortStatus::kEnd;
  } else {
    c.status = PortStatus::kOk;
    c.size = static_cast<std::size_t>(n);
  }
  return c;
}

bool FilePort::do_write(const std::uint8_t* data, std::size_t size) {
  if (fd_ < 0 || mode_ != Mode::kWrite) return false;
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd_, data + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      set_error(path_ + ": " + std::strerror(errno));
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace skyray::ports
