// Per-process scratch paths for the simulator tests: several engineers (and
// several ctest runs) share one /tmp, so a fixed name could be removed or
// overwritten by another run in the middle of a test.
#pragma once
#include <unistd.h>

#include <filesystem>
#include <string>

namespace skyray::sim::test {

inline std::filesystem::path scratch_path(const std::string& name) {
  return std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
}

}  // namespace skyray::sim::test
