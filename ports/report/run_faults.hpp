// Sensor gaps and faults of `skyray run` that do not stop the run
// (docs/pipeline.md "Faults"): per-epoch flags of the pipeline
// (EpochFaults) written to <run-dir>/epochs.csv and counted, satellites that
// never had an ephemeris counted per constellation (a missing nav file), and
// stream time spans compared with the GNSS span (an offset between streams).
// Each finding becomes one warning line for `skyray run: warning: ...`.
#pragma once
#include <cstdio>
#include <string>
#include <vector>

#include "core/pipeline/nlos_pipeline.hpp"

namespace skyray::ports {

/// Counts of RunSummary, filled epoch by epoch.
struct FaultCounts {
  int map_stale = 0, track_gap = 0, few_sats = 0;
  /// satellite-epochs seen / without ephemeris, indexed by GnssSystem
  long long seen[8] = {0}, no_ephemeris[8] = {0};
};

/// <run-dir>/epochs.csv: `t,n_sat,n_usable,map_age_s,attitude_gap_s,pose_gap_s,flags`
/// (map_age_s empty before the first frame; *_gap_s: distance to the nearest
/// sample; flags `|`-joined from map_stale, track_gap, few_sats, no_approx).
class EpochsCsvWriter {
 public:
  bool open(const std::string& path);
  void write(double t_s, const EpochOutput& out);
  ~EpochsCsvWriter();

 private:
  std::FILE* f_ = nullptr;
};

void count_faults(const EpochOutput& out, FaultCounts* c);

/// One line per constellation that was observed but never had an ephemeris.
void no_ephemeris_warnings(const FaultCounts& c, std::vector<std::string>* warnings);

/// First and last time of one input stream, in GPST seconds.
struct StreamSpan {
  std::string name;  ///< file named in the warning
  bool set = false;
  double first_s = 0.0, last_s = 0.0;
};

/// A stream whose start *and* end both lie more than tolerance_s on the same
/// side of the GNSS span's is shifted, not merely shorter or longer: a clock
/// offset between streams. One warning per such stream.
void stream_offset_warnings(const StreamSpan& gnss, const std::vector<StreamSpan>& others, double tolerance_s,
                            std::vector<std::string>* warnings);

}  // namespace skyray::ports
