// Per-laser geometry of a Velodyne sensor, read from a fixed struct (a ports/
// YAML reader fills it from a ROS-velodyne calibration file; the defaults
// below are the factory values of VLP16db.yaml / 32db.yaml, docs/protocols.md 2.2).
#pragma once
#include <cstddef>
#include <cstdint>

#include "core/common/status.hpp"
#include "hal/velodyne/velodyne_types.hpp"

namespace skyray::hal {

inline constexpr std::size_t kVelodyneMaxLasers = 32;

struct LaserCorrection {
  float vert_correction_rad = 0.0f;   ///< elevation of the beam
  float rot_correction_rad = 0.0f;    ///< azimuth offset, subtracted from the firing azimuth
  float dist_correction_m = 0.0f;     ///< added to every non-zero range
  float vert_offset_m = 0.0f;         ///< beam origin height offset
  float horiz_offset_m = 0.0f;        ///< beam origin lateral offset
};

struct LaserCalibration {
  std::uint8_t num_lasers = 0;                 ///< 16 (VLP-16) or 32 (HDL-32E)
  float distance_resolution_m = 0.002f;        ///< 2 mm for both sensors
  LaserCorrection lasers[kVelodyneMaxLasers];
};

/// Factory calibration of the VLP-16: elevations -15,+1,-13,+3,...,+15 deg
/// alternating (VLP-16 manual 63-9243, ros-velodyne VLP16db.yaml).
LaserCalibration default_vlp16_calibration();
/// Factory calibration of the HDL-32E: even ids -30.67 deg up in 1.333 deg
/// steps, odd ids -9.33..+10.67 deg (ros-velodyne 32db.yaml).
LaserCalibration default_hdl32e_calibration();

/// Precomputed per-laser terms the decoder needs on its hot path.
struct LaserTable {
  VelodyneModel model = VelodyneModel::kUnknown;
  std::uint8_t num_lasers = 0;
  float distance_resolution_m = 0.002f;
  float cos_vert[kVelodyneMaxLasers] = {};
  float sin_vert[kVelodyneMaxLasers] = {};
  float rot_correction_rad[kVelodyneMaxLasers] = {};
  float dist_correction_m[kVelodyneMaxLasers] = {};
  float vert_offset_m[kVelodyneMaxLasers] = {};
  float horiz_offset_m[kVelodyneMaxLasers] = {};
  std::uint8_t ring[kVelodyneMaxLasers] = {};   ///< rank by elevation, 0 = lowest
};

/// Validate a calibration against a model (16 lasers for VLP-16, 32 for
/// HDL-32E, finite values, resolution in (0, 1 cm]) and precompute the table.
Status build_laser_table(VelodyneModel model, const LaserCalibration& calibration, LaserTable& out);

}  // namespace skyray::hal
