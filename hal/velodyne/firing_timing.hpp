// Firing time of each data point relative to the packet timestamp.
// VLP-16 (manual 63-9243 Rev E p.50, as quoted by valgur/velodyne_decoder
// buildTimings): firing 2.304 us, 16-laser cycle 55.296 us, two cycles per
// block, so point (block i, index j) fires at 55.296 (2i + j/16) + 2.304 (j%16) us.
// HDL-32E (app note 63-9277 Rev D, as quoted by valgur/velodyne_decoder):
// firing 1.152 us, cycle 46.080 us, one cycle per block: 46.080 i + 1.152 j us.
// ros-velodyne fires HDL-32E lasers in pairs (1.152 (j/2)); we follow the
// datasheet-cited single-firing rule and note the disagreement in
// docs/hal-sensors.md. In dual-return mode blocks 2k and 2k+1 are the same
// firing, so the block index used for timing is the pair index k.
#pragma once
#include <cstddef>

#include "hal/velodyne/velodyne_types.hpp"

namespace skyray::hal {

inline constexpr double kVlp16FiringUs = 2.304;
inline constexpr double kVlp16CycleUs = 55.296;
inline constexpr double kVlp16BlockUs = 2.0 * kVlp16CycleUs;  ///< 110.592 us
inline constexpr double kHdl32eFiringUs = 1.152;
inline constexpr double kHdl32eCycleUs = 46.080;
inline constexpr double kHdl32eBlockUs = kHdl32eCycleUs;

/// Duration one block (one firing column set) covers, in microseconds.
constexpr double block_duration_us(VelodyneModel model) {
  return model == VelodyneModel::kVlp16 ? kVlp16BlockUs : model == VelodyneModel::kHdl32e ? kHdl32eBlockUs : 0.0;
}

/// Time from the start of firing block `firing_block` (0..11 in single mode,
/// 0..5 in dual mode) to the firing of data index j (0..31), in microseconds.
constexpr double point_offset_in_block_us(VelodyneModel model, std::size_t j) {
  return model == VelodyneModel::kVlp16
             ? kVlp16CycleUs * static_cast<double>(j / 16) + kVlp16FiringUs * static_cast<double>(j % 16)
             : kHdl32eFiringUs * static_cast<double>(j);
}

/// Time of point (block i, index j) since the packet timestamp, microseconds.
constexpr double point_time_offset_us(VelodyneModel model, std::size_t block, std::size_t j, bool dual) {
  const std::size_t firing_block = dual ? block / 2 : block;
  return block_duration_us(model) * static_cast<double>(firing_block) + point_offset_in_block_us(model, j);
}

}  // namespace skyray::hal
