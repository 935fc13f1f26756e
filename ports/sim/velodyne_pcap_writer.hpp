// Velodyne HDL-32E / VLP-16 data packets in a classic libpcap file, from the
// same simulated sweeps as the PCD frames (protocols.md 2.1-2.5):
// Ethernet/IPv4/UDP (dst port 2368), 1206-byte payload = 12 blocks of
// `FF EE | azimuth U2 (0.01 deg) | 32 x (distance U2 2 mm, intensity U1)`,
// then the 4-byte timestamp (us since the top of the UTC hour, of the first
// firing in the packet) and the factory bytes 0x37 (strongest return) and
// 0x21 (HDL-32E) / 0x22 (VLP-16). HDL-32E: one firing sequence per block;
// VLP-16: two sequences per block (channels 0-15 and 16-31).
// Sensor frame of the decoded points: x = R cos(w) cos(a), y = -R cos(w) sin(a),
// z = R sin(w) for azimuth a and elevation w, i.e. the ros-velodyne axes,
// which is the frame L of the PCD files.
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "ports/sim/lidar_model.hpp"
#include "ports/sim/lidar_sim.hpp"

namespace skyray::sim {

class VelodynePcapWriter {
 public:
  /// t0_gpst_s: GPST seconds of drive time 0 (for packet and record times).
  bool open(const std::string& path, const LidarModel& model, double t0_gpst_s);
  /// Sweeps must come in time order; columns left over at the end of a
  /// sweep go into the next packet.
  bool add_sweep(const LidarRawSweep& sweep);
  /// Drops an incomplete last packet.
  bool close();
  long long packets() const { return packets_; }

 private:
  bool flush_packet();

  std::FILE* f_ = nullptr;
  LidarModel model_;
  double t0_gpst_s_ = 0.0;
  int columns_per_block_ = 1;
  std::vector<double> col_t_, col_az_;
  std::vector<std::uint16_t> dist_;
  std::vector<std::uint8_t> inten_;
  long long packets_ = 0;
  std::uint16_t ip_id_ = 0;
};

}  // namespace skyray::sim
