// Fuzz target: Velodyne data / position packet decoders, model detector and
// revolution assembler. The input is cut into 1206-byte packets (a short
// tail is still offered to every decoder). Invariants: bounded point count,
// finite coordinates, azimuth in [0, 2pi), range inside the configured limits.
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "hal/velodyne/data_packet_decoder.hpp"
#include "hal/velodyne/model_detector.hpp"
#include "hal/velodyne/position_packet.hpp"
#include "hal/velodyne/revolution_assembler.hpp"

namespace {

using namespace skyray::hal;

struct Decoders {
  VelodyneDataDecoder vlp16, hdl32e;
  Decoders() {
    LaserTable t;
    build_laser_table(VelodyneModel::kVlp16, default_vlp16_calibration(), t);
    vlp16.init(t, VelodyneDecoderConfig{});
    build_laser_table(VelodyneModel::kHdl32e, default_hdl32e_calibration(), t);
    hdl32e.init(t, VelodyneDecoderConfig{});
  }
};

void check(const VelodyneDataPacket& p) {
  if (p.num_points > kVelodyneMaxPointsPerPacket) std::abort();
  for (std::size_t i = 0; i < p.num_points; ++i) {
    const VelodynePoint& q = p.points[i];
    if (!std::isfinite(q.x_m) || !std::isfinite(q.y_m) || !std::isfinite(q.z_m)) std::abort();
    if (!(q.azimuth_rad >= 0.0f && q.azimuth_rad < 6.2832f)) std::abort();
    if (!(q.range_m > 0.0f && q.range_m < 1000.0f)) std::abort();
    if (!(q.time_s >= 0.0f && q.time_s < 2e-3f)) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Decoders d;
  static VelodyneDataPacket pkt;
  static VelodyneRevolutionAssembler<1000> assembler;
  assembler.reset();
  VelodyneModelDetector detector;
  double t = 0.0;
  for (std::size_t pos = 0; pos < size || pos == 0; pos += kVelodyneDataPacketBytes) {
    const std::size_t n = size - pos < kVelodyneDataPacketBytes ? size - pos : kVelodyneDataPacketBytes;
    detector.feed(data + pos, n);
    if (d.vlp16.decode(data + pos, n, pkt) != skyray::Status::kInvalidArgument) check(pkt);
    assembler.add(pkt, t);
    if (d.hdl32e.decode(data + pos, n, pkt) != skyray::Status::kInvalidArgument) check(pkt);
    assembler.add(pkt, t);
    t += 1e-3;
    VelodynePositionPacket pp;
    decode_velodyne_position_packet(data + pos, n < kVelodynePositionPacketBytes ? n : kVelodynePositionPacketBytes, pp);
    if (pp.nmea_length > kVelodyneNmeaMaxBytes || pp.nmea[pp.nmea_length] != '\0') std::abort();
    if (size == 0) break;
  }
  assembler.flush();
  if (assembler.frame_info().num_points > 1000) std::abort();
  return 0;
}
