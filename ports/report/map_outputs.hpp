// Files of `skyray run` that place the map's evidence in space, for the
// report's top view (docs/pipeline.md "Figures"):
//  - reflectors.csv: `t,sat,east_m,north_m,up_m,delay_m,class,wall`, one row per
//    satellite-epoch with a reflector delay: the reflection point minus the
//    antenna in ENU, the delay, the final class (NLOS_CORRECTED, or
//    NLOS_DEWEIGHTED when a check refused the correction) and whether the
//    point lies on a face the LiDAR saw (`seen`) or on a wall extended into
//    unobserved space (`extended`, map (d));
//  - map_top.csv: `t,east_m,north_m,top_m`, snapshots of the sliding window
//    every interval: per 1 m ENU column around the antenna, the top of its
//    occupied voxels, all relative to the antenna at epoch t.
// Offsets, not positions: the map knows where things are relative to the
// antenna far better than any GNSS fix does; the report anchors them on the
// ground truth (or a solution) of the same epoch.
#pragma once
#include <cstdio>
#include <string>
#include <vector>

#include "core/pipeline/nlos_pipeline.hpp"

namespace skyray::ports {

class ReflectorsCsvWriter {
 public:
  bool open(const std::string& path);
  void write(double t_s, const EpochOutput& out);
  void close();
  ~ReflectorsCsvWriter() { close(); }

 private:
  std::FILE* f_ = nullptr;
};

class MapTopWriter {
 public:
  /// Snapshots every interval_s of epoch time (the first at the first epoch with a ray frame).
  bool open(const std::string& path, double interval_s = 10.0);
  /// Writes a snapshot of map's window when one is due and out has a ray frame.
  void maybe_write(double t_s, const EpochOutput& out, const SlidingWindowMap& map);
  void close();
  ~MapTopWriter() { close(); }
  long long snapshots() const { return snapshots_; }

 private:
  std::FILE* f_ = nullptr;
  double interval_s_ = 10.0;
  double last_t_s_ = 0.0;
  long long snapshots_ = 0;
  std::vector<std::pair<long long, float>> cells_;  ///< (packed column, top) scratch, reused
};

}  // namespace skyray::ports
