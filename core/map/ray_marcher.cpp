#include "core/map/ray_marcher.hpp"

#include <cmath>

#include "core/map/voxel_dda.hpp"

namespace skyray {
namespace {

bool finite_vec(const Eigen::Vector3d& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

/// Two-entry cache of brick lookups: consecutive steps mostly stay in one or
/// two bricks, so most steps cost no hash probe at all.
class BrickCache {
 public:
  explicit BrickCache(const VoxelGrid& g) : g_(&g) {}
  const BrickSlot* get(const VoxelKey& voxel) {
    const VoxelKey bk = brick_of(voxel);
    for (int i = 0; i < 2; ++i) {
      if (key_[i] == bk) return slot_[i];
    }
    const int i = next_;
    next_ ^= 1;
    key_[i] = bk;
    slot_[i] = g_->brick_occupied(voxel) ? g_->find_brick(voxel) : nullptr;
    return slot_[i];
  }

 private:
  const VoxelGrid* g_;
  VoxelKey key_[2] = {{INT32_MIN, INT32_MIN, INT32_MIN}, {INT32_MIN, INT32_MIN, INT32_MIN}};
  const BrickSlot* slot_[2] = {nullptr, nullptr};
  int next_ = 0;
};

}  // namespace

MarchResult RayMarcher::march(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                              Span<std::uint16_t> profile) const {
  const MapParams& p = params_;
  return march_from(origin, dir, p.start_offset_m, p.march_mode, profile);
}

MarchResult RayMarcher::march_from(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double start_m,
                                   MarchMode mode, Span<std::uint16_t> profile) const {
  MarchResult r;
  const double n = dir.norm();
  if (!finite_vec(origin) || !std::isfinite(n) || std::fabs(n - 1.0) > 1e-3 || !std::isfinite(start_m) ||
      start_m < 0.0) {
    r.status = Status::kInvalidArgument;
    return r;
  }
  // Keep every step point inside the packable voxel range (integer indices cannot overflow).
  const double limit_m = (kVoxelIndexLimit - 2) * params_.voxel_size_m - params_.max_distance_m - start_m;
  if (origin.cwiseAbs().maxCoeff() > limit_m) {
    r.status = Status::kInvalidArgument;
    return r;
  }
  const Eigen::Vector3d u = dir / n;
  return mode == MarchMode::kVoxelDda ? march_dda(origin, u, start_m, profile)
                                      : march_fixed(origin, u, start_m, profile);
}

bool RayMarcher::unobserved_above_column(const VoxelKey& k) const {
  const VoxelGrid& g = map_->grid();
  const std::uint32_t oldest = map_->ring().size() > 0 ? map_->ring().frame(0).seq : 0u;
  const std::uint32_t depth = params_.unobserved_column_depth;
  for (std::uint32_t d = 1; d <= depth; ++d) {
    const VoxelKey below{k.x, k.y, k.z - static_cast<std::int32_t>(d)};
    if (!g.voxel_occupied(below)) continue;
    const VoxelSlot* s = g.find(below);
    if (s == nullptr) continue;
    if (VoxelGrid::effective_count(*s) == 0) {
      // A transient return (a mover's trail) says nothing about the column: look further down.
      if (s->first_seq == kRetiredTransientSeq) continue;
      // A carved voxel is space a beam saw free: the column is observed here.
      return false;
    }
    // The top of this occupied column: observed if some beam of the window
    // crossed the voxel above it.
    return s->above_free_seq == 0 || s->above_free_seq < oldest;
  }
  return false;
}

MarchResult RayMarcher::march_fixed(const Eigen::Vector3d& o, const Eigen::Vector3d& u, double start_m,
                                    Span<std::uint16_t> profile) const {
  MarchResult r;
  const MapParams& prm = params_;
  const VoxelGrid& g = map_->grid();
  const double v = prm.voxel_size_m;
  const double inv = 1.0 / v;
  const double step = prm.step_m;
  // The block of a step point p starts at floor(p/v - off); once that exceeds
  // the top voxel and the ray climbs, nothing can be found any more.
  const double top_z_m = (static_cast<double>(g.top_z_index()) + 2.0) * v;
  const bool climbing = u.z() >= 0.0;
  const auto n_steps = static_cast<std::uint32_t>(std::floor((prm.max_distance_m - start_m) / step)) + 1u;
  const double brick_m = v * (1 << kBrickShift);
  const bool unobs = prm.unobserved_outcome && climbing;
  // Neighbourhood: the 2x2x2 voxels nearest the point (base floor(p/v - 1/2)) or
  // the 3x3x3 around its voxel (base floor(p/v) - 1).
  const int nb = prm.neighbourhood == Neighbourhood::k3x3x3 ? 3 : 2;
  const double off = nb == 3 ? 1.0 : 0.5;
  BrickCache cache(g);
  r.distance_m = prm.max_distance_m;
  std::uint32_t k = 0;
  for (; k < n_steps; ++k) {
    const double d = start_m + k * step;
    const Eigen::Vector3d pt = o + d * u;
    if (climbing && pt.z() > top_z_m) {
      r.left_top = true;
      r.distance_m = d;
      break;
    }
    ++r.steps;
    const VoxelKey b{voxel_index(pt.x() * inv - off, 1.0), voxel_index(pt.y() * inv - off, 1.0),
                     voxel_index(pt.z() * inv - off, 1.0)};
    const bool one_brick = (b.x >> kBrickShift) == ((b.x + nb - 1) >> kBrickShift) &&
                           (b.y >> kBrickShift) == ((b.y + nb - 1) >> kBrickShift) &&
                           (b.z >> kBrickShift) == ((b.z + nb - 1) >> kBrickShift);
    // With (b) on, a climbing ray over an occupied brick must look down into it.
    const bool look_down = unobs && g.brick_occupied(VoxelKey{b.x, b.y, b.z - (1 << kBrickShift)});
    if (one_brick && !g.brick_occupied(b) && !look_down) {
      if (k < profile.size()) profile[k] = 0;
      // Skip every step whose block stays in this empty brick: block base in
      // [B0, B0+8-n] per axis <=> p in [(B0+off) v, (B0+9-n+off) v).
      const Eigen::Vector3d lo(((b.x >> kBrickShift) * 8 + off) * v, ((b.y >> kBrickShift) * 8 + off) * v,
                               ((b.z >> kBrickShift) * 8 + off) * v);
      const Eigen::Vector3d hi = lo + Eigen::Vector3d::Constant(brick_m - (nb - 1) * v);
      const double t_exit = ray_box_exit_m(o, u, lo, hi);
      const double k_last = std::floor((t_exit - start_m) / step);  // last step still inside
      if (k_last > static_cast<double>(k)) {
        const auto k_new = k_last >= static_cast<double>(n_steps) ? n_steps : static_cast<std::uint32_t>(k_last);
        for (std::uint32_t j = k + 1; j <= k_new && j < profile.size(); ++j) profile[j] = 0;
        k = k_new;  // loop increment moves to the first step outside
      }
      continue;
    }
    std::uint32_t n = 0;
    const VoxelSlot* hit[27] = {};
    VoxelKey hk[27];
    int nh = 0;
    // One (cached) brick lookup serves the whole block in the common case.
    const BrickSlot* brick = one_brick ? cache.get(b) : nullptr;
    if (one_brick && brick == nullptr && !look_down) {  // torus alias: really empty
      if (k < profile.size()) profile[k] = 0;
      continue;
    }
    for (int c = 0; c < nb * nb * nb; ++c) {
      const VoxelKey q{b.x + c % nb, b.y + (c / nb) % nb, b.z + c / (nb * nb)};
      const BrickSlot* bq = one_brick ? brick : cache.get(q);
      if (bq == nullptr || !brick_has(*bq, q)) continue;
      const VoxelSlot* s = g.find(q);
      if (s == nullptr) continue;
      const std::uint32_t ec = VoxelGrid::effective_count(*s);
      if (ec == 0) continue;
      n += ec;
      hit[nh] = s;
      hk[nh] = q;
      ++nh;
    }
    if (k < profile.size()) profile[k] = static_cast<std::uint16_t>(n > 65535u ? 65535u : n);
    if (n > prm.count_threshold) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (int i = 0; i < nh; ++i) {
        const double c = hit[i]->count;
        sum += c * Eigen::Vector3d(hk[i].x * v, hk[i].y * v, hk[i].z * v) +
               0.01 * Eigen::Vector3d(hit[i]->sum_cm[0], hit[i]->sum_cm[1], hit[i]->sum_cm[2]);
      }
      r.outcome = RayOutcome::kNlos;
      r.distance_m = d;
      r.blocking_count = n;
      r.blocking_point_m = sum / static_cast<double>(n);
      break;
    }
    if (prm.unobserved_outcome && climbing) {
      const VoxelKey here{voxel_index(pt.x(), inv), voxel_index(pt.y(), inv), voxel_index(pt.z(), inv)};
      if ((!g.voxel_occupied(here) || g.effective_count(here) == 0) && unobserved_above_column(here)) {
        r.outcome = RayOutcome::kLikelyBlocked;
        r.distance_m = d;
        r.blocking_point_m = pt;
        break;
      }
    }
  }
  // Steps 0..k were covered (evaluated or skipped as empty).
  const std::size_t covered = k < n_steps ? std::size_t{k} + 1 : std::size_t{n_steps};
  r.profile_size = static_cast<std::uint32_t>(covered < profile.size() ? covered : profile.size());
  return r;
}

MarchResult RayMarcher::march_dda(const Eigen::Vector3d& o, const Eigen::Vector3d& u, double start_m,
                                  Span<std::uint16_t> profile) const {
  MarchResult r;
  const MapParams& prm = params_;
  const VoxelGrid& g = map_->grid();
  const double v = prm.voxel_size_m;
  const double brick_m = v * (1 << kBrickShift);
  const std::int32_t top = g.top_z_index();
  const bool climbing = u.z() >= 0.0;
  VoxelDda dda;
  dda.init(o, u, start_m, v);
  r.distance_m = prm.max_distance_m;
  const auto max_iter = static_cast<std::uint32_t>(3.0 * prm.max_distance_m / v) + 8u;
  std::uint32_t written = 0;
  for (std::uint32_t it = 0; it < max_iter && dda.t_m <= prm.max_distance_m; ++it) {
    if (climbing && dda.key.z > top) {
      r.left_top = true;
      r.distance_m = dda.t_m;
      break;
    }
    ++r.steps;
    const bool look_down = prm.unobserved_outcome && climbing &&
                           g.brick_occupied(VoxelKey{dda.key.x, dda.key.y, dda.key.z - (1 << kBrickShift)});
    if (!g.brick_occupied(dda.key) && !look_down) {
      const Eigen::Vector3d lo((dda.key.x >> kBrickShift) * brick_m, (dda.key.y >> kBrickShift) * brick_m,
                               (dda.key.z >> kBrickShift) * brick_m);
      const Eigen::Vector3d hi = lo + Eigen::Vector3d::Constant(brick_m);
      const double t_exit = ray_box_exit_m(o, u, lo, hi);
      if (!(t_exit <= prm.max_distance_m)) break;
      dda.init(o, u, t_exit + 1e-6, v);
      continue;
    }
    const VoxelSlot* s = g.voxel_occupied(dda.key) ? g.find(dda.key) : nullptr;
    const std::uint32_t c = s == nullptr ? 0u : VoxelGrid::effective_count(*s);
    if (written < profile.size()) profile[written++] = static_cast<std::uint16_t>(c > 65535u ? 65535u : c);
    if (c > prm.dda_count_threshold) {
      r.outcome = RayOutcome::kNlos;
      r.distance_m = dda.t_m;
      r.blocking_count = c;
      r.blocking_point_m = Eigen::Vector3d(dda.key.x * v, dda.key.y * v, dda.key.z * v) +
                           0.01 / c * Eigen::Vector3d(s->sum_cm[0], s->sum_cm[1], s->sum_cm[2]);
      break;
    }
    if (prm.unobserved_outcome && climbing && c == 0 && unobserved_above_column(dda.key)) {
      r.outcome = RayOutcome::kLikelyBlocked;
      r.distance_m = dda.t_m;
      r.blocking_point_m = o + dda.t_m * u;
      break;
    }
    dda.next();
  }
  r.profile_size = written;
  return r;
}

}  // namespace skyray
