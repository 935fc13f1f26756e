// memory_layout: prints hal/app/static_sizes.hpp as a Markdown table for this
// build's target and configuration (the firmware prints the same table for
// Cortex-M7 with --sizes).
#include <cstdio>

#include "hal/app/static_sizes.hpp"
#include "skyray/config.hpp"

int main() {
  using namespace skyray;
  using namespace skyray::hal;
  std::printf("| structure | bytes |\n|---|---:|\n");
  for (const StaticSize& s : kStaticSizes) std::printf("| %s | %zu |\n", s.name, s.bytes);
  std::printf("| **GNSS/HAL arena total** | **%zu** |\n", kEcuGnssArenaBytes);
  std::size_t total = 0;
  for (const StaticSize& s : pipeline_static_sizes<config::kRevolutionPoints>()) {
    std::printf("| %s | %zu |\n", s.name, s.bytes);
    if (s.in_arena) total += s.bytes;
  }
  std::printf("| **LiDAR-aided static total (%s)** | **%zu** |\n", config::kName, total);
  return 0;
}
