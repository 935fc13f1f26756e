// memory_layout: prints hal/app/static_sizes.hpp as a Markdown table for this
// build's target (the firmware prints the same table for Cortex-M7 with --sizes).
#include <cstdio>

#include "hal/app/static_sizes.hpp"

int main() {
  using namespace skyray::hal;
  std::printf("| structure | bytes |\n|---|---:|\n");
  for (const StaticSize& s : kStaticSizes) std::printf("| %s | %zu |\n", s.name, s.bytes);
  std::printf("| **GNSS/HAL arena total** | **%zu** |\n", kEcuGnssArenaBytes);
  return 0;
}
