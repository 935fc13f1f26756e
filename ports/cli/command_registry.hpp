// CLI commands register themselves (one .cpp per command in ports/cli/, collected
// by the build), so a new verb is added without touching main.cpp.
#pragma once
#include <cstdio>

namespace skyray::cli {

using CommandFn = int (*)(int argc, char** argv);

struct CommandRegistrar {
  CommandRegistrar(const char* name, const char* synopsis, CommandFn fn);
};

/// nullptr if unknown.
CommandFn find_command(const char* name);
/// The synopsis a command registered with, nullptr if unknown.
const char* find_synopsis(const char* name);
/// Print every registered command's synopsis (to stderr for a usage error,
/// to stdout when asked for with --help).
void print_commands(std::FILE* out = stderr);

}  // namespace skyray::cli

#define SKYRAY_REGISTER_COMMAND(name, synopsis, fn) \
  static const ::skyray::cli::CommandRegistrar skyray_command_registrar_##fn(name, synopsis, fn)
