#include "ports/posix/pcap_replay_port.hpp"

#include <errno.h>
#include <fcntl.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>

#include "hal/pcap/udp_extractor.hpp"

namespace skyray::ports {

PcapReplayPort::PcapReplayPort(PcapReplayConfig config)
    : config_(std::move(config)), reader_(std::make_unique<hal::CaptureReaderWithBuffer<65536 + 64>>()),
      chunk_(1 << 16) {
  set_name(config_.path);
}

PcapReplayPort::~PcapReplayPort() {
  if (fd_ >= 0) ::close(fd_);
}

bool PcapReplayPort::open() {
  fd_ = ::open(config_.path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) {
    set_error(config_.path + ": " + std::strerror(errno));
    return false;
  }
  return true;
}

bool PcapReplayPort::next_frame(hal::CapturedFrame* frame) {
  while (true) {
    if (chunk_pos_ == chunk_len_) {
      if (eof_) return false;
      const ssize_t n = ::read(fd_, chunk_.data(), chunk_.size());
      if (n <= 0) {
        eof_ = true;
        return false;
      }
      chunk_pos_ = 0;
      chunk_len_ = static_cast<std::size_t>(n);
    }
    bool ready = false;
    const std::size_t used = reader_->consume(chunk_.data() + chunk_pos_, chunk_len_ - chunk_pos_, *frame, ready);
    chunk_pos_ += used;
    offset_ += used;
    if (ready) return true;
    if (reader_->status() != Status::kOk) return false;
  }
}

ReadChunk PcapReplayPort::do_read(std::uint8_t* buf, std::size_t capacity, int timeout_ms) {
  ReadChunk c;
  if (fd_ < 0) {
    c.status = PortStatus::kError;
    return c;
  }
  while (!pending_) {
    hal::CapturedFrame frame;
    if (!next_frame(&frame)) {
      c.status = reader_->status() == Status::kOk ? PortStatus::kEnd : PortStatus::kError;
      if (c.status == PortStatus::kError) set_error(config_.path + ": malformed capture at byte " + std::to_string(offset_));
      return c;
    }
    hal::UdpDatagram d;
    if (hal::extract_udp_ipv4(frame.link_type, frame.data, frame.captured_length, d) != hal::UdpExtractResult::kOk) {
      ++stats_.non_udp;
      continue;
    }
    if (config_.dst_port != 0 && d.dst_port != config_.dst_port) {
      ++stats_.other_port;
      continue;
    }
    pending_payload_.assign(d.payload, d.payload + d.payload_size);
    pending_chunk_ = ReadChunk{};
    pending_chunk_.status = PortStatus::kOk;
    pending_chunk_.source_time_ns = static_cast<std::int64_t>(frame.timestamp_ns);
    pending_chunk_.src_port = d.src_port;
    pending_chunk_.dst_port = d.dst_port;
    pending_ = true;
  }
  if (config_.pacing == PcapReplayConfig::Pacing::kRealTime) {
    const std::int64_t now = monotonic_ns();
    if (!have_origin_) {
      have_origin_ = true;
      origin_capture_ns_ = pending_chunk_.source_time_ns;
      origin_mono_ns_ = now;
    }
    const std::int64_t release = origin_mono_ns_ + (pending_chunk_.source_time_ns - origin_capture_ns_);
    if (release > now) {
      const std::int64_t wait = std::min<std::int64_t>(release - now, static_cast<std::int64_t>(timeout_ms) * 1000000LL);
      const timespec ts{static_cast<time_t>(wait / 1000000000LL), static_cast<long>(wait % 1000000000LL)};
      nanosleep(&ts, nullptr);
      if (monotonic_ns() < release) return c;  // kTimeout: not due yet, stays pending
    }
  }
  c = pending_chunk_;
  c.size = std::min(capacity, pending_payload_.size());
  c.truncated = c.size < pending_payload_.size();
  std::memcpy(buf, pending_payload_.data(), c.size);
  pending_ = false;
  ++stats_.datagrams;
  return c;
}

}  // namespace skyray::ports
