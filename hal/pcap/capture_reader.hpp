// Allocation-free incremental reader of libpcap and pcapng capture streams
// (docs/protocols.md 2.5: libpcap pcap-savefile(5), draft-ietf-opsawg-pcap,
// wireshark wiretap/pcapng.h). Feed any chunk size, down to one byte; it
// hands out one captured frame at a time from a caller-sized record buffer.
//
// Classic pcap: both byte orders, microsecond (0xA1B2C3D4) and nanosecond
// (0xA1B23C4D) magic. pcapng: SHB (byte order per section), IDB (link type,
// snaplen, if_tsresol per interface), EPB, SPB; every other block type is
// skipped by its length. Records / blocks larger than the buffer are skipped
// and counted. Structural errors (bad magic, impossible lengths, trailer
// length mismatch) are sticky: status() reports kMalformed and the reader
// stops, because a capture file has no sync pattern to resync on.
#pragma once
#include <cstddef>
#include <cstdint>

#include "core/common/status.hpp"
#include "hal/common/byte_reader.hpp"

namespace skyray::hal {

enum class CaptureFormat : std::uint8_t { kUnknown = 0, kPcap, kPcapng };

inline constexpr std::uint32_t kLinkTypeEthernet = 1;
inline constexpr std::uint32_t kLinkTypeRaw = 101;
inline constexpr std::uint32_t kLinkTypeLinuxSll = 113;
inline constexpr std::uint32_t kLinkTypeIpv4 = 228;
inline constexpr std::uint32_t kLinkTypeLinuxSll2 = 276;

/// One captured link-layer frame. `data` points into the reader's buffer and
/// stays valid until the next consume() call.
struct CapturedFrame {
  std::uint64_t timestamp_ns = 0;   ///< since the Unix epoch (0 and has_timestamp=false for SPB)
  bool has_timestamp = false;
  std::uint32_t link_type = 0;
  std::uint32_t interface_id = 0;
  std::uint32_t captured_length = 0;
  std::uint32_t original_length = 0;  ///< > captured_length when the capture was cut (snaplen)
  const std::uint8_t* data = nullptr;
};

struct CaptureCounters {
  std::uint32_t frames = 0;            ///< frames handed out
  std::uint32_t oversize_skipped = 0;  ///< records / packet blocks larger than the buffer
  std::uint32_t blocks_skipped = 0;    ///< pcapng blocks of unknown or unused type
  std::uint32_t bad_interface = 0;     ///< EPB naming an undeclared interface (frame dropped)
  std::uint32_t sections = 0;          ///< pcapng SHBs seen
};

class CaptureReader {
 public:
  static constexpr std::size_t kMaxInterfaces = 8;
  /// Lengths above this are not a record but lost framing (libpcap's own
  /// bound for a savefile record is 256 KiB; pcapng blocks get 16 MiB).
  static constexpr std::uint32_t kMaxPcapRecordBytes = 262144;
  static constexpr std::uint32_t kMaxPcapngBlockBytes = 16u * 1024u * 1024u;

  /// buffer: caller-owned storage for one record (pcap) or one block body
  /// (pcapng); at least 64 bytes.
  CaptureReader(std::uint8_t* buffer, std::size_t buffer_size) : buf_(buffer), cap_(buffer_size) { reset(); }

  void reset();

  /// Consume up to `size` bytes. Returns how many were used; stops as soon as
  /// a frame is ready (then `frame_ready` is true and `out` holds it). Call
  /// again with the rest of the chunk. After an error returns 0 and status()
  /// is kMalformed / kUnsupported.
  std::size_t consume(const std::uint8_t* data, std::size_t size, CapturedFrame& out, bool& frame_ready);

  Status status() const { return status_; }
  CaptureFormat format() const { return format_; }
  const CaptureCounters& counters() const { return counters_; }
  /// True between records/blocks: a clean end of file is possible here.
  bool at_boundary() const;

 private:
  enum class State : std::uint8_t {
    kMagic, kPcapHeader, kPcapRecordHeader, kPcapRecordBody,
    kBlockHeader, kShbMagic, kBlockBody, kSkip, kError
  };
  struct Interface {
    std::uint32_t link_type = 0;
    std::uint32_t snaplen = 0;
    bool tsresol_power_of_two = false;
    std::uint8_t tsresol_exponent = 6;  ///< 10^-6 s by default (pcapng IDB)
  };

  std::size_t fill(const std::uint8_t* data, std::size_t size, std::uint8_t* dst, std::size_t want);
  void fail(Status s);
  Endian endian() const { return big_endian_ ? Endian::kBig : Endian::kLittle; }
  void on_pcap_header();
  bool on_pcap_record_header(CapturedFrame& out);
  void on_block_header();
  bool on_block_body(CapturedFrame& out);
  void parse_idb(const std::uint8_t* body, std::size_t n);
  bool parse_epb(const std::uint8_t* body, std::size_t n, CapturedFrame& out);
  bool parse_spb(const std::uint8_t* body, std::size_t n, CapturedFrame& out);
  std::uint64_t to_ns(const Interface& itf, std::uint64_t ts) const;

  std::uint8_t* buf_;
  std::size_t cap_;
  State state_ = State::kMagic;
  Status status_ = Status::kOk;
  CaptureFormat format_ = CaptureFormat::kUnknown;
  bool big_endian_ = false;
  std::uint8_t hdr_[24] = {};   ///< file header, record header or block header
  std::size_t hdr_fill_ = 0;
  std::size_t body_fill_ = 0;
  std::size_t body_need_ = 0;
  std::uint64_t skip_left_ = 0;
  // classic pcap
  bool nanosecond_ = false;
  std::uint32_t pcap_link_type_ = 0;
  std::uint32_t pcap_snaplen_ = 0;
  std::uint64_t record_ts_ns_ = 0;
  std::uint32_t record_orig_len_ = 0;
  // pcapng
  std::uint32_t block_type_ = 0;
  std::uint32_t block_total_len_ = 0;
  Interface interfaces_[kMaxInterfaces];
  std::uint32_t num_interfaces_ = 0;
  CaptureCounters counters_;
};

/// CaptureReader with its own record buffer of RecordBytes (2048 holds any
/// Velodyne frame: 1248 B data, 554 B position, plus pcapng EPB overhead).
template <std::size_t RecordBytes = 2048>
class CaptureReaderWithBuffer : public CaptureReader {
  static_assert(RecordBytes >= 64, "record buffer too small");

 public:
  CaptureReaderWithBuffer() : CaptureReader(storage_, RecordBytes) {}
  CaptureReaderWithBuffer(const CaptureReaderWithBuffer&) = delete;
  CaptureReaderWithBuffer& operator=(const CaptureReaderWithBuffer&) = delete;

 private:
  std::uint8_t storage_[RecordBytes];
};

}  // namespace skyray::hal
