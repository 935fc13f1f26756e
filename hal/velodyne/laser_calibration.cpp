#include "hal/velodyne/laser_calibration.hpp"

#include <cmath>

namespace skyray::hal {
namespace {

constexpr float kDegToRad = 0.017453292519943295f;

}  // namespace

LaserCalibration default_vlp16_calibration() {
  LaserCalibration c;
  c.num_lasers = 16;
  c.distance_resolution_m = 0.002f;
  for (std::uint8_t id = 0; id < 16; ++id) {
    // Even ids: -15 + id deg; odd ids: +1 + (id - 1) deg (VLP16db.yaml).
    const int elevation_deg = (id % 2 == 0) ? -15 + id : id;
    c.lasers[id].vert_correction_rad = static_cast<float>(elevation_deg) * kDegToRad;
  }
  return c;
}

LaserCalibration default_hdl32e_calibration() {
  LaserCalibration c;
  c.num_lasers = 32;
  c.distance_resolution_m = 0.002f;
  for (std::uint8_t id = 0; id < 32; ++id) {
    // 32db.yaml: id 2k at -30.67 + 1.333 k deg, id 2k+1 at -9.33 + 1.333 k deg.
    const double k = static_cast<double>(id / 2);
    const double elevation_deg = (id % 2 == 0 ? -30.67 : -9.33) + k * (4.0 / 3.0);
    c.lasers[id].vert_correction_rad = static_cast<float>(elevation_deg * 0.017453292519943295);
  }
  return c;
}

Status build_laser_table(VelodyneModel model, const LaserCalibration& calibration, LaserTable& out) {
  const std::uint8_t expected = model == VelodyneModel::kVlp16 ? 16 : model == VelodyneModel::kHdl32e ? 32 : 0;
  if (expected == 0) return Status::kUnsupported;
  if (calibration.num_lasers != expected) return Status::kInvalidArgument;
  if (!(calibration.distance_resolution_m > 0.0f && calibration.distance_resolution_m <= 0.01f)) {
    return Status::kInvalidArgument;
  }
  LaserTable t;
  t.model = model;
  t.num_lasers = expected;
  t.distance_resolution_m = calibration.distance_resolution_m;
  for (std::uint8_t i = 0; i < expected; ++i) {
    const LaserCorrection& l = calibration.lasers[i];
    if (!std::isfinite(l.vert_correction_rad) || !std::isfinite(l.rot_correction_rad) ||
        !std::isfinite(l.dist_correction_m) || !std::isfinite(l.vert_offset_m) ||
        !std::isfinite(l.horiz_offset_m) || std::fabs(l.vert_correction_rad) > 1.6f) {
      return Status::kInvalidArgument;
    }
    t.cos_vert[i] = std::cos(l.vert_correction_rad);
    t.sin_vert[i] = std::sin(l.vert_correction_rad);
    t.rot_correction_rad[i] = l.rot_correction_rad;
    t.dist_correction_m[i] = l.dist_correction_m;
    t.vert_offset_m[i] = l.vert_offset_m;
    t.horiz_offset_m[i] = l.horiz_offset_m;
  }
  // Ring = number of lasers strictly below (ties broken by id), so the ring
  // order is the elevation order whatever the firing order.
  for (std::uint8_t i = 0; i < expected; ++i) {
    std::uint8_t rank = 0;
    for (std::uint8_t j = 0; j < expected; ++j) {
      const float ej = calibration.lasers[j].vert_correction_rad;
      const float ei = calibration.lasers[i].vert_correction_rad;
      if (ej < ei || (ej == ei && j < i)) ++rank;
    }
    t.ring[i] = rank;
  }
  out = t;
  return Status::kOk;
}

}  // namespace skyray::hal
