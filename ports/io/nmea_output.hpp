// GGA + RMC sentences for a solution (hal/nmea writers), appended to a file.
// No geoid model: the GGA altitude is the ellipsoidal height with separation 0.
#pragma once
#include <cstdio>
#include <string>

#include "core/solver/spp_solver.hpp"

namespace skyray::ports {

/// Sentences for one epoch into `out` (GGA then RMC). Returns false if none.
bool format_nmea(const SppSolution& sol, std::string* out);

class NmeaFileWriter {
 public:
  bool open(const std::string& path);
  void write(const SppSolution& sol);
  void close();
  ~NmeaFileWriter() { close(); }

 private:
  std::FILE* f_ = nullptr;
};

}  // namespace skyray::ports
