// Velodyne HDL-32E / VLP-16 wire constants and the plain value types the
// decoders produce. Layout: docs/protocols.md section 2.1 (ros-velodyne
// rawdata.h, valgur/velodyne_decoder types.h).
#pragma once
#include <cstddef>
#include <cstdint>

namespace skyray::hal {

inline constexpr std::size_t kVelodyneDataPacketBytes = 1206;      ///< UDP payload of a data packet
inline constexpr std::size_t kVelodynePositionPacketBytes = 512;   ///< UDP payload of a position packet
inline constexpr std::uint16_t kVelodyneDataPort = 2368;
inline constexpr std::uint16_t kVelodynePositionPort = 8308;
inline constexpr std::size_t kVelodyneBlocksPerPacket = 12;
inline constexpr std::size_t kVelodyneBlockBytes = 100;
inline constexpr std::size_t kVelodyneChannelsPerBlock = 32;
inline constexpr std::size_t kVelodyneMaxPointsPerPacket = kVelodyneBlocksPerPacket * kVelodyneChannelsPerBlock;
/// Block flag: bytes FF EE on the wire, read little-endian (upper bank).
inline constexpr std::uint16_t kVelodyneUpperBankFlag = 0xEEFF;
inline constexpr std::uint16_t kVelodyneAzimuthUnitsPerTurn = 36000;  ///< 0.01 deg units
inline constexpr std::size_t kVelodyneTimestampOffset = 1200;
inline constexpr std::size_t kVelodyneReturnModeOffset = 1204;
inline constexpr std::size_t kVelodyneProductIdOffset = 1205;

enum class VelodyneModel : std::uint8_t { kUnknown = 0, kVlp16, kHdl32e };

/// Byte 1204 of a data packet (vdecoder PacketReturnMode).
enum class VelodyneReturnMode : std::uint8_t { kUnknown = 0, kStrongest = 0x37, kLast = 0x38, kDual = 0x39 };

/// Byte 1205 values (vdecoder PacketModelId). Informational only: the model is
/// never taken from this byte alone (see velodyne_model_detector.hpp).
inline constexpr std::uint8_t kVelodyneProductIdHdl32e = 0x21;
inline constexpr std::uint8_t kVelodyneProductIdVlp16 = 0x22;

/// What a point is in the return structure. In dual mode the sensor sends a
/// "last" block and a "strongest" block per firing; when both hold the same
/// raw distance only one point is kept and tagged kDualIdentical.
enum class VelodyneReturnKind : std::uint8_t {
  kStrongest = 0,      ///< single-return strongest mode
  kLast,               ///< single-return last mode
  kDualLast,           ///< dual mode, last return differing from strongest
  kDualStrongest,      ///< dual mode, strongest return differing from last
  kDualIdentical,      ///< dual mode, both returns the same
  kUnknown,
};

/// One decoded return, in the ROS sensor frame (x forward at azimuth 0,
/// y left, z up): Velodyne's own frame has y forward and azimuth clockwise,
/// so x_ros = y_vel and y_ros = -x_vel (ros-velodyne rawdata.cc convention).
struct VelodynePoint {
  float x_m = 0.0f;
  float y_m = 0.0f;
  float z_m = 0.0f;
  float range_m = 0.0f;       ///< corrected distance along the beam
  float azimuth_rad = 0.0f;   ///< interpolated firing azimuth, [0, 2pi), clockwise seen from above
  float time_s = 0.0f;        ///< firing time relative to the packet timestamp
  std::uint8_t intensity = 0;
  std::uint8_t laser_id = 0;  ///< laser index in the firing sequence (calibration row)
  std::uint8_t ring = 0;      ///< rank of the laser by elevation, 0 = lowest
  VelodyneReturnKind kind = VelodyneReturnKind::kUnknown;
};

/// Position / telemetry packet PPS field at 0xCA (vdecoder telemetry_packet.cpp).
enum class VelodynePpsStatus : std::uint8_t { kAbsent = 0, kSynchronizing = 1, kLocked = 2, kError = 3, kInvalid = 0xFF };

}  // namespace skyray::hal
