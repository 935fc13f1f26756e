#include "ports/report/map_outputs.hpp"

#include <algorithm>
#include <cmath>

namespace skyray::ports {

bool ReflectorsCsvWriter::open(const std::string& path) {
  f_ = std::fopen(path.c_str(), "w");
  if (f_ == nullptr) return false;
  std::fprintf(f_, "t,sat,east_m,north_m,up_m,delay_m,class,wall\n");
  return true;
}

void ReflectorsCsvWriter::write(double t_s, const EpochOutput& out) {
  if (f_ == nullptr) return;
  for (int i = 0; i < out.n; ++i) {
    const SatVerdict& v = out.sats[i];
    if (!v.has_delay) continue;
    char name[4];
    v.sat.to_rinex(name);
    const Eigen::Vector3d& o = v.reflector_offset_enu_m;
    std::fprintf(f_, "%.3f,%s,%.2f,%.2f,%.2f,%.3f,%s,%s\n", t_s, name, o.x(), o.y(), o.z(), v.delay_m,
                 sat_class_name(v.cls), v.extended_wall ? "extended" : "seen");
  }
}

void ReflectorsCsvWriter::close() {
  if (f_ != nullptr) std::fclose(f_);
  f_ = nullptr;
}

bool MapTopWriter::open(const std::string& path, double interval_s) {
  interval_s_ = interval_s;
  f_ = std::fopen(path.c_str(), "w");
  if (f_ == nullptr) return false;
  std::fprintf(f_, "t,east_m,north_m,top_m\n");
  return true;
}

void MapTopWriter::maybe_write(double t_s, const EpochOutput& out, const SlidingWindowMap& map) {
  if (f_ == nullptr || !out.ray_frame_valid) return;
  if (snapshots_ > 0 && t_s - last_t_s_ < interval_s_) return;
  last_t_s_ = t_s;
  ++snapshots_;
  const double v = map.params().voxel_size_m;
  const Eigen::Matrix3d r_enu_map = out.r_map_enu.transpose();
  cells_.clear();
  for (const VoxelSlot& s : map.grid().slots()) {
    if (s.key == kEmptyVoxelWord || VoxelGrid::effective_count(s) == 0) continue;
    const VoxelKey k = unpack_voxel_key(s.key);
    const Eigen::Vector3d c_map((k.x + 0.5) * v, (k.y + 0.5) * v, (k.z + 0.5) * v);
    const Eigen::Vector3d e = r_enu_map * (c_map - out.antenna_map_m);
    // 1 m columns, packed as one key so that a sort groups them.
    const long long ix = std::llround(std::floor(e.x())), iy = std::llround(std::floor(e.y()));
    cells_.emplace_back((ix + (1LL << 20)) << 21 | (iy + (1LL << 20)), static_cast<float>(e.z()));
  }
  std::sort(cells_.begin(), cells_.end());
  for (std::size_t i = 0; i < cells_.size();) {
    std::size_t j = i;
    float top = cells_[i].second;
    while (j < cells_.size() && cells_[j].first == cells_[i].first) top = std::max(top, cells_[j++].second);
    const long long ix = (cells_[i].first >> 21) - (1LL << 20), iy = (cells_[i].first & ((1LL << 21) - 1)) - (1LL << 20);
    std::fprintf(f_, "%.3f,%.1f,%.1f,%.2f\n", t_s, static_cast<double>(ix) + 0.5, static_cast<double>(iy) + 0.5, top);
    i = j;
  }
}

void MapTopWriter::close() {
  if (f_ != nullptr) std::fclose(f_);
  f_ = nullptr;
}

}  // namespace skyray::ports
