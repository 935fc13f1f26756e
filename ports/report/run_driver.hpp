// Drives a dataset folder through the NLOS pipeline and writes a run folder
// (docs/cli.md `skyray run`): per method <m>.csv/.nmea/.pos/.kml/.tum and sats.csv.
// The library behind `skyray run`, callable from tests.
#pragma once
#include <string>
#include <vector>

#include "core/pipeline/pipeline_params.hpp"
#include "ports/lidar_io/map_arena.hpp"

namespace skyray::ports {

/// Where the LiDAR poses come from (cli.md `--odometry file|builtin`).
enum class OdometrySource { kAuto, kFile, kBuiltin };  ///< kAuto: the file if the dataset names one, else builtin

struct RunOptions {
  std::string dataset_dir;
  std::string out_dir;
  PipelineParams params = PipelineParams::skyray_mode();
  MapCapacity capacity;
  bool methods[4] = {true, true, true, true};  ///< indexed by Method
  std::string nlos_oracle;                     ///< nlos.csv replacing the map's decision; empty = off
  /// With nlos_oracle: NLOS rows with a true delay are also corrected by it and
  /// then used as LOS (`--nlos-oracle-delays`): the bound of perfect detection
  /// and perfect correction. Every method sees the corrected pseudoranges, so
  /// compare its CR-WLS with the WLS of a normal run.
  bool oracle_corrects_delays = false;
  OdometrySource odometry = OdometrySource::kAuto;
  /// A known clock offset of the LiDAR stream: frame time t is taken as
  /// t - lidar_time_offset_s (cli.md `--lidar-time-offset-s`) [s].
  double lidar_time_offset_s = 0.0;
  /// Start and end of a stream both off the GNSS span by more than this, on the
  /// same side: warned as a time offset (run_faults.hpp) [s].
  double stream_offset_tolerance_s = 0.25;
};

struct RunSummary {
  int epochs = 0;
  int solved[4] = {0, 0, 0, 0};
  int frames_inserted = 0;
  long long sats_classified = 0, nlos = 0, corrected = 0, los_default = 0;
  int extrapolation_warnings = 0;
  /// Epochs not classified (stale map, gap in attitude/pose) or without
  /// redundancy (few satellites): EpochFaults, docs/pipeline.md "Faults".
  int epochs_map_stale = 0, epochs_track_gap = 0, epochs_few_sats = 0;
  long long no_ephemeris = 0;  ///< satellite-epochs without an ephemeris
  int frames_without_pose = 0;  ///< sweeps refused: farther than max_extrapolation_s from any odometry pose
  int frames_refused = 0;       ///< sweeps the map refused (bad pose, firing times not one per point)
  int frames_motion_compensated = 0;  ///< inserted sweeps de-skewed with their firing times
  long long points_bad_time = 0;      ///< returns dropped for a NaN or out-of-range firing time
  double seconds = 0.0;
  std::size_t map_bytes = 0;
  /// Map capacity use: points dropped because a frame slot or the grid was full
  /// (MapStats), and the peak fill of the voxel and brick tables.
  std::uint64_t points_truncated = 0, points_refused = 0;
  std::uint32_t peak_voxels = 0, voxel_slots = 0, peak_bricks = 0, brick_slots = 0;
  /// Damage in the raw input streams that did not stop the run (dropped
  /// frames, gaps), one line each naming the file; empty for clean inputs.
  std::vector<std::string> input_warnings;
  bool builtin_odometry = false;  ///< poses came from core/registration (then the counts below)
  int registration_degenerate = 0, registration_too_few = 0, registration_no_ground = 0;
  double registration_cpu_s = 0.0;
};

/// False with a one-line message (file, line, field) in *err on bad input.
bool run_dataset(const RunOptions& opt, RunSummary* summary, std::string* err);

}  // namespace skyray::ports
