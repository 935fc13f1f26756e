#include "core/registration/plane_voxel_map.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "core/map/voxel_key.hpp"

namespace skyray {
namespace {

constexpr std::uint64_t kFree = ~std::uint64_t{0};

std::int32_t floor_div(std::int32_t a, std::int32_t b) {
  const std::int32_t q = a / b;
  return (a % b != 0 && (a < 0)) ? q - 1 : q;
}

std::int32_t round_cm(double m) { return fast_round(m * 100.0); }

}  // namespace

std::int32_t PlaneVoxelMap::voxel_index(double c_m) const { return fast_floor(c_m * inv_voxel_); }

Status PlaneVoxelMap::init(const PlaneMapParams& params, const PlaneMapStorageView& storage) {
  const std::size_t n = storage.slots.size();
  if (n < 64 || (n & (n - 1)) != 0 || storage.frames.empty() || storage.points_per_frame == 0 ||
      storage.points.size() < storage.frames.size() * storage.points_per_frame)
    return Status::kInvalidArgument;
  if (!(params.voxel_size_m >= 0.1 && params.voxel_size_m <= 5.0) || params.max_probe == 0 ||
      !(params.max_load > 0.0 && params.max_load < 1.0))
    return Status::kInvalidArgument;
  params_ = params;
  st_ = storage;
  mask_ = static_cast<std::uint32_t>(n - 1);
  voxel_cm_ = fast_round(params.voxel_size_m * 100.0);
  inv_voxel_ = 100.0 / voxel_cm_;
  clear();
  return Status::kOk;
}

void PlaneVoxelMap::clear() {
  for (PlaneVoxel& v : st_.slots) v = PlaneVoxel();
  n_frames_ = head_ = occupied_ = 0;
  refused_ = 0;
  next_seq_ = 1;
}

PlaneVoxel* PlaneVoxelMap::find(std::uint64_t key) {
  std::uint32_t i = static_cast<std::uint32_t>(hash_voxel_word(key)) & mask_;
  for (std::uint32_t probe = 0; probe <= params_.max_probe; ++probe, i = (i + 1) & mask_) {
    PlaneVoxel& s = st_.slots[i];
    if (s.key == key) return &s;
    if (s.key == kFree) return nullptr;
  }
  return nullptr;
}

PlaneVoxel* PlaneVoxelMap::find_or_add(std::uint64_t key) {
  std::uint32_t i = static_cast<std::uint32_t>(hash_voxel_word(key)) & mask_;
  for (std::uint32_t probe = 0; probe <= params_.max_probe; ++probe, i = (i + 1) & mask_) {
    PlaneVoxel& s = st_.slots[i];
    if (s.key == key) return &s;
    if (s.key == kFree) {
      if (static_cast<double>(occupied_ + 1) > params_.max_load * static_cast<double>(mask_ + 1)) return nullptr;
      s = PlaneVoxel();
      s.key = key;
      ++occupied_;
      return &s;
    }
  }
  return nullptr;
}

void PlaneVoxelMap::erase(PlaneVoxel* slot) {
  // Backward-shift deletion: pull later members of the probe run into the hole
  // when that does not move them before their home slot.
  std::uint32_t hole = static_cast<std::uint32_t>(slot - st_.slots.data());
  std::uint32_t j = hole;
  for (std::uint32_t step = 0; step <= mask_; ++step) {
    j = (j + 1) & mask_;
    PlaneVoxel& s = st_.slots[j];
    if (s.key == kFree) break;
    const std::uint32_t home = static_cast<std::uint32_t>(hash_voxel_word(s.key)) & mask_;
    // s may move to the hole when home is not cyclically in (hole, j].
    const std::uint32_t d_home = (j - home) & mask_, d_hole = (j - hole) & mask_;
    if (d_home >= d_hole) {
      st_.slots[hole] = s;
      hole = j;
    }
  }
  st_.slots[hole] = PlaneVoxel();
  --occupied_;
}

bool PlaneVoxelMap::add_point(const MapPointCm& p, int sign, std::uint32_t seq) {
  const VoxelKey k{floor_div(p.x, voxel_cm_), floor_div(p.y, voxel_cm_), floor_div(p.z, voxel_cm_)};
  if (!voxel_key_in_range(k)) return false;
  const std::uint64_t key = pack_voxel_key(k);
  PlaneVoxel* v = sign > 0 ? find_or_add(key) : find(key);
  if (v == nullptr) return false;
  const std::int64_t l[3] = {p.x - k.x * voxel_cm_, p.y - k.y * voxel_cm_, p.z - k.z * voxel_cm_};
  v->count = sign > 0 ? v->count + 1 : v->count - 1;
  if (sign > 0 && v->last_insert_seq != seq) {
    v->last_insert_seq = seq;
    ++v->frames_seen;
  } else if (sign < 0 && v->last_evict_seq != seq) {
    v->last_evict_seq = seq;
    --v->frames_seen;
  }
  for (int a = 0; a < 3; ++a) v->sum_cm[a] += sign * l[a];
  v->sum_sq_cm2[0] += sign * l[0] * l[0];
  v->sum_sq_cm2[1] += sign * l[0] * l[1];
  v->sum_sq_cm2[2] += sign * l[0] * l[2];
  v->sum_sq_cm2[3] += sign * l[1] * l[1];
  v->sum_sq_cm2[4] += sign * l[1] * l[2];
  v->sum_sq_cm2[5] += sign * l[2] * l[2];
  v->plane_state = 0;
  if (v->count == 0) erase(v);
  return true;
}

void PlaneVoxelMap::evict_oldest() {
  if (n_frames_ == 0) return;
  const PlaneMapFrame& f = st_.frames[head_];
  for (std::uint32_t i = 0; i < f.count; ++i) add_point(st_.points[f.first + i], -1, f.seq);
  st_.frames[head_] = PlaneMapFrame();
  head_ = (head_ + 1) % static_cast<std::uint32_t>(st_.frames.size());
  --n_frames_;
}

Status PlaneVoxelMap::insert_frame(Span<const Eigen::Vector3d> points_map_m) {
  const auto ring = static_cast<std::uint32_t>(st_.frames.size());
  if (n_frames_ == ring) evict_oldest();
  const std::uint32_t idx = (head_ + n_frames_) % ring;
  PlaneMapFrame& f = st_.frames[idx];
  f.first = idx * st_.points_per_frame;
  f.count = 0;
  f.seq = next_seq_++;
  ++n_frames_;
  Status status = Status::kOk;
  for (const Eigen::Vector3d& p : points_map_m) {
    if (!(std::fabs(p.x()) < 2e7 && std::fabs(p.y()) < 2e7 && std::fabs(p.z()) < 2e7)) continue;  // NaN too
    if (f.count == st_.points_per_frame) {
      status = Status::kCapacityExceeded;
      ++refused_;
      continue;
    }
    const MapPointCm q{round_cm(p.x()), round_cm(p.y()), round_cm(p.z())};
    if (!add_point(q, +1, f.seq)) {
      status = Status::kCapacityExceeded;
      ++refused_;
      continue;
    }
    st_.points[f.first + f.count++] = q;
  }
  return status;
}

bool PlaneVoxelMap::fit(PlaneVoxel* v) {
  if (v->plane_state != 0) return v->plane_state == 1;
  v->plane_state = 2;
  if (v->count < params_.min_plane_points) return false;
  const double n = v->count;
  auto d = [](std::int64_t x) { return static_cast<double>(x); };
  const double m[3] = {d(v->sum_cm[0]) / n, d(v->sum_cm[1]) / n, d(v->sum_cm[2]) / n};
  const std::int64_t* q = v->sum_sq_cm2;
  Eigen::Matrix3d c;
  c(0, 0) = d(q[0]) / n - m[0] * m[0];
  c(0, 1) = c(1, 0) = d(q[1]) / n - m[0] * m[1];
  c(0, 2) = c(2, 0) = d(q[2]) / n - m[0] * m[2];
  c(1, 1) = d(q[3]) / n - m[1] * m[1];
  c(1, 2) = c(2, 1) = d(q[4]) / n - m[1] * m[2];
  c(2, 2) = d(q[5]) / n - m[2] * m[2];
  c *= 1e-4;  // cm^2 -> m^2
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(c);
  const Eigen::Vector3d ev = es.eigenvalues();  // ascending
  const double extent2 = params_.min_plane_extent_m * params_.min_plane_extent_m;
  if (!(ev(1) > extent2) || !(ev(0) < params_.max_planarity * ev(1))) return false;
  const VoxelKey k = unpack_voxel_key(v->key);
  const Eigen::Vector3d nrm = es.eigenvectors().col(0).normalized();
  for (int a = 0; a < 3; ++a) {
    const std::int32_t corner = (a == 0 ? k.x : a == 1 ? k.y : k.z) * voxel_cm_;
    v->mean_m[a] = static_cast<float>((corner + m[a]) * 0.01);
    v->normal[a] = static_cast<float>(nrm(a));
  }
  v->plane_state = 1;
  return true;
}

bool PlaneVoxelMap::plane_at(std::int32_t ix, std::int32_t iy, std::int32_t iz, VoxelPlane* out) {
  const VoxelKey k{ix, iy, iz};
  if (!voxel_key_in_range(k)) return false;
  PlaneVoxel* v = find(pack_voxel_key(k));
  const std::uint32_t need = params_.min_plane_frames < n_frames_ ? params_.min_plane_frames : n_frames_;
  if (v == nullptr || v->frames_seen < need || !fit(v)) return false;
  out->mean_m = Eigen::Vector3d(v->mean_m[0], v->mean_m[1], v->mean_m[2]);
  out->normal = Eigen::Vector3d(v->normal[0], v->normal[1], v->normal[2]);
  return true;
}

bool PlaneVoxelMap::nearest_plane(const Eigen::Vector3d& p_m, double max_dist_m, VoxelPlane* out) {
  // The 2x2x2 block of voxels nearest the point: the voxel mean closest to p
  // wins (a plane spanning a voxel border is found from either side).
  const std::int32_t bx = fast_floor(p_m.x() * inv_voxel_ - 0.5);
  const std::int32_t by = fast_floor(p_m.y() * inv_voxel_ - 0.5);
  const std::int32_t bz = fast_floor(p_m.z() * inv_voxel_ - 0.5);
  double best = max_dist_m * max_dist_m;
  bool found = false;
  for (int i = 0; i < 8; ++i) {
    VoxelPlane pl;
    if (!plane_at(bx + (i & 1), by + ((i >> 1) & 1), bz + ((i >> 2) & 1), &pl)) continue;
    const double d2 = (pl.mean_m - p_m).squaredNorm();
    if (d2 < best) {
      best = d2;
      *out = pl;
      found = true;
    }
  }
  return found;
}

}  // namespace skyray
