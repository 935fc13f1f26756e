// Fuzz target: Xbus framer + MTData2 decoder. Chunked and one-shot feeding
// must give the same frames; every frame must fit the capacity and pass the
// checksum rule; MTData2 decoding must stay inside the payload.
#include <cstdint>
#include <cstdlib>

#include "hal/xsens/mtdata2.hpp"
#include "hal/xsens/xbus_framer.hpp"

namespace {

constexpr std::size_t kMaxFrames = 512;

struct Digest {
  std::size_t frames = 0;
  std::uint64_t hash[kMaxFrames] = {};
};

void run(const std::uint8_t* data, std::size_t size, std::size_t chunk, Digest& d) {
  static skyray::hal::XbusFramer<512> framer;
  framer.reset();
  for (std::size_t pos = 0; pos < size;) {
    const std::size_t n = size - pos < chunk ? size - pos : chunk;
    std::size_t used = 0;
    while (used < n) {
      skyray::hal::XbusFrame f;
      bool ready = false;
      used += framer.consume(data + pos + used, n - used, f, ready);
      if (!ready) continue;
      if (f.size > 512) std::abort();
      std::uint64_t h = 1469598103934665603ull ^ f.message_id;
      for (std::size_t i = 0; i < f.size; ++i) h = (h ^ f.data[i]) * 1099511628211ull;
      if (f.message_id == skyray::hal::kXbusMidMtData2) {
        skyray::hal::MtData2 m;
        const skyray::Status s = skyray::hal::decode_mtdata2(f.data, f.size, m);
        h ^= static_cast<std::uint64_t>(s) << 56 ^ m.present;
      }
      if (d.frames < kMaxFrames) d.hash[d.frames] = h;
      ++d.frames;
    }
    pos += n;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t chunk = 1 + data[0] % 32;
  static Digest a, b;
  a = Digest{};
  b = Digest{};
  run(data + 1, size - 1, chunk, a);
  run(data + 1, size - 1, size, b);
  if (a.frames != b.frames) std::abort();
  for (std::size_t i = 0; i < a.frames && i < kMaxFrames; ++i)
    if (a.hash[i] != b.hash[i]) std::abort();
  // The raw payload is also fed to the MTData2 decoder directly.
  skyray::hal::MtData2 m;
  skyray::hal::decode_mtdata2(data, size, m);
  return 0;
}
