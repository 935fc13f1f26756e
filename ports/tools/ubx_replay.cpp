// ubx_replay: the host twin of the ECU firmware. Feeds a recorded UBX file
// through the same UbxDecoder -> UbxPositionEngine path and prints the same
// line per epoch (hal/app/position_line.hpp), so the two outputs can be compared
// byte for byte. Chunk size is selectable to show the result does not depend on it.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "hal/app/position_line.hpp"
#include "hal/app/ubx_position_engine.hpp"
#include "hal/ubx/ubx_decoder.hpp"

namespace {

struct StdoutOutput final : skyray::hal::PositionOutput {
  void on_position(const skyray::hal::PositionReport& r) override {
    char line[skyray::hal::kPositionLineMax];
    if (skyray::hal::format_position_line(r, line, sizeof line) > 0) std::fputs(line, stdout);
  }
};

}  // namespace

int main(int argc, char** argv) {
  using namespace skyray;
  if (argc < 2) {
    std::fprintf(stderr, "usage: ubx_replay <stream.ubx> [--chunk N] [--systems G,C,E]\n");
    return 2;
  }
  std::size_t chunk = 4096;
  hal::PositionEngineConfig cfg;  // the same defaults as ports/baremetal/firmware_main.cpp
  for (int i = 2; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--chunk") == 0) {
      chunk = static_cast<std::size_t>(std::strtoul(argv[++i], nullptr, 10));
    } else if (std::strcmp(argv[i], "--systems") == 0) {
      if (hal::parse_system_letters(argv[++i], &cfg.spp.systems) != Status::kOk) {
        std::fprintf(stderr, "ubx_replay: --systems takes letters G,R,E,C,J\n");
        return 2;
      }
    }
  }
  if (chunk == 0) chunk = 1;
  std::FILE* f = std::fopen(argv[1], "rb");
  if (f == nullptr) {
    std::fprintf(stderr, "ubx_replay: %s: cannot open\n", argv[1]);
    return 2;
  }
  StdoutOutput out;
  auto engine = std::make_unique<hal::UbxPositionEngine>(cfg, &out);
  auto decoder = std::make_unique<hal::UbxDecoder>(engine->sink());
  std::vector<std::uint8_t> buf(chunk);
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), f)) > 0) decoder->feed(buf.data(), n);
  std::fclose(f);
  decoder->flush();
  const auto& st = engine->stats();
  const auto& ts = engine->ephemerides().stats();
  std::fprintf(stderr, "ubx_replay: %u epochs, %u solved, %u ephemerides (table %d/%d, %u replaced, %u evicted)\n",
               st.epochs, st.solved, st.ephemerides, engine->ephemerides().size(), hal::kEngineEphemerisCapacity,
               ts.replaced, ts.evicted);
  return 0;
}
