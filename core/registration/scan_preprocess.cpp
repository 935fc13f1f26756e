#include "core/registration/scan_preprocess.hpp"

#include <cmath>

#include "core/map/voxel_key.hpp"

namespace skyray {

bool FrameDownsampler::init(Span<DownsampleEntry> table) {
  const std::size_t n = table.size();
  if (n < 64 || (n & (n - 1)) != 0) return false;
  table_ = table;
  mask_ = static_cast<std::uint32_t>(n - 1);
  for (DownsampleEntry& e : table_) e = DownsampleEntry();
  stamp_ = 0;
  return true;
}

std::uint32_t FrameDownsampler::run(Span<const LidarPoint> points, double voxel_m, double min_range_m,
                                    double max_range_m, Span<std::uint32_t> out_idx) {
  if (++stamp_ == 0) {  // wrapped: stale stamps could alias, clear once
    for (DownsampleEntry& e : table_) e = DownsampleEntry();
    stamp_ = 1;
  }
  const double inv = 1.0 / voxel_m;
  const double rmin2 = min_range_m * min_range_m, rmax2 = max_range_m * max_range_m;
  // Keep the table at most half full so probes stay short.
  const std::size_t cap = out_idx.size() < table_.size() / 2 ? out_idx.size() : table_.size() / 2;
  std::uint32_t kept = 0;
  for (std::size_t i = 0; i < points.size() && kept < cap; ++i) {
    const LidarPoint& p = points[i];
    const double x = p.x_m, y = p.y_m, z = p.z_m;
    const double r2 = x * x + y * y + z * z;
    if (!(r2 >= rmin2 && r2 <= rmax2)) continue;  // also drops NaN
    const VoxelKey k{fast_floor(x * inv), fast_floor(y * inv), fast_floor(z * inv)};
    const std::uint64_t key = pack_voxel_key(k);
    std::uint32_t s = static_cast<std::uint32_t>(hash_voxel_word(key)) & mask_;
    while (true) {
      DownsampleEntry& e = table_[s];
      if (e.stamp != stamp_) {
        e.key = key;
        e.stamp = stamp_;
        out_idx[kept++] = static_cast<std::uint32_t>(i);
        break;
      }
      if (e.key == key) break;
      s = (s + 1) & mask_;
    }
  }
  return kept;
}

Eigen::Vector3d deskew_point(const LidarPoint& p, double dt_s, const SweepMotion& m) {
  const Eigen::Vector3d v(p.x_m, p.y_m, p.z_m);
  const Eigen::Vector3d phi = m.omega_rad_s * dt_s;
  const double th = phi.norm();
  Eigen::Vector3d r;
  if (th < 1e-9) {
    r = v + phi.cross(v);
  } else {  // Rodrigues
    const Eigen::Vector3d a = phi / th;
    const double c = std::cos(th), s = std::sin(th);
    r = v * c + a.cross(v) * s + a * (a.dot(v) * (1.0 - c));
  }
  return r + m.velocity_m_s * dt_s;
}

}  // namespace skyray
