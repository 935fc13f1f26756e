// Decoder of one Velodyne HDL-32E / VLP-16 data packet (the 1206-byte UDP
// payload, docs/protocols.md 2.1-2.3). A packet arrives whole (one UDP
// datagram), so this is a per-datagram function, not a byte-stream framer.
#pragma once
#include <cstddef>
#include <cstdint>

#include "core/common/status.hpp"
#include "hal/velodyne/laser_calibration.hpp"
#include "hal/velodyne/velodyne_types.hpp"

namespace skyray::hal {

struct VelodyneDecoderConfig {
  float min_range_m = 0.0f;    ///< keep ranges strictly above this (0 means "no return" anyway)
  float max_range_m = 1000.0f; ///< keep ranges strictly below this
};

/// Everything one data packet carries, points already in metres.
struct VelodyneDataPacket {
  std::uint32_t timestamp_us_of_hour = 0;   ///< bytes 1200..1203: first firing, us since top of hour
  VelodyneReturnMode return_mode = VelodyneReturnMode::kUnknown;
  std::uint8_t product_id = 0;              ///< byte 1205, as sent (not trusted for the model)
  std::uint16_t first_azimuth_cdeg = 0;     ///< azimuth of block 0, 0.01 deg
  std::uint16_t last_azimuth_cdeg = 0;      ///< azimuth of block 11, 0.01 deg
  std::uint16_t valid_blocks = 0;           ///< blocks decoded before the first bad flag
  std::uint16_t num_points = 0;
  std::uint16_t dropped_by_range = 0;       ///< non-zero returns outside [min, max] range
  VelodynePoint points[kVelodyneMaxPointsPerPacket];
};

class VelodyneDataDecoder {
 public:
  /// Init (may fail): the table must have been built for the sensor model.
  Status init(const LaserTable& table, const VelodyneDecoderConfig& config);

  /// Decode one UDP payload. kMalformed if the size is not 1206 bytes or the
  /// first block flag is wrong; a bad flag further in keeps the blocks before
  /// it (valid_blocks says how many) and returns kMalformed. kUnsupported if
  /// the return-mode byte is not 0x37/0x38/0x39.
  Status decode(const std::uint8_t* payload, std::size_t size, VelodyneDataPacket& out) const;

  const LaserTable& table() const { return table_; }

 private:
  LaserTable table_;
  VelodyneDecoderConfig config_;
  bool ready_ = false;
};

/// Block flags, azimuths and return mode only, for model detection and
/// framing without decoding points. Returns false if the payload is not a
/// well-formed data packet (size, flags, azimuth range).
struct VelodyneBlockHeaders {
  std::uint16_t azimuth_cdeg[kVelodyneBlocksPerPacket] = {};
  std::uint32_t timestamp_us_of_hour = 0;
  VelodyneReturnMode return_mode = VelodyneReturnMode::kUnknown;
  std::uint8_t product_id = 0;
};
bool read_velodyne_block_headers(const std::uint8_t* payload, std::size_t size, VelodyneBlockHeaders& out);

}  // namespace skyray::hal
