#include "ports/posix/udp_socket.hpp"

#include <arpa/inet.h>
#include <errno.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>

namespace skyray::ports {

bool parse_ipv4_endpoint(const std::string& text, std::uint32_t* addr, std::uint16_t* port) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 >= text.size()) return false;
  in_addr a{};
  if (inet_pton(AF_INET, text.substr(0, colon).c_str(), &a) != 1) return false;
  long p = 0;
  for (std::size_t i = colon + 1; i < text.size(); ++i) {
    if (text[i] < '0' || text[i] > '9') return false;
    p = p * 10 + (text[i] - '0');
    if (p > 65535) return false;
  }
  if (p == 0) return false;
  *addr = ntohl(a.s_addr);
  *port = static_cast<std::uint16_t>(p);
  return true;
}

UdpSocket::UdpSocket(UdpConfig config) : config_(std::move(config)) {
  set_name(config_.destination.empty() ? config_.bind_address + ":" + std::to_string(config_.bind_port)
                                       : config_.destination);
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

bool UdpSocket::open() {
  if (!config_.destination.empty() && !parse_ipv4_endpoint(config_.destination, &dest_addr_, &dest_port_)) {
    set_error("bad UDP destination '" + config_.destination + "' (want a.b.c.d:port)");
    return false;
  }
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    set_error(std::string("socket: ") + std::strerror(errno));
    return false;
  }
  const int on = 1;
  setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on);
  setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &on, sizeof on);
  if (config_.receive_buffer_bytes > 0)
    setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &config_.receive_buffer_bytes, sizeof config_.receive_buffer_bytes);
  if (!config_.bind_address.empty()) {
    sockaddr_in sa{};
    sa.sin_family = AF_INET;
    sa.sin_port = htons(config_.bind_port);
    if (inet_pton(AF_INET, config_.bind_address.c_str(), &sa.sin_addr) != 1) {
      set_error("bad bind address '" + config_.bind_address + "'");
      return false;
    }
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&sa), sizeof sa) != 0) {
      set_error(name() + ": bind: " + std::strerror(errno));
      return false;
    }
    socklen_t len = sizeof sa;
    if (getsockname(fd_, reinterpret_cast<sockaddr*>(&sa), &len) == 0) local_port_ = ntohs(sa.sin_port);
  }
  return true;
}

ReadChunk UdpSocket::do_read(std::uint8_t* buf, std::size_t capacity, int timeout_ms) {
  ReadChunk c;
  if (fd_ < 0) {
    c.status = PortStatus::kError;
    return c;
  }
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, timeout_ms) <= 0 || (p.revents & POLLIN) == 0) return c;
  sockaddr_in from{};
  iovec iov{buf, capacity};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
  msghdr msg{};
  msg.msg_name = &from;
  msg.msg_namelen = sizeof from;
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  const ssize_t n = ::recvmsg(fd_, &msg, 0);
  if (n < 0) {
    if (errno != EAGAIN && errno != EINTR) set_error(std::string("recvmsg: ") + std::strerror(errno));
    return c;
  }
  for (cmsghdr* cm = CMSG_FIRSTHDR(&msg); cm != nullptr; cm = CMSG_NXTHDR(&msg, cm)) {
    if (cm->cmsg_level == SOL_SOCKET && cm->cmsg_type == SCM_TIMESTAMPNS) {
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(cm), sizeof ts);
      c.source_time_ns = static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
    }
  }
  c.status = PortStatus::kOk;
  c.size = static_cast<std::size_t>(n);
  c.truncated = (msg.msg_flags & MSG_TRUNC) != 0;
  c.src_port = ntohs(from.sin_port);
  c.dst_port = local_port_;
  ++datagrams_;
  if (c.truncated) ++truncated_;
  return c;
}

bool UdpSocket::do_write(const std::uint8_t* data, std::size_t size) {
  if (fd_ < 0 || dest_port_ == 0) return false;
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(dest_port_);
  to.sin_addr.s_addr = htonl(dest_addr_);
  const ssize_t n = ::sendto(fd_, data, size, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  if (n != static_cast<ssize_t>(size)) {
    set_error(name() + ": sendto: " + std::strerror(errno));
    return false;
  }
  return true;
}

}  // namespace skyray::ports
