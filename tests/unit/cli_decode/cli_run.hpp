// Runs the host CLI for tests and reads CSV output.
#pragma once
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "ports/common/fixed_fields.hpp"

namespace skyray::test {

struct CliResult {
  int status = -1;
  std::string err;
  std::string out;  ///< stdout (usage text for --help; decode CSV without --out)
};

inline std::filesystem::path temp_path(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("skyray_decode_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d / name;
}

inline CliResult run_cli(const std::string& args) {
  const auto errf = temp_path("stderr.txt");
  const auto outf = temp_path("stdout.txt");
  const std::string cmd =
      std::string("'") + SKYRAY_CLI_PATH + "' " + args + " 2>'" + errf.string() + "' >'" + outf.string() + "'";
  const int rc = std::system(cmd.c_str());
  CliResult r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : 128 + WTERMSIG(rc);
  std::ifstream err_in(errf);
  std::getline(err_in, r.err, '\0');
  std::ifstream out_in(outf);
  std::getline(out_in, r.out, '\0');
  return r;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int col(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    return -1;
  }
};

using ports::split_csv;  // ports/common/fixed_fields.hpp: the splitter the readers use

inline Csv read_csv(const std::filesystem::path& p) {
  Csv c;
  std::ifstream in(p);
  std::string line;
  if (!std::getline(in, line)) return c;
  c.header = split_csv(line);
  while (std::getline(in, line)) c.rows.push_back(split_csv(line));
  return c;
}

}  // namespace skyray::test
