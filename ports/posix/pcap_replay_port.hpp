// A pcap / pcapng capture replayed as the UDP datagrams it holds (hal/pcap
// CaptureReader + extract_udp_ipv4): one datagram per read(), optionally only
// those to one destination port. Pacing:
//  * kFast: as fast as the caller reads (offline decode, tests);
//  * kRealTime: datagram k is released at start + (capture_ts_k - capture_ts_0),
//    so a live pipeline sees the sensor's own timing.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hal/pcap/capture_reader.hpp"
#include "ports/posix/byte_port.hpp"

namespace skyray::ports {

struct PcapReplayConfig {
  std::string path;
  std::uint16_t dst_port = 0;  ///< 0 = every UDP datagram
  enum class Pacing { kFast, kRealTime } pacing = Pacing::kFast;
};

struct PcapReplayStats {
  std::uint32_t datagrams = 0;     ///< handed out
  std::uint32_t non_udp = 0;       ///< frames that are not IPv4/UDP (ARP, IPv6, fragments, ...)
  std::uint32_t other_port = 0;    ///< UDP to another port than dst_port
};

class PcapReplayPort final : public BytePort {
 public:
  explicit PcapReplayPort(PcapReplayConfig config);
  ~PcapReplayPort() override;
  bool open();
  const PcapReplayStats& stats() const { return stats_; }
  /// kMalformed if the capture structure broke; offset() says where.
  Status capture_status() const { return reader_->status(); }
  /// Bytes of the file consumed so far (the offset of a structural error).
  std::uint64_t offset() const { return offset_; }
  /// After kEnd: the file stopped inside a record (a cut-off capture), which
  /// reads as a plain end otherwise.
  bool ended_inside_record() const { return eof_ && !reader_->at_boundary(); }

 private:
  ReadChunk do_read(std::uint8_t* buf, std::size_t capacity, int timeout_ms) override;
  bool do_write(const std::uint8_t*, std::size_t) override { return false; }
  bool next_frame(hal::CapturedFrame* frame);

  PcapReplayConfig config_;
  int fd_ = -1;
  std::unique_ptr<hal::CaptureReaderWithBuffer<65536 + 64>> reader_;
  std::vector<std::uint8_t> chunk_;
  std::size_t chunk_pos_ = 0, chunk_len_ = 0;
  std::uint64_t offset_ = 0;
  bool eof_ = false;
  bool have_origin_ = false;
  std::int64_t origin_capture_ns_ = 0, origin_mono_ns_ = 0;
  // A datagram waiting for its release time (real-time pacing).
  bool pending_ = false;
  std::vector<std::uint8_t> pending_payload_;
  ReadChunk pending_chunk_;
  PcapReplayStats stats_;
};

}  // namespace skyray::ports
