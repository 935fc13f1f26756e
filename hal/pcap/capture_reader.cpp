#include "hal/pcap/capture_reader.hpp"

#include <cmath>

namespace skyray::hal {
namespace {

constexpr std::uint32_t kPcapMagicUs = 0xA1B2C3D4;
constexpr std::uint32_t kPcapMagicNs = 0xA1B23C4D;
constexpr std::uint32_t kPcapMagicUsSwapped = 0xD4C3B2A1;
constexpr std::uint32_t kPcapMagicNsSwapped = 0x4D3CB2A1;
constexpr std::uint32_t kShbType = 0x0A0D0D0A;       // palindromic: same in both byte orders
constexpr std::uint32_t kByteOrderMagic = 0x1A2B3C4D;
constexpr std::uint32_t kByteOrderMagicSwapped = 0x4D3C2B1A;
constexpr std::uint32_t kIdbType = 1;
constexpr std::uint32_t kSpbType = 3;
constexpr std::uint32_t kEpbType = 6;
constexpr std::uint16_t kOptEnd = 0;
constexpr std::uint16_t kOptIfTsresol = 9;
constexpr std::size_t kPcapFileHeaderBytes = 24;
constexpr std::size_t kPcapRecordHeaderBytes = 16;
constexpr std::size_t kBlockHeaderBytes = 8;

std::uint64_t pow10_u64(unsigned e) {
  std::uint64_t v = 1;
  for (unsigned i = 0; i < e; ++i) v *= 10;
  return v;
}

}  // namespace

void CaptureReader::reset() {
  state_ = State::kMagic;
  status_ = Status::kOk;
  format_ = CaptureFormat::kUnknown;
  big_endian_ = false;
  hdr_fill_ = 0;
  body_fill_ = 0;
  body_need_ = 0;
  skip_left_ = 0;
  num_interfaces_ = 0;
  counters_ = CaptureCounters{};
  if (cap_ < 64 || buf_ == nullptr) fail(Status::kInvalidArgument);
}

bool CaptureReader::at_boundary() const {
  return status_ == Status::kOk && hdr_fill_ == 0 &&
         (state_ == State::kPcapRecordHeader || state_ == State::kBlockHeader || state_ == State::kMagic);
}

void CaptureReader::fail(Status s) {
  status_ = s;
  state_ = State::kError;
}

// Copy min(size, want) bytes of the input into dst; returns how many.
std::size_t CaptureReader::fill(const std::uint8_t* data, std::size_t size, std::uint8_t* dst, std::size_t want) {
  const std::size_t k = size < want ? size : want;
  ByteReader r(data, size, Endian::kLittle);
  r.bytes(dst, k);
  return k;
}

std::uint64_t CaptureReader::to_ns(const Interface& itf, std::uint64_t ts) const {
  if (itf.tsresol_power_of_two) {
    const int e = itf.tsresol_exponent;
    const std::uint64_t sec = e >= 64 ? 0 : ts >> e;
    const std::uint64_t frac = e >= 64 ? ts : ts - (sec << e);
    return sec * 1000000000ull + static_cast<std::uint64_t>(std::ldexp(static_cast<double>(frac), -e) * 1e9);
  }
  const unsigned e = itf.tsresol_exponent;
  if (e <= 9) return ts * pow10_u64(9 - e);
  if (e >= 29) return 0;
  return ts / pow10_u64(e - 9);
}

std::size_t CaptureReader::consume(const std::uint8_t* data, std::size_t size, CapturedFrame& out, bool& frame_ready) {
  frame_ready = false;
  if (data == nullptr) size = 0;
  std::size_t used = 0;
  while (used < size && !frame_ready) {
    const std::uint8_t* p = data + used;
    const std::size_t n = size - used;
    switch (state_) {
      case State::kError:
        return used;
      case State::kMagic: {
        const std::size_t k = fill(p, n, hdr_ + hdr_fill_, 4 - hdr_fill_);
        used += k;
        hdr_fill_ += k;
        if (hdr_fill_ < 4) break;
        ByteReader r(hdr_, 4, Endian::kLittle);
        const std::uint32_t magic = r.u32();
        if (magic == kPcapMagicUs || magic == kPcapMagicNs) {
          big_endian_ = false;
        } else if (magic == kPcapMagicUsSwapped || magic == kPcapMagicNsSwapped) {
          big_endian_ = true;
        } else if (magic == kShbType) {
          format_ = CaptureFormat::kPcapng;
          state_ = State::kBlockHeader;  // hdr_ already holds the 4 type bytes
          break;
        } else {
          fail(Status::kMalformed);
          break;
        }
        format_ = CaptureFormat::kPcap;
        nanosecond_ = magic == kPcapMagicNs || magic == kPcapMagicNsSwapped;
        state_ = State::kPcapHeader;
        break;
      }
      case State::kPcapHeader: {
        const std::size_t want = kPcapFileHeaderBytes - hdr_fill_;
        const std::size_t k = fill(p, n, hdr_ + hdr_fill_, want);
        used += k;
        hdr_fill_ += k;
        if (hdr_fill_ == kPcapFileHeaderBytes) on_pcap_header();
        break;
      }
      case State::kPcapRecordHeader: {
        const std::size_t want = kPcapRecordHeaderBytes - hdr_fill_;
        const std::size_t k = fill(p, n, hdr_ + hdr_fill_, want);
        used += k;
        hdr_fill_ += k;
        if (hdr_fill_ == kPcapRecordHeaderBytes) frame_ready = on_pcap_record_header(out);
        break;
      }
      case State::kPcapRecordBody: {
        const std::size_t k = fill(p, n, buf_ + body_fill_, body_need_ - body_fill_);
        used += k;
        body_fill_ += k;
        if (body_fill_ == body_need_) {
          out = CapturedFrame{};
          out.timestamp_ns = record_ts_ns_;
          out.has_timestamp = true;
          out.link_type = pcap_link_type_;
          out.captured_length = static_cast<std::uint32_t>(body_need_);
          out.original_length = record_orig_len_;
          out.data = buf_;
          ++counters_.frames;
          frame_ready = true;
          state_ = State::kPcapRecordHeader;
          hdr_fill_ = 0;
        }
        break;
      }
      case State::kBlockHeader: {
        const std::size_t want = kBlockHeaderBytes - hdr_fill_;
        const std::size_t k = fill(p, n, hdr_ + hdr_fill_, want);
        used += k;
        hdr_fill_ += k;
        if (hdr_fill_ < kBlockHeaderBytes) break;
        ByteReader r(hdr_, 4, Endian::kLittle);
        if (r.u32() == kShbType) {
          state_ = State::kShbMagic;
        } else {
          on_block_header();
        }
        break;
      }
      case State::kShbMagic: {
        const std::size_t want = kBlockHeaderBytes + 4 - hdr_fill_;
        const std::size_t k = fill(p, n, hdr_ + hdr_fill_, want);
        used += k;
        hdr_fill_ += k;
        if (hdr_fill_ < kBlockHeaderBytes + 4) break;
        ByteReader r(hdr_ + kBlockHeaderBytes, 4, Endian::kLittle);
        const std::uint32_t bom = r.u32();
        if (bom == kByteOrderMagic) {
          big_endian_ = false;
        } else if (bom == kByteOrderMagicSwapped) {
          big_endian_ = true;
        } else {
          fail(Status::kMalformed);
          break;
        }
        // A new section: interface ids restart at 0.
        num_interfaces_ = 0;
        ++counters_.sections;
        on_block_header();
        break;
      }
      case State::kBlockBody: {
        const std::size_t k = fill(p, n, buf_ + body_fill_, body_need_ - body_fill_);
        used += k;
        body_fill_ += k;
        if (body_fill_ == body_need_) frame_ready = on_block_body(out);
        break;
      }
      case State::kSkip: {
        const std::size_t k = static_cast<std::uint64_t>(n) < skip_left_ ? n : static_cast<std::size_t>(skip_left_);
        used += k;
        skip_left_ -= k;
        if (skip_left_ == 0) {
          state_ = format_ == CaptureFormat::kPcap ? State::kPcapRecordHeader : State::kBlockHeader;
          hdr_fill_ = 0;
        }
        break;
      }
    }
  }
  return used;
}

void CaptureReader::on_pcap_header() {
  ByteReader r(hdr_, kPcapFileHeaderBytes, endian());
  r.skip(4);
  const std::uint16_t major = r.u16();
  r.u16();  // minor
  r.u32();  // thiszone
  r.u32();  // sigfigs
  pcap_snaplen_ = r.u32();
  // The top bits of the link-type word carry FCS flags (pcap-savefile(5)).
  pcap_link_type_ = r.u32() & 0x0FFFFFFFu;
  if (major != 2) {
    fail(Status::kUnsupported);
    return;
  }
  state_ = State::kPcapRecordHeader;
  hdr_fill_ = 0;
}

bool CaptureReader::on_pcap_record_header(CapturedFrame& out) {
  ByteReader r(hdr_, kPcapRecordHeaderBytes, endian());
  const std::uint32_t sec = r.u32();
  const std::uint32_t frac = r.u32();
  const std::uint32_t incl = r.u32();
  const std::uint32_t orig = r.u32();
  const std::uint32_t frac_limit = nanosecond_ ? 1000000000u : 1000000u;
  const std::uint32_t len_limit = pcap_snaplen_ > kMaxPcapRecordBytes ? pcap_snaplen_ : kMaxPcapRecordBytes;
  if (frac >= frac_limit || incl > len_limit) {
    fail(Status::kMalformed);
    return false;
  }
  record_ts_ns_ = static_cast<std::uint64_t>(sec) * 1000000000ull +
                  (nanosecond_ ? frac : static_cast<std::uint64_t>(frac) * 1000ull);
  record_orig_len_ = orig < incl ? incl : orig;
  hdr_fill_ = 0;
  if (incl > cap_) {
    ++counters_.oversize_skipped;
    skip_left_ = incl;
    state_ = State::kSkip;
    return false;
  }
  body_need_ = incl;
  body_fill_ = 0;
  state_ = State::kPcapRecordBody;
  if (incl == 0) {
    // An empty record still is a frame; hand it out now.
    out = CapturedFrame{};
    out.timestamp_ns = record_ts_ns_;
    out.has_timestamp = true;
    out.link_type = pcap_link_type_;
    out.original_length = record_orig_len_;
    out.data = buf_;
    ++counters_.frames;
    state_ = State::kPcapRecordHeader;
    return true;
  }
  return false;
}

void CaptureReader::on_block_header() {
  ByteReader r(hdr_, kBlockHeaderBytes, endian());
  block_type_ = r.u32();
  block_total_len_ = r.u32();
  const std::size_t header = block_type_ == kShbType ? kBlockHeaderBytes + 4 : kBlockHeaderBytes;
  // Total length covers header, body and the 4-byte trailing copy; it is a
  // multiple of 4 (pcapng blocks are 32-bit aligned).
  if (block_total_len_ < header + 4 || block_total_len_ % 4 != 0 || block_total_len_ > kMaxPcapngBlockBytes) {
    fail(Status::kMalformed);
    return;
  }
  const std::size_t rest = block_total_len_ - header;  // body + trailer
  hdr_fill_ = 0;
  const bool wanted = block_type_ == kShbType || block_type_ == kIdbType || block_type_ == kEpbType || block_type_ == kSpbType;
  if (!wanted || rest > cap_) {
    if (wanted) {
      ++counters_.oversize_skipped;
    } else {
      ++counters_.blocks_skipped;
    }
    skip_left_ = rest;
    state_ = State::kSkip;
    return;
  }
  body_need_ = rest;
  body_fill_ = 0;
  state_ = State::kBlockBody;
}

bool CaptureReader::on_block_body(CapturedFrame& out) {
  state_ = State::kBlockHeader;
  hdr_fill_ = 0;
  const std::size_t body = body_need_ - 4;
  ByteReader trailer(buf_ + body, 4, endian());
  if (trailer.u32() != block_total_len_) {
    fail(Status::kMalformed);
    return false;
  }
  switch (block_type_) {
    case kShbType: {
      ByteReader r(buf_, body, endian());
      const std::uint16_t major = r.u16();
      if (!r.ok() || major != 1) fail(Status::kUnsupported);
      return false;
    }
    case kIdbType:
      parse_idb(buf_, body);
      return false;
    case kEpbType:
      return parse_epb(buf_, body, out);
    case kSpbType:
      return parse_spb(buf_, body, out);
    default:
      return false;
  }
}

void CaptureReader::parse_idb(const std::uint8_t* body, std::size_t n) {
  ByteReader r(body, n, endian());
  Interface itf;
  itf.link_type = r.u16();
  r.u16();  // reserved
  itf.snaplen = r.u32();
  if (!r.ok()) {
    fail(Status::kMalformed);
    return;
  }
  // Options: code U2, length U2, value padded to 4 bytes, until opt_endofopt.
  while (r.remaining() >= 4) {
    const std::uint16_t code = r.u16();
    const std::uint16_t len = r.u16();
    if (code == kOptEnd) break;
    const std::size_t padded = (static_cast<std::size_t>(len) + 3u) & ~static_cast<std::size_t>(3u);
    if (!r.can_read(padded)) {
      fail(Status::kMalformed);
      return;
    }
    if (code == kOptIfTsresol && len >= 1) {
      const std::uint8_t v = r.u8();
      r.skip(padded - 1);
      // MSB clear: 10^-v s; MSB set: 2^-v s (pcapng if_tsresol).
      itf.tsresol_power_of_two = (v & 0x80u) != 0;
      itf.tsresol_exponent = static_cast<std::uint8_t>(v & 0x7Fu);
    } else {
      r.skip(padded);
    }
  }
  if (num_interfaces_ < kMaxInterfaces) interfaces_[num_interfaces_] = itf;
  ++num_interfaces_;  // ids past kMaxInterfaces are counted so later EPB ids stay aligned
}

bool CaptureReader::parse_epb(const std::uint8_t* body, std::size_t n, CapturedFrame& out) {
  ByteReader r(body, n, endian());
  const std::uint32_t if_id = r.u32();
  const std::uint32_t ts_hi = r.u32();
  const std::uint32_t ts_lo = r.u32();
  const std::uint32_t cap_len = r.u32();
  const std::uint32_t orig_len = r.u32();
  if (!r.ok() || cap_len > r.remaining()) {
    fail(Status::kMalformed);
    return false;
  }
  if (if_id >= num_interfaces_ || if_id >= kMaxInterfaces) {
    ++counters_.bad_interface;
    return false;
  }
  const Interface& itf = interfaces_[if_id];
  out = CapturedFrame{};
  out.timestamp_ns = to_ns(itf, (static_cast<std::uint64_t>(ts_hi) << 32) | ts_lo);
  out.has_timestamp = true;
  out.link_type = itf.link_type;
  out.interface_id = if_id;
  out.captured_length = cap_len;
  out.original_length = orig_len < cap_len ? cap_len : orig_len;
  out.data = body + r.offset();
  ++counters_.frames;
  return true;
}

bool CaptureReader::parse_spb(const std::uint8_t* body, std::size_t n, CapturedFrame& out) {
  ByteReader r(body, n, endian());
  const std::uint32_t orig_len = r.u32();
  if (!r.ok()) {
    fail(Status::kMalformed);
    return false;
  }
  if (num_interfaces_ == 0) {
    ++counters_.bad_interface;
    return false;
  }
  const Interface& itf = interfaces_[0];
  // SPB: captured length = min(original length, snaplen, what the block holds).
  std::size_t cap_len = r.remaining();
  if (orig_len < cap_len) cap_len = orig_len;
  if (itf.snaplen != 0 && itf.snaplen < cap_len) cap_len = itf.snaplen;
  out = CapturedFrame{};
  out.has_timestamp = false;
  out.link_type = itf.link_type;
  out.captured_length = static_cast<std::uint32_t>(cap_len);
  out.original_length = orig_len < cap_len ? static_cast<std::uint32_t>(cap_len) : orig_len;
  out.data = body + r.offset();
  ++counters_.frames;
  return true;
}

}  // namespace skyray::hal
