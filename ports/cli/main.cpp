// skyray host CLI (contract: ../shared/docs/cli.md). Exit 0 ok, 2 bad input/usage, 1 internal fault.
#include <cstdio>
#include <cstring>
#include <exception>

#include "ports/cli/command_registry.hpp"

namespace {
bool is_help(const char* a) { return std::strcmp(a, "--help") == 0 || std::strcmp(a, "-h") == 0; }
}  // namespace

int main(int argc, char** argv) {
  // Asked-for help is not a usage error: it goes to stdout with exit 0.
  if (argc >= 2 && (is_help(argv[1]) || std::strcmp(argv[1], "help") == 0)) {
    std::printf("usage: skyray <command> ...\n");
    skyray::cli::print_commands(stdout);
    return 0;
  }
  if (argc >= 3 && is_help(argv[2])) {
    if (const char* syn = skyray::cli::find_synopsis(argv[1])) {
      std::printf("usage: skyray %s\n", syn);
      return 0;
    }
  }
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
