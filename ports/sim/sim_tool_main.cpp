// Stand-alone driver for the simulator until `skyray sim` is wired in:
//   skyray_sim_tool sim <preset> [options] --out DIR
//   skyray_sim_tool rtklib-check DIR [--elmask-deg D]
#include <cstdio>
#include <string>

#include "ports/sim/rtklib_check.hpp"
#include "ports/sim/sim_runner.hpp"

int main(int argc, char** argv) {
  if (argc >= 2 && std::string(argv[1]) == "sim") return skyray::sim::run_sim_command(argc - 1, argv + 1);
  if (argc >= 2 && std::string(argv[1]) == "rtklib-check") return skyray::sim::run_rtklib_check_command(argc - 1, argv + 1);
  std::fprintf(stderr, "usage: skyray_sim_tool sim <preset> ... | rtklib-check <dataset-dir>\n");
  return 2;
}
