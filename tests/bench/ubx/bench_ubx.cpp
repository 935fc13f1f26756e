// UBX parsing throughput on a large buffer of real RXM-RAWX frames (the pyubx2
// fixture repeated to ~8 MiB), against memcpy of the same buffer in the same
// run as the peer. Report the ratio of bytes_per_second (goal: parse >= 100 MB/s).
//   BM_Memcpy           peer
//   BM_FramerOnly       sync + length + Fletcher checksum
//   BM_DecodeRawxObs    framer + RAWX decode + ObsEpoch conversion (the real path)
#include <benchmark/benchmark.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <vector>

#include "hal/ubx/ubx_decoder.hpp"
#include "tests/common/test_data.hpp"

namespace {

using namespace skyray::hal;

const std::vector<std::uint8_t>& buffer() {
  static const std::vector<std::uint8_t> buf = [] {
    std::ifstream f(skyray::test::shared_data("ubx-rawx-fixtures/pygpsdata-RXMRAWX.ubx"), std::ios::binary);
    const std::vector<std::uint8_t> one((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    std::vector<std::uint8_t> big;
    while (!one.empty() && big.size() < (8u << 20)) big.insert(big.end(), one.begin(), one.end());
    return big;
  }();
  return buf;
}

struct CountFrames : UbxFrameHandler {
  std::size_t n = 0;
  void on_ubx_frame(const UbxFrame& f) override { n += f.length; }
};

struct CountEpochs : UbxMessageSink {
  std::size_t n = 0;
  void on_obs_epoch(const skyray::ObsEpoch& e) override { n += static_cast<std::size_t>(e.n); }
};

void BM_Memcpy(benchmark::State& state) {
  const auto& in = buffer();
  if (in.empty()) return state.SkipWithError("fixture missing");
  std::vector<std::uint8_t> out(in.size());
  for (auto _ : state) {
    std::memcpy(out.data(), in.data(), in.size());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * in.size()));
}

void BM_FramerOnly(benchmark::State& state) {
  const auto& in = buffer();
  if (in.empty()) return state.SkipWithError("fixture missing");
  CountFrames h;
  auto* fr = new UbxFramer<>(&h);
  const std::size_t chunk = static_cast<std::size_t>(state.range(0));
  for (auto _ : state) {
    for (std::size_t i = 0; i < in.size(); i += chunk) fr->feed(in.data() + i, std::min(chunk, in.size() - i));
    benchmark::DoNotOptimize(h.n);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * in.size()));
  delete fr;
}

void BM_DecodeRawxObs(benchmark::State& state) {
  const auto& in = buffer();
  if (in.empty()) return state.SkipWithError("fixture missing");
  CountEpochs sink;
  auto* dec = new UbxDecoder(&sink);
  const std::size_t chunk = static_cast<std::size_t>(state.range(0));
  for (auto _ : state) {
    for (std::size_t i = 0; i < in.size(); i += chunk) dec->feed(in.data() + i, std::min(chunk, in.size() - i));
    benchmark::DoNotOptimize(sink.n);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * in.size()));
  delete dec;
}

BENCHMARK(BM_Memcpy)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FramerOnly)->Arg(4096)->Arg(64)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DecodeRawxObs)->Arg(4096)->Arg(64)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
