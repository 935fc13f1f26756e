// Per-sweep preprocessing of the registration: range crop, voxel downsampling
// (first point per voxel, KISS-ICP style) and motion compensation with each
// point's own firing time (a Velodyne sweep takes 0.1 s; at 10 m/s the last
// points are 1 m from where a rigid sweep would put them).
#pragma once
#include <Eigen/Core>
#include <cstdint>

#include "core/common/span.hpp"
#include "core/map/lidar_frame.hpp"
#include "core/map/sweep_motion.hpp"

namespace skyray {

struct DownsampleEntry {
  std::uint64_t key = 0;
  std::uint32_t stamp = 0;  ///< call number that wrote it (no clearing between calls)
  std::uint32_t pad = 0;
};

/// Voxel filter over caller-owned scratch (power of two, >= 2x the points).
class FrameDownsampler {
 public:
  bool init(Span<DownsampleEntry> table);
  /// Writes the indices of the kept points (first per voxel of edge voxel_m,
  /// among points with min_range <= |p| <= max_range) into out_idx; returns how many.
  std::uint32_t run(Span<const LidarPoint> points, double voxel_m, double min_range_m, double max_range_m,
                    Span<std::uint32_t> out_idx);

 private:
  Span<DownsampleEntry> table_;
  std::uint32_t mask_ = 0;
  std::uint32_t stamp_ = 0;
};

/// Point fired dt_s after the sweep start, expressed in the LiDAR frame at the
/// start: p0 = Exp(omega dt) p + v dt, exactly (Rodrigues). The registration's
/// motion: angular rate from the AHRS, constant-velocity translation.
Eigen::Vector3d deskew_point(const LidarPoint& p, double dt_s, const SweepMotion& m);

}  // namespace skyray
