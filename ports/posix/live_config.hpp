// live.yaml for `skyray live` (keys documented in docs/hal-io.md):
//   gnss:  { port: serial|udp|file, device, baud, bind: "a.b.c.d:port", path }   (UBX in, required)
//   nmea:  { port: serial|udp|file, device, baud, destination: "a.b.c.d:port", path, talker }  (GGA+RMC out, required)
//   spp:   { systems: "G,C", mask_deg: 15, weighting: rtklib|gogps }             (optional)
//   lidar: { port: udp|pcap, bind: "0.0.0.0:2368", path, realtime: true }        (optional, Velodyne data)
//   imu:   { port: serial|file, device, baud, path }                             (optional, Xsens Xbus)
#pragma once
#include <memory>
#include <string>

#include "core/solver/spp_solver.hpp"
#include "ports/posix/byte_port.hpp"

namespace skyray::ports {

struct PortSpec {
  enum class Kind { kNone, kSerial, kUdp, kFile, kPcap } kind = Kind::kNone;
  std::string device;
  int baud = 115200;
  std::string bind;         ///< udp receive: "a.b.c.d:port"
  std::string destination;  ///< udp send: "a.b.c.d:port"
  std::string path;         ///< file / pcap
  bool realtime = true;     ///< pcap pacing
};

struct LiveConfig {
  PortSpec gnss, nmea, lidar, imu;
  SppOptions spp;
  std::string talker = "GN";
};

/// Parse live.yaml. False with `error` = "file: line N: key: what" on bad input.
bool load_live_config(const std::string& path, LiveConfig* out, std::string* error);

/// Open a port for reading (write_side = false) or writing. nullptr with `error` set on failure.
std::unique_ptr<BytePort> open_port(const PortSpec& spec, bool write_side, std::string* error);

}  // namespace skyray::ports
