// skyray ECU firmware (bare metal, no OS, QEMU mps2-an500 / Cortex-M7).
//
// Data path, as on the car: UART receive interrupt -> SPSC byte ring -> main
// loop -> UbxDecoder -> UbxPositionEngine -> one text line per epoch. Here the
// "UART" is a recorded UBX file read through semihosting; the main loop reads
// it in chunks of varying size and hands each chunk to uart_rx_isr(), the stub
// that stands in for the interrupt handler (it only pushes into the ring, as an
// ISR must). The line format and the engine are the host replay's
// (ports/tools/ubx_replay), so the outputs can be compared byte for byte.
//
// Memory: every large object lives in one static arena in the PSRAM region
// (section .skyray_arena, linker script mps2_an500.ld), sized at compile time
// by the configuration; nothing is allocated at run time.
//
// Usage (semihosting argv): skyray_fw <stream.ubx> [--systems G,C,E] | skyray_fw --sizes
#include <cstdio>
#include <cstring>
#include <new>

#include "hal/app/position_line.hpp"
#include "hal/app/static_sizes.hpp"
#include "hal/app/ubx_position_engine.hpp"
#include "hal/ubx/ubx_decoder.hpp"

/// Room reserved in the arena for the LiDAR map of the chosen configuration
/// (vlp16-small / hdl32-full; map capacities come from the map branch). 0 until then.
#ifndef SKYRAY_FW_MAP_ARENA_BYTES
#define SKYRAY_FW_MAP_ARENA_BYTES 0
#endif

namespace {

using namespace skyray;

struct Firmware {
  explicit Firmware(const hal::PositionEngineConfig& cfg) : engine(cfg, nullptr), decoder(engine.sink()) {}
  hal::UbxPositionEngine engine;
  hal::UbxDecoder decoder;
  hal::FirmwareUartRing uart_ring;
};

constexpr std::size_t kMapArenaBytes = SKYRAY_FW_MAP_ARENA_BYTES;
constexpr std::size_t kArenaBytes = sizeof(Firmware) + kMapArenaBytes;
// PSRAM of mps2-an500 is 16 MiB (linker script); the link fails too, this says why.
static_assert(kArenaBytes <= 16u * 1024u * 1024u, "static arena does not fit the 16 MiB PSRAM region");

// NOLOAD section: not zeroed by the reset handler, so main() clears it before construction.
alignas(64) __attribute__((section(".skyray_arena"))) unsigned char g_arena[kArenaBytes];

Firmware* g_fw = nullptr;

/// The UART receive interrupt stand-in: push the received bytes, nothing else.
void uart_rx_isr(const std::uint8_t* bytes, std::size_t n) { g_fw->uart_ring.push(bytes, n); }

struct SemihostingOutput final : hal::PositionOutput {
  void on_position(const hal::PositionReport& r) override {
    char line[hal::kPositionLineMax];
    if (hal::format_position_line(r, line, sizeof line) > 0) std::fputs(line, stdout);
  }
};

int print_sizes() {
  std::printf("| structure | bytes |\n|---|---:|\n");
  for (const hal::StaticSize& s : hal::kStaticSizes) std::printf("| %s | %u |\n", s.name, static_cast<unsigned>(s.bytes));
  std::printf("| **GNSS/HAL arena total** | **%u** |\n", static_cast<unsigned>(hal::kEcuGnssArenaBytes));
  std::printf("| firmware arena (Firmware object + map room %u) | %u |\n", static_cast<unsigned>(kMapArenaBytes),
              static_cast<unsigned>(kArenaBytes));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "--sizes") == 0) return print_sizes();
  if (argc < 2) {
    std::printf("usage: skyray_fw <stream.ubx> [--systems G,C,E] | --sizes\n");
    return 2;
  }
  hal::PositionEngineConfig cfg;  // the same defaults as ports/tools/ubx_replay.cpp
  for (int i = 2; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--systems") == 0 && hal::parse_system_letters(argv[++i], &cfg.spp.systems) != Status::kOk) {
      std::printf("skyray_fw: --systems takes letters G,R,E,C,J\n");
      return 2;
    }
  }
  std::FILE* uart = std::fopen(argv[1], "rb");
  if (uart == nullptr) {
    std::printf("skyray_fw: %s: cannot open\n", argv[1]);
    return 2;
  }
  std::memset(g_arena, 0, sizeof g_arena);
  g_fw = new (g_arena) Firmware(cfg);
  static SemihostingOutput output;
  g_fw->engine.set_output(&output);

  // Chunk sizes cycle through 1..61 bytes so frames straddle every kind of boundary.
  static std::uint8_t rx[64];
  static std::uint8_t work[256];
  std::size_t chunk = 1;
  bool eof = false;
  std::uint32_t bytes_in = 0;
  while (!eof || g_fw->uart_ring.size() > 0) {
    if (!eof) {
      const std::size_t n = std::fread(rx, 1, chunk, uart);
      if (n == 0) eof = true;
      else uart_rx_isr(rx, n);
      bytes_in += static_cast<std::uint32_t>(n);
      chunk = chunk % 61 + 1;
    }
    // Main loop work: drain what the "ISR" queued.
    std::size_t k = 0;
    while ((k = g_fw->uart_ring.pop(work, sizeof work)) > 0) g_fw->decoder.feed(work, k);
  }
  std::fclose(uart);
  g_fw->decoder.flush();
  const auto& st = g_fw->engine.stats();
  // Statistics go to stdout too (semihosting has one console), marked with '#'.
  std::printf("# skyray_fw: %u bytes, %u epochs, %u solved, %u ephemerides, ring overrun %u\n",
               static_cast<unsigned>(bytes_in), static_cast<unsigned>(st.epochs), static_cast<unsigned>(st.solved),
               static_cast<unsigned>(st.ephemerides), static_cast<unsigned>(g_fw->uart_ring.overrun_bytes()));
  return g_fw->uart_ring.overrun_bytes() == 0 ? 0 : 3;
}
