#include "hal/velodyne/data_packet_decoder.hpp"

#include <cmath>

#include "hal/common/byte_reader.hpp"
#include "hal/velodyne/firing_timing.hpp"

namespace skyray::hal {
namespace {

constexpr float kCdegToRad = 0.00017453292519943295f;  // 0.01 deg in rad
constexpr float kTwoPi = 6.283185307179586f;
// A block-to-block azimuth step above this is not rotation (5..20 Hz gives at
// most ~0.8 deg per VLP-16 block): treat it as a jump and reuse the last rate.
constexpr std::uint16_t kMaxPlausibleStepCdeg = 500;

VelodyneReturnMode parse_return_mode(std::uint8_t b) {
  switch (b) {
    case 0x37: return VelodyneReturnMode::kStrongest;
    case 0x38: return VelodyneReturnMode::kLast;
    case 0x39: return VelodyneReturnMode::kDual;
    default: return VelodyneReturnMode::kUnknown;
  }
}

std::uint16_t azimuth_step_cdeg(std::uint16_t from, std::uint16_t to) {
  return static_cast<std::uint16_t>((kVelodyneAzimuthUnitsPerTurn + static_cast<unsigned>(to) - from) %
                                    kVelodyneAzimuthUnitsPerTurn);
}

}  // namespace

bool read_velodyne_block_headers(const std::uint8_t* payload, std::size_t size, VelodyneBlockHeaders& out) {
  if (payload == nullptr || size != kVelodyneDataPacketBytes) return false;
  ByteReader r(payload, size, Endian::kLittle);
  for (std::size_t b = 0; b < kVelodyneBlocksPerPacket; ++b) {
    r.seek(b * kVelodyneBlockBytes);
    if (r.u16() != kVelodyneUpperBankFlag) return false;
    const std::uint16_t az = r.u16();
    if (az >= kVelodyneAzimuthUnitsPerTurn) return false;
    out.azimuth_cdeg[b] = az;
  }
  r.seek(kVelodyneTimestampOffset);
  out.timestamp_us_of_hour = r.u32();
  out.return_mode = parse_return_mode(r.u8());
  out.product_id = r.u8();
  return r.ok();
}

Status VelodyneDataDecoder::init(const LaserTable& table, const VelodyneDecoderConfig& config) {
  ready_ = false;
  if (table.model == VelodyneModel::kUnknown) return Status::kInvalidArgument;
  if (!(config.min_range_m >= 0.0f) || !(config.max_range_m > config.min_range_m)) return Status::kInvalidArgument;
  table_ = table;
  config_ = config;
  ready_ = true;
  return Status::kOk;
}

Status VelodyneDataDecoder::decode(const std::uint8_t* payload, std::size_t size, VelodyneDataPacket& out) const {
  out.num_points = 0;
  out.valid_blocks = 0;
  out.dropped_by_range = 0;
  if (!ready_) return Status::kInvalidArgument;
  if (payload == nullptr || size != kVelodyneDataPacketBytes) return Status::kMalformed;

  ByteReader r(payload, size, Endian::kLittle);
  r.seek(kVelodyneTimestampOffset);
  out.timestamp_us_of_hour = r.u32();
  out.return_mode = parse_return_mode(r.u8());
  out.product_id = r.u8();
  if (out.return_mode == VelodyneReturnMode::kUnknown) return Status::kUnsupported;
  const bool dual = out.return_mode == VelodyneReturnMode::kDual;

  // Pass 1: flags and azimuths. Stop at the first bad flag (ros-velodyne and
  // vdecoder drop the rest of the packet there).
  std::uint16_t az[kVelodyneBlocksPerPacket] = {};
  std::size_t blocks = 0;
  for (; blocks < kVelodyneBlocksPerPacket; ++blocks) {
    r.seek(blocks * kVelodyneBlockBytes);
    const std::uint16_t flag = r.u16();
    const std::uint16_t a = r.u16();
    if (flag != kVelodyneUpperBankFlag || a >= kVelodyneAzimuthUnitsPerTurn) break;
    az[blocks] = a;
  }
  // In dual mode a block is only usable with its partner.
  if (dual) blocks -= blocks % 2;
  out.valid_blocks = static_cast<std::uint16_t>(blocks);
  if (blocks == 0) return Status::kMalformed;
  out.first_azimuth_cdeg = az[0];
  out.last_azimuth_cdeg = az[blocks - 1];

  // Rotation rate per firing block: step to the next firing block's azimuth
  // (ros-velodyne rule), but with dual pairs treated as one firing (their two
  // blocks share an azimuth, docs/protocols.md 2.3); the last firing block
  // reuses the previous step. Implausible steps fall back on the previous one.
  const std::size_t stride = dual ? 2 : 1;
  const std::size_t firings = blocks / stride;
  const double block_us = block_duration_us(table_.model);
  float rate_rad_per_us[kVelodyneBlocksPerPacket] = {};
  float last_rate = 0.0f;
  bool have_rate = false;
  for (std::size_t f = 0; f + 1 < firings; ++f) {
    const std::uint16_t step = azimuth_step_cdeg(az[f * stride], az[(f + 1) * stride]);
    if (step <= kMaxPlausibleStepCdeg) {
      last_rate = static_cast<float>(static_cast<double>(step) * kCdegToRad / block_us);
      have_rate = true;
    }
    rate_rad_per_us[f] = last_rate;
  }
  if (firings >= 1) rate_rad_per_us[firings - 1] = last_rate;
  if (have_rate) {
    // Firing blocks before the first plausible step take the first known rate.
    float first_rate = 0.0f;
    for (std::size_t f = 0; f < firings && first_rate == 0.0f; ++f) first_rate = rate_rad_per_us[f];
    for (std::size_t f = 0; f < firings && rate_rad_per_us[f] == 0.0f; ++f) rate_rad_per_us[f] = first_rate;
  }

  const std::size_t lasers = table_.num_lasers;
  const float res = table_.distance_resolution_m;
  std::uint16_t n = 0;
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t f = b / stride;
    const bool strongest_of_pair = dual && (b % 2 == 1);
    const float block_az = static_cast<float>(az[f * stride]) * kCdegToRad;
    const float rate = rate_rad_per_us[f];
    const std::size_t base = b * kVelodyneBlockBytes + 4;
    const std::size_t partner_base = dual ? ((b ^ 1u) * kVelodyneBlockBytes + 4) : base;
    // sin/cos of the block azimuth once; per point a short Taylor rotation
    // by the small in-block increment (< 1 deg, error < 1e-9).
    const float cb = std::cos(block_az);
    const float sb = std::sin(block_az);
    for (std::size_t j = 0; j < kVelodyneChannelsPerBlock; ++j) {
      r.seek(base + 3 * j);
      const std::uint16_t raw = r.u16();
      const std::uint8_t intensity = r.u8();
      if (raw == 0) continue;
      VelodyneReturnKind kind;
      if (dual) {
        r.seek(partner_base + 3 * j);
        const std::uint16_t other = r.u16();
        if (strongest_of_pair && other == raw) continue;  // duplicate of the last return
        kind = other == raw ? VelodyneReturnKind::kDualIdentical
               : strongest_of_pair ? VelodyneReturnKind::kDualStrongest
                                   : VelodyneReturnKind::kDualLast;
      } else {
        kind = out.return_mode == VelodyneReturnMode::kLast ? VelodyneReturnKind::kLast : VelodyneReturnKind::kStrongest;
      }
      const std::size_t laser = j % lasers;
      float range = static_cast<float>(raw) * res + table_.dist_correction_m[laser];
      if (!(range > config_.min_range_m && range < config_.max_range_m)) {
        ++out.dropped_by_range;
        continue;
      }
      const double t_in_block_us = point_offset_in_block_us(table_.model, j);
      const float d_az = static_cast<float>(t_in_block_us) * rate - table_.rot_correction_rad[laser];
      const float d2 = d_az * d_az;
      const float cd = 1.0f - 0.5f * d2 + d2 * d2 * (1.0f / 24.0f);
      const float sd = d_az * (1.0f - d2 * (1.0f / 6.0f));
      const float cos_a = cb * cd - sb * sd;
      const float sin_a = sb * cd + cb * sd;
      float azimuth = block_az + d_az;
      if (azimuth >= kTwoPi) azimuth -= kTwoPi;
      if (azimuth < 0.0f) azimuth += kTwoPi;

      // ros-velodyne rawdata.cc geometry with the beam-origin offsets, then
      // rotated to ROS axes (x = y_vel, y = -x_vel).
      const float cv = table_.cos_vert[laser];
      const float sv = table_.sin_vert[laser];
      const float voff = table_.vert_offset_m[laser];
      const float hoff = table_.horiz_offset_m[laser];
      const float xy = range * cv - voff * sv;
      const float x_vel = xy * sin_a - hoff * cos_a;
      const float y_vel = xy * cos_a + hoff * sin_a;
      VelodynePoint& p = out.points[n++];
      p.x_m = y_vel;
      p.y_m = -x_vel;
      p.z_m = range * sv + voff * cv;
      p.range_m = range;
      p.azimuth_rad = azimuth;
      p.time_s = static_cast<float>(point_time_offset_us(table_.model, b, j, dual) * 1e-6);
      p.intensity = intensity;
      p.laser_id = static_cast<std::uint8_t>(laser);
      p.ring = table_.ring[laser];
      p.kind = kind;
    }
  }
  out.num_points = n;
  return blocks == kVelodyneBlocksPerPacket ? Status::kOk : Status::kMalformed;
}

}  // namespace skyray::hal
