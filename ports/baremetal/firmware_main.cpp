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
// With --pipeline the firmware runs the LiDAR-aided path instead: four
// receive rings (UBX UART, Velodyne Ethernet as a pcap capture, Xsens UART,
// odometry link) fed by ISR stubs from semihosting files, the hal/app
// LidarAidedRunner in the main loop (the same code as ports/tools/pipeline_replay),
// the sliding-window map of the build's configuration (SKYRAY_CONFIG) and
// NlosPipeline; it prints the four methods' positions per epoch.
//
// Memory: every large object lives in one static arena in the PSRAM region
// (section .skyray_arena, linker script mps2_an500.ld), sized at compile time
// by the configuration; nothing is allocated at run time.
//
// Usage (semihosting argv): skyray_fw <stream.ubx> [--systems G,C,E] | skyray_fw --sizes | skyray_fw --config
//   | skyray_fw --pipeline <gnss.ubx> <lidar.pcap> <mt.bin> <odom.bin> <rig.bin> [--systems GCE]
#include <cstdio>
#include <cstring>
#include <new>

#include "core/map/configured_map_storage.hpp"
#include "hal/app/lidar_aided_runner.hpp"
#include "hal/app/pipeline_line.hpp"
#include "hal/app/position_line.hpp"
#include "hal/app/static_sizes.hpp"
#include "hal/app/ubx_position_engine.hpp"
#include "hal/ubx/ubx_decoder.hpp"
#include "skyray/config.hpp"

namespace {

using namespace skyray;

struct Firmware {
  explicit Firmware(const hal::PositionEngineConfig& cfg) : engine(cfg, nullptr), decoder(engine.sink()) {}
  hal::UbxPositionEngine engine;
  hal::UbxDecoder decoder;
  hal::FirmwareUartRing uart_ring;
};

/// A receive path: the ring its interrupt stub fills and the semihosting file
/// standing in for the wire. read() is the main loop's side: it pops what the
/// "ISR" queued, and when the ring is empty lets the ISR stub deliver the next
/// chunk (sizes cycle, so frames straddle every kind of boundary).
template <std::uint32_t RingBytes>
struct ReceivePath final : hal::ByteSource {
  std::size_t read(std::uint8_t* out, std::size_t max) override {
    if (ring.size() == 0 && file != nullptr) {
      static std::uint8_t chunk[2048];
      const std::size_t want = next_chunk < sizeof chunk ? next_chunk : sizeof chunk;
      const std::size_t n = std::fread(chunk, 1, want, file);
      next_chunk = next_chunk * 7 % max_chunk + 1;
      if (n == 0) {
        std::fclose(file);
        file = nullptr;
      } else {
        ring.push(chunk, n);  // the ISR stub: push, nothing else
        bytes_in += static_cast<std::uint32_t>(n);
      }
    }
    return ring.pop(out, max);
  }
  hal::ByteRing<RingBytes> ring;
  std::FILE* file = nullptr;
  std::size_t next_chunk = 1, max_chunk = 61;
  std::uint32_t bytes_in = 0;
};

using PipelineRunner = hal::LidarAidedRunner<config::kRevolutionPoints>;

/// Everything of the LiDAR-aided path, sized by the configuration.
struct PipelineFirmware {
  PipelineRunner runner;
  ConfiguredMapStorage map;
  ReceivePath<config::kUbxRingBytes> gnss;
  ReceivePath<config::kLidarRingBytes> lidar;
  ReceivePath<config::kXsensRingBytes> xsens;
  ReceivePath<config::kOdometryRingBytes> odometry;
};

constexpr std::size_t kArenaBytes = sizeof(Firmware) > sizeof(PipelineFirmware) ? sizeof(Firmware) : sizeof(PipelineFirmware);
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
  for (const hal::StaticSize& s : hal::pipeline_static_sizes<config::kRevolutionPoints>())
    std::printf("| %s | %u |\n", s.name, static_cast<unsigned>(s.bytes));
  std::printf("| PipelineFirmware (runner + map + 4 rings) | %u |\n", static_cast<unsigned>(sizeof(PipelineFirmware)));
  std::printf("| firmware arena (larger of Firmware, PipelineFirmware) | %u |\n", static_cast<unsigned>(kArenaBytes));
  return 0;
}

/// The configuration, as pipeline_replay's options (tests/tools/firmware_pipeline_check.sh).
int print_config() {
  std::printf("config %s lidar %s capacity %u:%u:%u:%u:%u frame-points %u max-obs %d\n", config::kName,
              config::kLidarModel, static_cast<unsigned>(config::kWindowFrames),
              static_cast<unsigned>(config::kPointsPerFrame), static_cast<unsigned>(config::kGridSlots),
              static_cast<unsigned>(config::kBrickSlots), static_cast<unsigned>(config::kVoxelsPerFrame),
              static_cast<unsigned>(config::kRevolutionPoints), config::kMaxObsPerEpoch);
  return 0;
}

struct SemihostingLines final : hal::EpochOutputSink {
  void on_epoch(const ObsEpoch& epoch, const EpochOutput& out) override {
    char line[hal::kPipelineLineMax];
    for (int m = 0; m < kNumMethods; ++m)
      if (hal::format_method_line(epoch, out, static_cast<Method>(m), line, sizeof line) > 0) std::fputs(line, stdout);
    if (hal::format_classes_line(epoch, out, line, sizeof line) > 0) std::fputs(line, stdout);
  }
};

/// argv: --pipeline gnss lidar xsens odometry rig [--systems GCE]
int run_pipeline(int argc, char** argv) {
  if (argc < 7) {
    std::printf("usage: skyray_fw --pipeline <gnss.ubx> <lidar.pcap> <mt.bin> <odom.bin> <rig.bin> [--systems GCE]\n");
    return 2;
  }
  hal::LidarAidedConfig cfg;  // the same defaults as ports/tools/pipeline_replay.cpp
  cfg.params.spp.systems = system_bit(GnssSystem::kGps) | system_bit(GnssSystem::kGalileo) |
                           system_bit(GnssSystem::kBeidou);
  for (int i = 7; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], "--systems") == 0 &&
        hal::parse_system_letters(argv[++i], &cfg.params.spp.systems) != Status::kOk) {
      std::printf("skyray_fw: --systems takes letters G,R,E,C,J\n");
      return 2;
    }
  // Rig calibration (on the car: a calibration block in flash).
  std::FILE* rig = std::fopen(argv[6], "rb");
  int rig_records = 0;
  if (rig != nullptr) {
    hal::PoseRecordDecoder dec;
    static std::uint8_t rb[hal::kPoseRecordBytes];
    while (std::fread(rb, 1, sizeof rb, rig) == sizeof rb) {
      hal::PoseRecord rec;
      bool ready = false;
      dec.consume(rb, sizeof rb, &rec, &ready);
      if (ready && hal::apply_rig_record(rec, &cfg) == Status::kOk) ++rig_records;
    }
    std::fclose(rig);
  }
  if (rig_records != 2) {
    std::printf("skyray_fw: %s: want one 'R' and one 'A' record\n", argv[6]);
    return 2;
  }
  std::memset(g_arena, 0, sizeof g_arena);
  PipelineFirmware* fw = new (g_arena) PipelineFirmware();
  fw->gnss.file = std::fopen(argv[2], "rb");
  fw->lidar.file = std::fopen(argv[3], "rb");
  fw->xsens.file = std::fopen(argv[4], "rb");
  fw->odometry.file = std::fopen(argv[5], "rb");
  fw->lidar.max_chunk = 1499;  // Ethernet frames arrive in DMA bursts, not bytes
  if (!fw->gnss.file || !fw->lidar.file || !fw->xsens.file || !fw->odometry.file) {
    std::printf("skyray_fw: cannot open an input stream\n");
    return 2;
  }
  hal::LidarAidedSources src;
  src.gnss = &fw->gnss, src.lidar = &fw->lidar, src.xsens = &fw->xsens, src.odometry = &fw->odometry;
  const hal::VelodyneModel model = config::kLidarLasers == 16 ? hal::VelodyneModel::kVlp16 : hal::VelodyneModel::kHdl32e;
  const Status st = fw->runner.init(cfg, fw->map.view(), model, config::kRevolutionPoints, src);
  if (st != Status::kOk) {
    std::printf("skyray_fw: pipeline init: %s\n", to_string(st));
    return 2;
  }
  static SemihostingLines lines;
  while (fw->runner.step(&lines)) {
  }
  const auto& rs = fw->runner.stats();
  const auto& es = fw->runner.engine().stats();
  std::printf("# skyray_fw --pipeline (%s): %u epochs, %u frames (%u truncated, %u rejected), %u attitude, %u odometry, "
              "%u ephemerides, epoch overruns %u, bytes in %u/%u/%u/%u\n",
              config::kName, static_cast<unsigned>(rs.epochs), static_cast<unsigned>(rs.frames),
              static_cast<unsigned>(rs.frames_truncated), static_cast<unsigned>(es.frames_rejected),
              static_cast<unsigned>(rs.attitude_samples), static_cast<unsigned>(rs.odometry_samples),
              static_cast<unsigned>(es.ephemerides), static_cast<unsigned>(es.epoch_overruns),
              static_cast<unsigned>(fw->gnss.bytes_in), static_cast<unsigned>(fw->lidar.bytes_in),
              static_cast<unsigned>(fw->xsens.bytes_in), static_cast<unsigned>(fw->odometry.bytes_in));
  return es.epoch_overruns == 0 ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "--sizes") == 0) return print_sizes();
  if (argc > 1 && std::strcmp(argv[1], "--config") == 0) return print_config();
  if (argc > 1 && std::strcmp(argv[1], "--pipeline") == 0) return run_pipeline(argc, argv);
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
