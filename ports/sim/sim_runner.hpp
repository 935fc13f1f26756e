// Runs a whole simulated drive and writes it as a dataset folder
// (dataset-format.md version 1): the library API behind `skyray sim`.
#pragma once
#include <cstdint>
#include <string>

namespace skyray::sim {

struct SimOptions {
  std::string preset = "medium";   ///< open | medium | deep | bus
  std::uint64_t seed = 1;
  double duration_s = 60.0;
  std::string out_dir;
  std::string lidar_model = "HDL-32E";  ///< or VLP-16
  bool lidar = true;
  bool pcap = false;  ///< also write lidar/drive.pcap (Velodyne packets of the same sweeps)
  bool ubx = false;   ///< also write gnss/raw.ubx (RXM-RAWX of obs.rnx + RXM-SFRBX of the nav files)
  bool xsens = false; ///< also write ahrs/mt.bin (MTData2 of the attitude.csv samples)
  // Any of the three also writes streams/dataset.yaml: the same drive with the raw streams in place of their decoded files.
  bool gnss = true;
  bool noise = true;
  std::string cn0_model = "clean";  ///< clean | urban (GnssSimConfig::Cn0Model)
  std::string gnss_epoch = "2020";  ///< 2020: GPS+BDS+GAL (hk-tst-2020-f9p-static nav); 2019: GPS+BDS (hk-tst-2019-m8t-drive nav)
  std::string shared_data_dir;      ///< folder holding the hk-tst-* folders; empty: $SKYRAY_SHARED_DATA or the built-in default
  int threads = 2;
  int stops = 0;  ///< standstills of 20 s spread over the drive (a red light; the presets never stop)
};

struct SimSummary {
  int lidar_frames = 0;
  long long lidar_points = 0;
  long long pcap_packets = 0;
  long long ubx_bytes = 0;
  long xsens_frames = 0;
  int gnss_epochs = 0;
  long long sat_epochs_visible = 0;   ///< above the horizon, with ephemeris
  long long tracked = 0;
  long long tracked_los = 0, tracked_reflected = 0, tracked_diffracted = 0;
  long long tracked_low = 0, tracked_low_nlos = 0;  ///< elevation < 30 deg
  long long not_tracked_blocked = 0;
  double mean_nlos_delay_m = 0.0;
  double seconds = 0.0;  ///< wall time
};

/// Returns false with a one-line message in *err (naming the file) on failure.
bool run_sim(const SimOptions& opt, SimSummary* summary, std::string* err);

/// Human-readable figures (one per line).
std::string format_summary(const SimSummary& s);

/// `skyray sim <preset> [--seed N] [--duration-s S] [--lidar HDL-32E|VLP-16]
///  [--pcap] [--ubx] [--xsens] [--no-lidar] [--no-gnss] [--no-noise] [--gnss-epoch 2020|2019]
///  [--shared-data DIR] [--threads N] --out <dataset-dir>`.
/// argv[0] is the command name ("sim"), argv[1] the preset. Exit status as
/// docs/cli.md: 0 ok, 2 bad usage/input, 1 internal fault.
int run_sim_command(int argc, char** argv);

}  // namespace skyray::sim
