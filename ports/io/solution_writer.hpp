// Solution outputs of the CLI contract (../shared/docs/cli.md): solution.csv
// rows and an RTKLIB-style .pos file.
#pragma once
#include <cstdio>
#include <string>

#include "core/solver/spp_solver.hpp"

namespace skyray::ports {

/// "ok", "few-sats", "invalid" or "no-data" for a solver status.
const char* solution_status_name(Status s);

class SolutionCsvWriter {
 public:
  bool open(const std::string& path);
  /// One row per epoch; t is the epoch time when there is no solution.
  void write(const GnssTime& epoch_time, const SppSolution& sol);
  void close();
  ~SolutionCsvWriter() { close(); }

 private:
  std::FILE* f_ = nullptr;
};

class PosWriter {
 public:
  bool open(const std::string& path, const std::string& program_note);
  /// Only valid solutions are written (as rnx2rtkp does).
  void write(const SppSolution& sol);
  void close();
  ~PosWriter() { close(); }

 private:
  std::FILE* f_ = nullptr;
};

}  // namespace skyray::ports
