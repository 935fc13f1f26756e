// skyray sim: the urban-canyon scenario simulator (ports/sim), host builds only.
#ifdef SKYRAY_HAVE_SIM
#include "ports/cli/command_registry.hpp"
#include "ports/sim/sim_runner.hpp"

namespace skyray::cli {
namespace {

// run_sim_command wants argv[0] = "sim", argv[1] = the preset.
int run_sim(int argc, char** argv) { return sim::run_sim_command(argc - 1, argv + 1); }

}  // namespace

SKYRAY_REGISTER_COMMAND("sim", "sim <open|medium|deep|bus> [--seed N] [--duration-s S] --out <dataset-dir>", run_sim);

}  // namespace skyray::cli
#endif
