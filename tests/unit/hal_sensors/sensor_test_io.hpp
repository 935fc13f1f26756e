// Test-side helpers (host only, may allocate): read files, walk a capture
// with the hal readers, parse the small text/binary reference formats.
#pragma once
#include <cstdint>
#include <algorithm>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "hal/pcap/capture_reader.hpp"
#include "hal/pcap/udp_extractor.hpp"

namespace skyray::test {

inline std::vector<std::uint8_t> read_binary(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

inline std::string read_text(const std::string& path) {
  std::ifstream f(path);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

struct UdpRecord {
  std::uint64_t timestamp_ns = 0;
  std::uint16_t src_port = 0;
  std::uint16_t dst_port = 0;
  std::uint32_t src_ip = 0;
  std::vector<std::uint8_t> payload;
};

/// Every UDP/IPv4 datagram of a capture, fed to the reader in `chunk`-byte pieces.
inline std::vector<UdpRecord> udp_records(const std::vector<std::uint8_t>& file, std::size_t chunk = 4096,
                                          skyray::Status* status = nullptr) {
  std::vector<UdpRecord> out;
  static hal::CaptureReaderWithBuffer<70000> reader;
  reader.reset();
  std::size_t pos = 0;
  while (pos < file.size()) {
    const std::size_t n = std::min(chunk, file.size() - pos);
    std::size_t used = 0;
    while (used < n) {
      hal::CapturedFrame fr;
      bool ready = false;
      const std::size_t k = reader.consume(file.data() + pos + used, n - used, fr, ready);
      used += k;
      if (ready) {
        hal::UdpDatagram d;
        if (hal::extract_udp_ipv4(fr.link_type, fr.data, fr.captured_length, d) == hal::UdpExtractResult::kOk) {
          UdpRecord rec;
          rec.timestamp_ns = fr.timestamp_ns;
          rec.src_port = d.src_port;
          rec.dst_port = d.dst_port;
          rec.src_ip = d.src_ip;
          rec.payload.assign(d.payload, d.payload + d.payload_size);
          out.push_back(std::move(rec));
        }
      }
      if (k == 0 && !ready) break;
    }
    if (reader.status() != skyray::Status::kOk) break;
    pos += n;
  }
  if (status != nullptr) *status = reader.status();
  return out;
}

/// "AA BB CC" hex text to bytes.
inline std::vector<std::uint8_t> parse_hex(const std::string& text) {
  std::vector<std::uint8_t> out;
  int nibbles = 0;
  unsigned v = 0;
  for (char c : text) {
    int h = -1;
    if (c >= '0' && c <= '9') h = c - '0';
    if (c >= 'A' && c <= 'F') h = c - 'A' + 10;
    if (c >= 'a' && c <= 'f') h = c - 'a' + 10;
    if (h < 0) continue;
    v = v * 16 + static_cast<unsigned>(h);
    if (++nibbles == 2) {
      out.push_back(static_cast<std::uint8_t>(v));
      nibbles = 0;
      v = 0;
    }
  }
  return out;
}

}  // namespace skyray::test
