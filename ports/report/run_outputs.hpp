// Files of `skyray run` beyond the solution writers of ports/io (docs/cli.md):
// sats.csv (per satellite and epoch: class, delay, weight) and the TUM track
// (ENU about a fixed origin, identity orientation: a position-only trajectory).
#pragma once
#include <cstdio>
#include <string>

#include "core/geo/wgs84.hpp"
#include "core/pipeline/nlos_pipeline.hpp"

namespace skyray::ports {

class SatsCsvWriter {
 public:
  bool open(const std::string& path);
  /// `weight` is the one used by method m (cr-wls for the file of the run).
  void write(double t_s, const EpochOutput& out, Method m);
  void close();
  ~SatsCsvWriter() { close(); }

 private:
  std::FILE* f_ = nullptr;
  /// sats_source.csv: `t,sat,source` for the rows whose class did not come from
  /// the map alone (`residual`: LOS by the map, de-weighted by the CR-WLS residual
  /// test; `cleared`: NLOS by the map, LOS by the leave-one-out residual;
  /// `rejected_correction`: the map's reflector delay failed the residual test).
  std::FILE* src_ = nullptr;
};

class TumWriter {
 public:
  bool open(const std::string& path, const Geodetic& enu_origin);
  void write(const SppSolution& sol);
  void close();
  ~TumWriter() { close(); }

 private:
  std::FILE* f_ = nullptr;
  Geodetic origin_;
};

}  // namespace skyray::ports
