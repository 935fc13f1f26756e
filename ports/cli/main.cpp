// skyray host CLI (contract: ../shared/docs/cli.md). Exit 0 ok, 2 bad input/usage, 1 internal fault.
#include <cstdio>
#include <cstring>
#include <exception>

#include "ports/cli/spp_command.hpp"

namespace {

int usage() {
  std::fprintf(stderr,
               "usage: skyray <command> ...\n"
               "  spp <obs.rnx> <nav>... [--systems G,C,E,R,J] [--mask-deg 15] [--weighting rtklib|gogps]\n"
               "      [--gate rtklib|none] --out solution.csv\n"
               "(run, eval, sim, decode and live arrive with the LiDAR pipeline work)\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  try {
    if (std::strcmp(argv[1], "spp") == 0) return skyray::cli::run_spp(argc, argv);
    std::fprintf(stderr, "skyray: unknown command '%s'\n", argv[1]);
    return usage();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "skyray: internal error: %s\n", e.what());
    return 1;
  }
}
