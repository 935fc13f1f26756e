// Fuzz target: pcap/pcapng reader + UDP extractor. The first input byte picks
// a chunk size; the rest is fed once in chunks and once whole, and both runs
// must hand out the same frames (incremental = one-shot), every UDP payload
// must lie inside its frame.
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "hal/pcap/capture_reader.hpp"
#include "hal/pcap/udp_extractor.hpp"

namespace {

constexpr std::size_t kMaxFrames = 256;

struct Digest {
  std::size_t frames = 0;
  std::uint64_t hash[kMaxFrames] = {};
  skyray::Status status = skyray::Status::kOk;
};

std::uint64_t fnv(const std::uint8_t* p, std::size_t n, std::uint64_t h) {
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

void run(const std::uint8_t* data, std::size_t size, std::size_t chunk, Digest& d) {
  static skyray::hal::CaptureReaderWithBuffer<2048> reader;
  reader.reset();
  for (std::size_t pos = 0; pos < size;) {
    const std::size_t n = size - pos < chunk ? size - pos : chunk;
    std::size_t used = 0;
    while (used < n) {
      skyray::hal::CapturedFrame f;
      bool ready = false;
      const std::size_t k = reader.consume(data + pos + used, n - used, f, ready);
      used += k;
      if (ready) {
        if (f.captured_length > 2048) std::abort();
        std::uint64_t h = fnv(f.data, f.captured_length, 1469598103934665603ull ^ f.timestamp_ns ^ f.link_type);
        skyray::hal::UdpDatagram u;
        if (skyray::hal::extract_udp_ipv4(f.link_type, f.data, f.captured_length, u) == skyray::hal::UdpExtractResult::kOk) {
          if (u.payload < f.data || u.payload + u.payload_size > f.data + f.captured_length) std::abort();
          h = fnv(u.payload, u.payload_size, h ^ u.dst_port);
        }
        if (d.frames < kMaxFrames) d.hash[d.frames] = h;
        ++d.frames;
      }
      if (k == 0 && !ready) break;
    }
    if (used < n) break;  // reader stopped on an error
    pos += n;
  }
  d.status = reader.status();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t chunk = 1 + data[0] % 64;
  static Digest a, b;
  a = Digest{};
  b = Digest{};
  run(data + 1, size - 1, chunk, a);
  run(data + 1, size - 1, size, b);
  if (a.frames != b.frames || a.status != b.status) std::abort();
  for (std::size_t i = 0; i < a.frames && i < kMaxFrames; ++i)
    if (a.hash[i] != b.hash[i]) std::abort();
  return 0;
}
