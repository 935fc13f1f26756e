#include "ports/cli/command_registry.hpp"

#include <cstdio>
#include <cstring>

namespace skyray::cli {
namespace {

struct Entry {
  const char* name;
  const char* synopsis;
  CommandFn fn;
};
constexpr int kMaxCommands = 32;
Entry* table() {
  static Entry entries[kMaxCommands];
  return entries;
}
int& count() {
  static int n = 0;
  return n;
}

}  // namespace

CommandRegistrar::CommandRegistrar(const char* name, const char* synopsis, CommandFn fn) {
  if (count() < kMaxCommands) table()[count()++] = Entry{name, synopsis, fn};
}

CommandFn find_command(const char* name) {
  for (int i = 0; i < count(); ++i)
    if (std::strcmp(table()[i].name, name) == 0) return table()[i].fn;
  return nullptr;
}

const char* find_synopsis(const char* name) {
  for (int i = 0; i < count(); ++i)
    if (std::strcmp(table()[i].name, name) == 0) return table()[i].synopsis;
  return nullptr;
}

void print_commands(std::FILE* out) {
  for (int i = 0; i < count(); ++i) std::fprintf(out, "  %s\n", table()[i].synopsis);
}

}  // namespace skyray::cli
