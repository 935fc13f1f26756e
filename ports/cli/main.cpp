// skyray host CLI (contract: ../shared/docs/cli.md). Exit 0 ok, 2 bad input/usage, 1 internal fault.
#include <cstdio>
#include <exception>

#include "ports/cli/command_registry.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: skyray <command> ...\n");
    skyray::cli::print_commands();
    return 2;
  }
  try {
    if (const skyray::cli::CommandFn fn = skyray::cli::find_command(argv[1])) return fn(argc, argv);
    std::fprintf(stderr, "skyray: unknown command '%s'\n", argv[1]);
    skyray::cli::print_commands();
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "skyray: internal error: %s\n", e.what());
    return 1;
  }
}
