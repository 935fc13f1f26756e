// Velodyne decode throughput as a multiple of sensor real time, and as a
// ratio to a peer in the same run (memcpy of the same packets).
// HDL-32E real time: one packet per 12 x 46.080 us = 552.96 us, i.e.
// 1808.4 packets/s = 694.4k points/s (docs/protocols.md 2.3).
// VLP-16 dual: 6 firing pairs x 110.592 us per packet = 1507 packets/s.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "hal/velodyne/data_packet_decoder.hpp"
#include "hal/velodyne/firing_timing.hpp"
#include "hal/velodyne/revolution_assembler.hpp"
#include "tests/common/test_data.hpp"

namespace {

using namespace skyray;

std::vector<std::uint8_t> load(const std::string& corpus_file) {
  std::ifstream f(test::source_dir() + "/tests/fuzz/corpus/velodyne/" + corpus_file, std::ios::binary);
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

const double kHdl32ePacketsPerSecond = 1e6 / (12 * hal::kHdl32eBlockUs);
const double kVlp16DualPacketsPerSecond = 1e6 / (6 * hal::kVlp16BlockUs);

hal::VelodyneDataDecoder make(hal::VelodyneModel m) {
  hal::LaserTable t;
  hal::build_laser_table(m, m == hal::VelodyneModel::kVlp16 ? hal::default_vlp16_calibration() : hal::default_hdl32e_calibration(), t);
  hal::VelodyneDataDecoder d;
  d.init(t, hal::VelodyneDecoderConfig{});
  return d;
}

void set_realtime(benchmark::State& state, double sensor_packets_per_s) {
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["x_realtime"] =
      benchmark::Counter(1.0 / sensor_packets_per_s, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_MemcpyPeer(benchmark::State& state) {
  const auto pkts = load("hdl32e_lidarutils_x2.bin");
  static std::uint8_t out[hal::kVelodyneDataPacketBytes];
  std::size_t i = 0;
  for (auto _ : state) {
    std::memcpy(out, pkts.data() + (i & 1) * hal::kVelodyneDataPacketBytes, hal::kVelodyneDataPacketBytes);
    benchmark::DoNotOptimize(out);
    benchmark::ClobberMemory();
    ++i;
  }
  set_realtime(state, kHdl32ePacketsPerSecond);
}

void BM_Hdl32eDecode(benchmark::State& state) {
  const auto pkts = load("hdl32e_lidarutils_x2.bin");
  const auto d = make(hal::VelodyneModel::kHdl32e);
  static hal::VelodyneDataPacket p;
  std::size_t i = 0;
  for (auto _ : state) {
    d.decode(pkts.data() + (i & 1) * hal::kVelodyneDataPacketBytes, hal::kVelodyneDataPacketBytes, p);
    benchmark::DoNotOptimize(p.num_points);
    benchmark::ClobberMemory();
    ++i;
  }
  set_realtime(state, kHdl32ePacketsPerSecond);
}

void BM_Hdl32eDecodeAndAssemble(benchmark::State& state) {
  const auto pkts = load("hdl32e_lidarutils_x2.bin");
  const auto d = make(hal::VelodyneModel::kHdl32e);
  static hal::VelodyneDataPacket p;
  static hal::VelodyneRevolutionAssembler<80000> a;
  std::size_t i = 0;
  for (auto _ : state) {
    d.decode(pkts.data() + (i & 1) * hal::kVelodyneDataPacketBytes, hal::kVelodyneDataPacketBytes, p);
    a.add(p, static_cast<double>(i) * 552.96e-6);
    if ((i & 127) == 127) a.flush();  // keep frames inside the capacity
    benchmark::ClobberMemory();
    ++i;
  }
  set_realtime(state, kHdl32ePacketsPerSecond);
}

void BM_Vlp16DualDecode(benchmark::State& state) {
  const auto pkts = load("nebula_vlp16_dual_x2.bin");
  const auto d = make(hal::VelodyneModel::kVlp16);
  static hal::VelodyneDataPacket p;
  std::size_t i = 0;
  for (auto _ : state) {
    d.decode(pkts.data() + (i & 1) * hal::kVelodyneDataPacketBytes, hal::kVelodyneDataPacketBytes, p);
    benchmark::DoNotOptimize(p.num_points);
    benchmark::ClobberMemory();
    ++i;
  }
  set_realtime(state, kVlp16DualPacketsPerSecond);
}

BENCHMARK(BM_MemcpyPeer);
BENCHMARK(BM_Hdl32eDecode);
BENCHMARK(BM_Hdl32eDecodeAndAssemble);
BENCHMARK(BM_Vlp16DualDecode);

// Console output plus one line per benchmark: its rate relative to the
// memcpy peer measured in the same run.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const auto& r : runs) rate_[r.benchmark_name()] = static_cast<double>(r.iterations) / r.real_accumulated_time;
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    const auto peer = rate_.find("BM_MemcpyPeer");
    if (peer == rate_.end()) return;
    for (const auto& [name, rate] : rate_) {
      if (name == "BM_MemcpyPeer") continue;
      const double rt = name.find("Vlp16") != std::string::npos ? kVlp16DualPacketsPerSecond : kHdl32ePacketsPerSecond;
      std::printf("%-28s %8.0f packets/s = %7.1f x sensor real time, %.4f x memcpy peer\n", name.c_str(), rate,
                  rate / rt, rate / peer->second);
    }
  }

 private:
  std::map<std::string, double> rate_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
