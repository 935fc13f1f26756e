#include "core/map/sliding_window_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/always_inline.hpp"
#include "core/map/beam_top.hpp"
#include "core/map/cm_voxel_lattice.hpp"
#include "core/map/voxel_dda.hpp"

namespace skyray {
namespace {

bool finite3(double x, double y, double z) { return std::isfinite(x) && std::isfinite(y) && std::isfinite(z); }

/// A coordinate already in cm, |v| <= 100 max_range_m <= 30000 (max_range_m
/// <= 300 m, checked in init), to int16: the cast cannot overflow.
std::int16_t cm16_of(double v_cm) { return static_cast<std::int16_t>(fast_round(v_cm)); }

std::int16_t to_cm16(double v_m) { return cm16_of(v_m * 100.0); }

/// Validated, renormalised rotation; false when the quaternion is unusable.
bool usable_rotation(const Eigen::Quaterniond& q, double tol, Eigen::Matrix3d* r) {
  const double n = q.norm();
  if (!std::isfinite(n) || std::fabs(n - 1.0) > tol) return false;
  *r = q.normalized().toRotationMatrix();
  return true;
}

/// How far ahead the grid update loops prefetch table slots: each distinct
/// voxel of a frame is a random access into a table of several MB. 32 (with a
/// 64-deep MarkQueue) against 8 (and 8): pipeline whole epoch, 8 pinned rounds
/// each on session 21's VM, min 23.8 vs 24.9 ms, median 26.7 vs 26.9 ms (the
/// commit before both: 25.6 / 27.7 ms).
constexpr std::uint32_t kPrefetchAhead = 32;
/// Voxels per brick edge.
constexpr std::int32_t kEdge = 1 << kBrickShift;
/// An absent brick for carve_beam: no voxel occupied, so its column bits are 0.
constexpr BrickSlot kNoBrick{};

/// uz < tan_max * |(ux, uy)| with |(ux, uy)| > 1 mm, without a sqrt where the signs decide.
inline bool below_top_beam(double ux, double uy, double uz, double tan_max) {
  const double rh2 = ux * ux + uy * uy;
  if (!(rh2 > 1e-6)) return false;
  if (tan_max >= 0.0) return uz <= 0.0 ? (uz < 0.0 || tan_max > 0.0) : uz * uz < tan_max * tan_max * rh2;
  return uz < tan_max * std::sqrt(rh2);
}

/// The insert's per-point filters, in the LiDAR frame (each drop has its own counter).
enum class PointVerdict : std::uint8_t { kKeep, kNonfinite, kOutOfRange, kEgo, kGround };

struct PointFilter {
  const MapParams* p;
  double min_r2, max_r2, max_r2_cm2, ground_z;
  explicit PointFilter(const MapParams& prm)
      : p(&prm),
        min_r2(prm.min_range_m * prm.min_range_m),
        max_r2(prm.max_range_m * prm.max_range_m),
        max_r2_cm2(max_r2 * 1e4),
        ground_z(-prm.lidar_height_m + prm.ground_band_m) {}
  SKYRAY_ALWAYS_INLINE PointVerdict operator()(double x, double y, double z) const {
    // A NaN or infinite coordinate makes r2 NaN or infinite, which fails the
    // range test: finiteness is only told apart on that path (three tests
    // fewer per return, the same verdict for every input).
    const double r2 = x * x + y * y + z * z;
    if (!(r2 >= min_r2 && r2 <= max_r2)) return finite3(x, y, z) ? PointVerdict::kOutOfRange : PointVerdict::kNonfinite;
    if (x >= p->ego_min_x_m && x <= p->ego_max_x_m && y >= p->ego_min_y_m && y <= p->ego_max_y_m &&
        z >= p->ego_min_z_m && z <= p->ego_max_z_m)
      return PointVerdict::kEgo;
    if (z < ground_z) return PointVerdict::kGround;
    return PointVerdict::kKeep;
  }
};

/// A kept point rotated into the map frame and packed as cm offsets from the
/// sensor. Written out in scalars: as an Eigen product gcc -O2 called the 3x3
/// evaluation out of line per return (a tenth of the insert's instructions in
/// callgrind, session 20), as it did for SweepDeskew.
SKYRAY_ALWAYS_INLINE PackedPoint pack_point(const Eigen::Matrix3d& r, double x, double y, double z) {
  const double rx = r(0, 0) * x + r(0, 1) * y + r(0, 2) * z;
  const double ry = r(1, 0) * x + r(1, 1) * y + r(1, 2) * z;
  const double rz = r(2, 0) * x + r(2, 1) * y + r(2, 2) * z;
  return PackedPoint{to_cm16(rx), to_cm16(ry), to_cm16(rz)};
}

/// A frame's firing times as motion compensation reads them
/// (sweep_motion.hpp): off for a rigid sweep (no firing times, or
/// MapParams::motion_compensation false).
struct FrameTiming {
  const float* times = nullptr;
  double max_abs_s = 0.0;
  FrameTiming(const LidarFrameInput& in, const MapParams& p)
      : times(p.motion_compensation && !in.point_time_s.empty() ? in.point_time_s.data() : nullptr),
        max_abs_s(p.max_point_time_s) {}
  bool on() const { return times != nullptr; }
  /// Firing time of return i, false when unusable (NaN, or beyond the bound
  /// that keeps a moved return inside the packable range).
  bool time_of(std::size_t i, double* dt_s) const {
    const double dt = times[i];
    *dt_s = dt;
    return std::fabs(dt) <= max_abs_s;  // false for NaN
  }
};

/// The stored returns' motion compensation: de-skew, rotation and cm scale in
/// one map per firing time (carving casts its beams with SweepDeskew instead,
/// and keeps this object off its stack frame).
struct FrameDeskew : FrameTiming {
  SweepMapTransform to_map_cm;
  FrameDeskew(const LidarFrameInput& in, const MapParams& p, const Eigen::Matrix3d& r)
      : FrameTiming(in, p),
        to_map_cm(r, in.motion, 100.0,
                  SweepMapTransform::hold_for_error_s(in.motion, p.deskew_hold_error_m, p.max_range_m,
                                                      p.max_point_time_s)) {}
  enum class Verdict : std::uint8_t { kKeep, kBadTime, kOutOfRange };
  /// Return i (x, y, z as measured, within max_range_m) moved into the sweep
  /// start's frame, rotated into the map's and packed into *out. A return the
  /// motion carries past max_range (at most |v| max_point_time_s) is out of
  /// range, which also keeps the cm packing inside int16 (the rotation keeps
  /// the norm, so the test reads the map-frame cm directly).
  SKYRAY_ALWAYS_INLINE Verdict pack(std::size_t i, double x, double y, double z, double max_r2_cm2,
                                    PackedPoint* out) {
    double dt = 0.0;
    if (!time_of(i, &dt)) return Verdict::kBadTime;
    double mx = 0.0, my = 0.0, mz = 0.0;
    to_map_cm.apply(x, y, z, dt, &mx, &my, &mz);
    if (mx * mx + my * my + mz * mz > max_r2_cm2) return Verdict::kOutOfRange;
    *out = PackedPoint{cm16_of(mx), cm16_of(my), cm16_of(mz)};
    return Verdict::kKeep;
  }
};

/// Why a frame's timing cannot be used, or nullptr (the frame is refused then:
/// a silently rigid sweep would hide the input fault).
const char* frame_timing_problem(const LidarFrameInput& in, const MapParams& p) {
  if (!p.motion_compensation || in.point_time_s.empty()) return nullptr;
  if (in.point_time_s.size() != in.points.size()) return "point_time_s must have one time per point";
  if (!sweep_motion_plausible(in.motion)) return "sweep motion not finite or beyond a road vehicle's";
  return nullptr;
}

}  // namespace

const char* map_params_problem(const MapParams& p) {
  // Whole centimetres: packed points lie on a cm lattice, so voxelising them is exact integer arithmetic (cm_voxel_lattice.hpp).
  if (whole_voxel_cm(p.voxel_size_m) == 0) return "map.voxel_size_m must be a whole number of cm in [0.05, 2] m";
  if (!(p.min_range_m >= 0.0)) return "map.min_range_m must be >= 0";
  if (!(p.max_range_m > p.min_range_m && p.max_range_m <= 300.0)) return "map.max_range_m must be in (min_range_m, 300] m";
  if (!(p.step_m > 0.0)) return "map.step_m must be > 0";
  if (!(p.max_distance_m > 0.0)) return "map.max_distance_m must be > 0";
  if (!(p.azimuth_res_deg > 0.0)) return "map.azimuth_res_deg must be > 0";
  if (!(p.specular_tolerance_deg > 0.0 && p.specular_tolerance_deg <= 90.0))
    return "map.specular_tolerance_deg must be in (0, 90] deg";
  if (p.max_probe == 0) return "map.max_probe must be > 0";
  // Column walks are bounded by these depths (a huge one would walk for minutes per ray).
  if (!(p.unobserved_column_depth >= 1 && p.unobserved_column_depth <= 256))
    return "map.unobserved_column_depth must be in [1, 256] voxels";
  if (!(p.extended_wall_depth_voxels >= 1 && p.extended_wall_depth_voxels <= 256))
    return "map.extended_wall_depth_voxels must be in [1, 256] voxels";
  if (p.clearance_column_depth_voxels > 256) return "map.clearance_column_depth_voxels must be in [0, 256] voxels";
  if (!(p.extended_wall_max_tilt_deg >= 0.0 && p.extended_wall_max_tilt_deg <= 45.0))
    return "map.extended_wall_max_tilt_deg must be in [0, 45] deg";
  if (!(p.ego_sweep_half_width_m >= 0.0 && p.ego_sweep_half_width_m <= 5.0))
    return "map.ego_sweep_half_width_m must be in [0, 5] m";
  if (!(p.max_load > 0.0 && p.max_load <= 1.0)) return "map.max_load must be in (0, 1]";
  // (b) knobs: NaN would silently switch a rule off (every comparison false).
  if (!(p.fov_top_margin_voxels >= 0.0 && p.fov_top_margin_voxels <= 64.0)) {
    return "map.fov_top_margin_voxels must be in [0, 64]";
  }
  if (!(p.unobserved_min_distance_m >= 0.0 && p.unobserved_min_distance_m <= 1000.0)) {
    return "map.unobserved_min_distance_m must be in [0, 1000] m";
  }
  if (!(p.grounded_column_foot_m >= 0.0 && p.grounded_column_foot_m <= 50.0)) {
    return "map.grounded_column_foot_m must be in [0, 50] m";
  }
  if (!(p.unobserved_column_min_height_m >= 0.0 && p.unobserved_column_min_height_m <= 50.0)) {
    return "map.unobserved_column_min_height_m must be in [0, 50] m";
  }
  if (!(p.unobserved_column_min_view_m >= 0.0 && p.unobserved_column_min_view_m <= 1000.0)) {
    return "map.unobserved_column_min_view_m must be in [0, 1000] m";
  }
  if (!(p.grounded_column_min_travel_m >= 0.0 && p.grounded_column_min_travel_m <= 1000.0)) {
    return "map.grounded_column_min_travel_m must be in [0, 1000] m";
  }
  if (p.grounded_column_max_gap_voxels > 64) return "map.grounded_column_max_gap_voxels must be in [0, 64]";
  if (!(p.max_point_time_s > 0.0 && p.max_point_time_s <= 1.0)) return "map.max_point_time_s must be in (0, 1] s";
  if (!(p.deskew_hold_error_m >= 0.0 && p.deskew_hold_error_m <= 0.05)) {
    return "map.deskew_hold_error_m must be in [0, 0.05] m";
  }
  return nullptr;
}

Status SlidingWindowMap::init(const MapParams& params, const MapStorageView& s) {
  if (map_params_problem(params) != nullptr) return Status::kInvalidArgument;
  if (s.points_per_frame == 0 || s.voxels_per_frame == 0 || s.group_index.size() < 2 * std::size_t{s.voxels_per_frame} ||
      s.group_entries.size() != s.voxels_per_frame) {
    return Status::kInvalidArgument;
  }
  params_ = params;
  inv_voxel_ = 1.0 / params.voxel_size_m;
  voxel_cm_ = whole_voxel_cm(params.voxel_size_m);
  // carve_beam's look-down masks (b): for a voxel at z index in_brick of its
  // brick, the voxels 1..d below it as bits of the 16-bit column word (the brick
  // below, then this one), d = min(unobserved_column_depth, in_brick + 8).
  for (std::int32_t in_brick = 0; in_brick < kEdge; ++in_brick) {
    const auto depth = static_cast<std::int32_t>(std::min<std::uint32_t>(params.unobserved_column_depth, 2 * kEdge));
    const std::int32_t d_max = std::min(depth, in_brick + kEdge);
    look_down_mask_[static_cast<std::size_t>(in_brick)] = bit_range(in_brick + kEdge - d_max, in_brick + kEdge - 1);
  }
  Status st = grid_.init(s.slots, s.bricks, s.brick_slots, params.max_probe, params.max_load);
  if (st != Status::kOk) return st;
  st = ring_.init(s.frames, s.voxels, s.voxels_per_frame);
  if (st != Status::kOk) return st;
  st = group_.init(s.group_index, s.group_entries);
  if (st != Status::kOk) return st;
  points_per_frame_ = s.points_per_frame;
  has_downsample_ = false;
  if (params.downsample_m > 0.0) {
    if (s.downsample_entries.size() != s.points_per_frame) return Status::kInvalidArgument;
    st = downsample_.init(s.downsample_index, s.downsample_entries);
    if (st != Status::kOk) return st;
    has_downsample_ = true;
  }
  next_seq_ = 1;
  stats_ = MapStats{};
  return Status::kOk;
}

void SlidingWindowMap::clear() {
  grid_.clear();
  ring_.clear();
}

VoxelKey SlidingWindowMap::key_of(const Eigen::Vector3d& p) const {
  return VoxelKey{voxel_index(p.x(), inv_voxel_), voxel_index(p.y(), inv_voxel_), voxel_index(p.z(), inv_voxel_)};
}

std::uint32_t SlidingWindowMap::filter_points(const LidarFrameInput& in, Span<PackedPoint> out) const {
  Eigen::Matrix3d r;
  if (!usable_rotation(in.q_map_lidar, params_.quat_norm_tolerance, &r)) return 0;
  if (frame_timing_problem(in, params_) != nullptr) return 0;
  const PointFilter keep(params_);
  FrameDeskew dsk(in, params_, r);
  std::uint32_t n = 0;
  for (std::size_t i = 0; i < in.points.size(); ++i) {
    if (n >= out.size()) break;
    const LidarPoint& lp = in.points[i];
    const double x = lp.x_m, y = lp.y_m, z = lp.z_m;
    if (keep(x, y, z) != PointVerdict::kKeep) continue;
    if (!dsk.on()) {
      out[n++] = pack_point(r, x, y, z);
    } else if (dsk.pack(i, x, y, z, keep.max_r2_cm2, &out[n]) == FrameDeskew::Verdict::kKeep) {
      ++n;
    }
  }
  return n;
}

bool SlidingWindowMap::evict_oldest() {
  if (ring_.size() == 0) return false;
  const FrameRecord& f = ring_.frame(0);
  const Span<const FrameVoxel> vox = ring_.frame_voxels(0);
  for (std::uint32_t i = 0; i < vox.size(); ++i) {
    if (i + kPrefetchAhead < vox.size()) grid_.prefetch(FrameRing::key_of(f, vox[i + kPrefetchAhead]));
    const FrameVoxel& v = vox[i];
    const std::int32_t sum[3] = {v.sum_cm[0], v.sum_cm[1], v.sum_cm[2]};
    if (grid_.remove(FrameRing::key_of(f, v), v.count, sum) != Status::kOk) ++stats_.inconsistencies;
  }
  ring_.pop_front();
  return true;
}

InsertReport SlidingWindowMap::insert_frame(const LidarFrameInput& in) {
  InsertReport rep;
  rep.input_points = static_cast<std::uint32_t>(in.points.size());
  Eigen::Matrix3d r;
  const Eigen::Vector3d& t = in.t_map_lidar_m;
  // A pose must be finite, its quaternion near unit, and its origin far enough
  // inside the packable key range that no point of the frame can leave it.
  const double key_limit_m = (kVoxelIndexLimit - 2) * params_.voxel_size_m - params_.max_range_m;
  if (!finite3(t.x(), t.y(), t.z()) || !usable_rotation(in.q_map_lidar, params_.quat_norm_tolerance, &r) ||
      t.cwiseAbs().maxCoeff() > key_limit_m || frame_timing_problem(in, params_) != nullptr) {
    rep.status = Status::kInvalidArgument;
    ++stats_.frames_rejected;
    return rep;
  }
  if (ring_.size() > 0 && (t - ring_.frame(ring_.size() - 1).origin_m).norm() > params_.max_pose_jump_m) {
    // Odometry relocalised or jumped: the old frames no longer line up with the new one.
    while (evict_oldest()) ++rep.evicted_frames;
    grid_.clear();  // already empty after the evictions; clears carve stamps as well
    rep.window_reset = true;
    ++stats_.window_resets;
  }
  if (ring_.full()) {
    evict_oldest();
    ++rep.evicted_frames;
  }

  const std::uint32_t seq = next_seq_++;
  rep.seq = seq;
  FrameRecord& rec = ring_.next_record();
  rec.origin_m = t;
  rec.origin_key = key_of(t);
  rec.seq = seq;
  rec.point_count = 0;
  rec.voxel_count = 0;
  const std::uint32_t cap = points_per_frame_;
  const PointFilter keep(params_);
  const double ds_inv = params_.downsample_m > 0.0 ? 1.0 / params_.downsample_m : 0.0;
  group_.reset();
  if (has_downsample_) downsample_.reset();
  // (b) Field-of-view test: the frame's highest beam elevation (as tan), and the
  // map's up direction in the sensor frame, to raise a point by the margin.
  const bool fov_mark = params_.unobserved_outcome && params_.fov_marks_observed_top;
  const double fov_tan_max = fov_mark ? max_beam_tan(in) : -1e300;
  const Eigen::Vector3d raise_s = r.transpose().col(2) * (params_.fov_top_margin_voxels * params_.voxel_size_m);
  CmVoxelLattice lattice;
  lattice.init(rec.origin_m, rec.origin_key, voxel_cm_);

  // Pass 1: filter (in L as the return was measured), de-skew, rotate, pack and group by voxel.
  FrameDeskew dsk(in, params_, r);
  rep.motion_compensated = dsk.on();
  std::uint32_t n_kept = 0;
  for (std::size_t i = 0; i < in.points.size(); ++i) {
    const LidarPoint& lp = in.points[i];
    const double x = lp.x_m, y = lp.y_m, z = lp.z_m;
    switch (keep(x, y, z)) {
      case PointVerdict::kKeep: break;
      case PointVerdict::kNonfinite: ++rep.nonfinite; continue;
      case PointVerdict::kOutOfRange: ++rep.out_of_range; continue;
      case PointVerdict::kEgo: ++rep.ego; continue;
      case PointVerdict::kGround: ++rep.ground; continue;
    }
    PackedPoint pp;
    if (!dsk.on()) {
      pp = pack_point(r, x, y, z);
    } else {
      switch (dsk.pack(i, x, y, z, keep.max_r2_cm2, &pp)) {
        case FrameDeskew::Verdict::kKeep: break;
        case FrameDeskew::Verdict::kBadTime: ++rep.bad_time; continue;
        case FrameDeskew::Verdict::kOutOfRange: ++rep.out_of_range; continue;
      }
    }
    if (has_downsample_) {
      const Eigen::Vector3d p = unpack(rec, pp);
      const VoxelKey dk{voxel_index(p.x(), ds_inv), voxel_index(p.y(), ds_inv), voxel_index(p.z(), ds_inv)};
      if (downsample_.test_and_set(pack_voxel_key(dk))) { ++rep.downsampled; continue; }
    }
    if (n_kept >= cap) { ++rep.truncated; continue; }
    VoxelKey k;
    std::int32_t off[3];
    // The point as the map frame sees it (origin + cm offsets), its voxel and in-voxel offsets.
    lattice.locate(pp, &k, off);
    ScratchEntry* ge = group_.add(pack_voxel_key(k), off);
    // A new voxel beyond the first voxels_per_frame of the frame: no slot record
    // could hold it (the frame ring keeps at most that many), so its points go.
    if (ge == nullptr) { ++rep.truncated; continue; }
    if (fov_mark) {
      ge->flags |= below_top_beam(x + raise_s.x(), y + raise_s.y(), z + raise_s.z(), fov_tan_max) ? kScratchFovInside
                                                                                                : kScratchFovEdge;
    }
    ++n_kept;
  }

  // One grid update per voxel of the frame, and its record in the frame's slot.
  FrameVoxel* out = ring_.next_voxels();
  const std::uint32_t vcap = ring_.voxels_per_frame();
  std::uint32_t n_vox = 0;
  std::uint32_t n_points = 0;
  for (std::uint32_t i = 0; i < group_.size(); ++i) {
    if (i + kPrefetchAhead < group_.size()) grid_.prefetch(unpack_voxel_key(group_.entry(i + kPrefetchAhead).key));
    ScratchEntry& e = group_.entry(i);
    const VoxelKey k = unpack_voxel_key(e.key);
    // A voxel the slot cannot hold is not added: evict must find every point it removes.
    const std::uint32_t n_rec = frame_voxel_records(e.count, e.sum_cm);
    if (n_rec == 0 || n_rec > vcap - n_vox) {
      rep.truncated += e.count;
      continue;
    }
    // Observed above only if this frame saw no point right above it either
    // (else the column goes on, and that voxel may later be retired as a
    // transient return when the field of view's edge has moved past it). The
    // mark is written by add() itself, in the slot it has just found.
    bool above_free = false;
    if ((e.flags & (kScratchFovInside | kScratchFovEdge)) == kScratchFovInside) {
      VoxelKey up = k;
      ++up.z;
      above_free = group_.find(pack_voxel_key(up)) == nullptr;
    }
    if (grid_.add(k, e.count, e.sum_cm, seq, above_free) != Status::kOk) {
      // Full policy: points the grid could not take are not kept either, so
      // evict never removes what was never added.
      e.flags |= kScratchRefused;
      rep.refused_by_grid += e.count;
      continue;
    }
    e.flags |= kScratchStored;
    // |k - origin_key| <= max_range / voxel + 1 <= 6001 (init's limits): fits int16.
    const VoxelKey dk{k.x - rec.origin_key.x, k.y - rec.origin_key.y, k.z - rec.origin_key.z};
    frame_voxel_split(dk, e.count, e.sum_cm, n_rec, out + n_vox);
    n_vox += n_rec;
    n_points += e.count;
  }
  rec.point_count = n_points;
  rec.voxel_count = n_vox;
  rep.stored_voxels = n_vox;
  rep.stored_points = rec.point_count;
  ring_.push_back();
  ++stats_.frames_inserted;
  if (rep.truncated > 0 || rep.refused_by_grid > 0) {
    rep.status = Status::kCapacityExceeded;
    ++stats_.frames_truncated;
    stats_.points_truncated += rep.truncated;
    stats_.points_refused += rep.refused_by_grid;
  }
  if (params_.transient_removal) retire_transient_returns(seq, &rep);
  const std::uint32_t fstride = params_.carve_frame_stride == 0 ? 1u : params_.carve_frame_stride;
  if (params_.carving && seq % fstride == 0) carve_frame(in, seq, &rep);
  if (params_.carve_ego_volume) carve_ego_box(r, t, seq);
  return rep;
}

void SlidingWindowMap::retire_transient_returns(std::uint32_t seq, InsertReport* rep) {
  // The frame transient_delay_frames before this one: any of its voxels that no
  // later frame hit, and that only a short run of frames ever hit, is retired.
  const std::uint32_t delay = params_.transient_delay_frames;
  if (delay == 0 || ring_.size() <= delay) return;
  const std::uint32_t idx = ring_.size() - 1 - delay;
  const FrameRecord& f = ring_.frame(idx);
  if (f.seq + delay != seq) return;  // a gap (reset) in between: nothing to compare
  // Only the frame's voxel keys matter here (its records), and only of voxels
  // whose centre is within transient_max_range_m of that frame's sensor.
  const double half = 0.5 * params_.voxel_size_m;
  const double max_r2 = params_.transient_max_range_m * params_.transient_max_range_m;
  for (const FrameVoxel& v : ring_.frame_voxels(idx)) {
    const VoxelKey k = FrameRing::key_of(f, v);
    const Eigen::Vector3d c(k.x * params_.voxel_size_m + half, k.y * params_.voxel_size_m + half,
                            k.z * params_.voxel_size_m + half);
    if ((c - f.origin_m).squaredNorm() > max_r2) continue;
    // A voxel the frame just stored hit again has hit_seq == seq, not f.seq: no
    // transient. The grouping table still holds that frame's voxels (in L2),
    // which spares most records the grid's slot and brick (random lines of MB
    // tables): static surfaces near the sensor are hit frame after frame.
    const ScratchEntry* now = group_.find(pack_voxel_key(k));
    if (now != nullptr && (now->flags & kScratchStored) != 0) continue;
    if (grid_.retire_transient(k, f.seq, params_.transient_max_span_frames, seq)) ++rep->retired_transient;
  }
}

std::uint64_t SlidingWindowMap::carve_beam(const Eigen::Vector3d& o, const Eigen::Vector3d& u, double length_m,
                                           std::uint32_t seq) {
  const double v = params_.voxel_size_m;
  const double brick_m = v * kEdge;
  const bool unobs = params_.unobserved_outcome;
  VoxelDda dda;
  dda.init(o, u, 0.0, v);
  // Bricks of the current voxel and of the one below it, looked up once per
  // brick entered; an absent one is kNoBrick (no bits), so the per-voxel tests
  // below need no null checks.
  const BrickSlot* cur = &kNoBrick;
  const BrickSlot* below_brick = &kNoBrick;
  bool entered = true;  // the traversal is in a brick not looked up yet
  // Bounded: each iteration advances at least one voxel or one whole brick.
  // Every iteration is one visit (the return value).
  const auto max_iter = static_cast<std::uint32_t>(3.0 * length_m / v) + 8u;
  std::uint32_t it = 0;
  for (; it < max_iter && dda.t_m < length_m; ++it) {
    if (entered) {
      const BrickSlot* here = nullptr;
      const BrickSlot* down = nullptr;
      for (;;) {
        here = grid_.brick_occupied(dda.key()) ? grid_.find_brick(dda.key()) : nullptr;
        const VoxelKey under{dda.kx, dda.ky, dda.kz - kEdge};
        down = unobs && grid_.brick_occupied(under) ? grid_.find_brick(under) : nullptr;
        if (here != nullptr || down != nullptr) break;
        // Nothing to carve or to mark in this brick: walk on brick by brick
        // (one visit each) while they stay empty, from each brick's exit face
        // into its neighbour across it, and restart the voxel traversal just
        // past the face of the first brick that is not. A voxel-level restart
        // per empty brick (a point, three floors, the t_max setup: a serial
        // chain) was most of a skip's time.
        VoxelKey b = brick_of(dda.key());
        double t0_m = 0.0;
        for (;;) {
          int axis = 0;
          const double t_exit = dda.cube_exit_axis_m(o, b, brick_m, &axis);
          if (!(t_exit < length_m)) return it + 1u;
          t0_m = t_exit + 1e-6;  // where the restart will be: the loop's own bound and end test
          if (!(++it < max_iter && t0_m < length_m)) return it;
          if (axis == 0) b.x += dda.sx;
          else if (axis == 1) b.y += dda.sy;
          else b.z += dda.sz;
          // A voxel of brick b (times, not <<: brick coordinates go negative).
          const VoxelKey bv{b.x * kEdge, b.y * kEdge, b.z * kEdge};
          if (grid_.brick_occupied(bv) || (unobs && grid_.brick_occupied(VoxelKey{bv.x, bv.y, bv.z - kEdge})))
            break;
        }
        // The restart's own voxel decides its brick (a ray grazing an edge may
        // be past the neighbour already): looked up again above.
        dda.restart(o, u, t0_m, v);
      }
      cur = here != nullptr ? here : &kNoBrick;
      below_brick = down != nullptr ? down : &kNoBrick;
      entered = false;
    }
    // The voxel's column in the brick below and in this one as one 16-bit word:
    // bit i is z index base_z - 8 + i, the voxel itself is bit in_brick + 8.
    const auto in_brick = static_cast<std::uint32_t>(dda.kz & (kEdge - 1));
    const std::uint32_t column = (column_bits(*cur, dda.key()) << kEdge) | column_bits(*below_brick, dda.key());
    if (((column >> (in_brick + kEdge)) & 1u) != 0) {
      // A voxel whose effective count is already 0 (carved or retired before)
      // stays so: carving it again would only renew a free_seq that is read as
      // "!= 0" alone, and costs a probe of the voxel table. Most carved voxels
      // are such repeats (every frame carves the same street).
      if (brick_nibble(*cur, dda.key()) != 0) grid_.carve(dda.key(), seq);
    } else if (unobs) {
      // An empty voxel seen free: tell the nearest occupied voxel below (within
      // the column depth the march looks down, and this brick or the one below)
      // that the space above it is observed (b): the highest set bit of the
      // column under the voxel's look-down mask is that top.
      const std::uint32_t tops = column & look_down_mask_[in_brick];
      // Its bit was read from its own brick (this one or the one below): the top
      // is an occupied voxel. A top this frame already marked is skipped (the
      // mark would store the same seq).
      if (tops != 0) {
        const VoxelKey top{dda.kx, dda.ky,
                           dda.kz - static_cast<std::int32_t>(in_brick) - kEdge + highest_bit(tops)};
        const std::uint64_t w = pack_voxel_key(top);
        if (!marked_tops_.test_and_set(w)) mark_queue_.push(&grid_, w, seq);
      }
    }
    entered = dda.next_crosses_brick(kBrickShift);
  }
  return it;
}

void SlidingWindowMap::carve_frame(const LidarFrameInput& in, std::uint32_t seq, InsertReport* rep) {
  Eigen::Matrix3d r;
  if (!usable_rotation(in.q_map_lidar, params_.quat_norm_tolerance, &r) || frame_timing_problem(in, params_) != nullptr)
    return;
  const Eigen::Vector3d& t = in.t_map_lidar_m;
  // Only this call's marks may be skipped: nothing adds or removes voxels while it runs.
  marked_tops_.clear();
  // Even subsampling to the beam budget bounds the cost per frame whatever the sensor density.
  const std::size_t total = in.points.size() + in.no_return_dirs.size();
  const std::size_t budget = params_.carve_beams_per_frame;
  const std::size_t stride = budget == 0 || total <= budget ? 1u : (total + budget - 1) / budget;
  std::uint32_t beams = 0;
  std::uint64_t visits = 0;
  // A different phase each frame: over a few frames the subsample covers every
  // beam direction instead of the same sparse fan (coverage matters more than count).
  const std::size_t phase = stride > 1 ? (std::size_t{seq} * 7919u) % stride : 0u;
  const FrameTiming dsk(in, params_);
  const SweepDeskew deskew(in.motion);
  for (std::size_t i = phase; i < in.points.size(); i += stride) {
    const LidarPoint& lp = in.points[i];
    const Eigen::Vector3d d(lp.x_m, lp.y_m, lp.z_m);
    if (!finite3(d.x(), d.y(), d.z())) continue;
    const double range = d.norm();
    if (!(range > params_.min_range_m) || range > params_.max_range_m) continue;
    const double len = std::fmin(range - params_.carve_margin_m, params_.carve_max_range_m);
    if (len <= 0.0) continue;
    if (!dsk.on()) {
      visits += carve_beam(t, r * (d / range), len, seq);
    } else {
      // The beam as it was fired: from where the sensor was, along its direction then.
      double dt = 0.0;
      if (!dsk.time_of(i, &dt)) continue;
      const Eigen::Vector3d u = deskew.rotate(d, dt);
      visits += carve_beam(t + r * deskew.origin(dt), r * (u / u.norm()), len, seq);
    }
    ++beams;
  }
  for (std::size_t i = phase; i < in.no_return_dirs.size(); i += stride) {
    const LidarPoint& lp = in.no_return_dirs[i];
    const Eigen::Vector3d d(lp.x_m, lp.y_m, lp.z_m);
    const double n = d.norm();
    if (!std::isfinite(n) || n <= 0.0) continue;
    visits += carve_beam(t, r * (d / n), params_.carve_max_range_m, seq);
    ++beams;
  }
  mark_queue_.drain(&grid_, seq);
  if (rep != nullptr) {
    rep->carved_beams += beams;
    rep->carve_voxel_visits += visits;
  }
}

SlidingWindowMap::ColumnView SlidingWindowMap::column_view(double x_m, double y_m) const {
  double best_d2 = std::numeric_limits<double>::infinity(), far_d2 = 0.0;
  double origin_z = 0.0;
  // Oldest first, the ring's two contiguous runs (ring_.frame(i) costs a modulo
  // per frame: the loop was a fifth of a LOS ray's time on the bench street).
  for (int part = 0; part < 2; ++part) {
    for (const FrameRecord& f : ring_.run(part)) {
      const double dx = f.origin_m.x() - x_m, dy = f.origin_m.y() - y_m;
      const double d2 = dx * dx + dy * dy;
      if (d2 < best_d2) {
        best_d2 = d2;
        origin_z = f.origin_m.z();
      }
      if (d2 > far_d2) far_d2 = d2;
    }
  }
  ColumnView v;
  v.road_z_m = origin_z - params_.lidar_height_m;
  v.farthest_m = std::sqrt(far_d2);
  return v;
}

double SlidingWindowMap::recent_travel_m(std::uint32_t frames) const {
  if (ring_.size() < 2) return 0.0;
  const std::uint32_t newest = ring_.size() - 1;
  const Eigen::Vector3d& a = ring_.frame(newest).origin_m;
  const Eigen::Vector3d& b = ring_.frame(frames < newest ? newest - frames : 0u).origin_m;
  return std::hypot(a.x() - b.x(), a.y() - b.y());
}

void SlidingWindowMap::carve_ego_box(const Eigen::Matrix3d& r, const Eigen::Vector3d& t, std::uint32_t seq) {
  // Voxels whose centre lies inside the oriented ego box (the vehicle's own
  // volume) are free space at this pose: the car is physically there.
  // Two boxes in L: the vehicle itself, and the column swept above it (up to
  // ego_sweep_top_m over the road, ego_sweep_half_width_m to either side).
  const double top_l = std::fmax(params_.ego_max_z_m, params_.ego_sweep_top_m - params_.lidar_height_m);
  const Eigen::Vector3d lo_l(params_.ego_min_x_m, params_.ego_min_y_m, params_.ego_min_z_m);
  const Eigen::Vector3d hi_l(params_.ego_max_x_m, params_.ego_max_y_m, top_l);
  const Eigen::Vector3d col_lo_l(params_.ego_min_x_m, std::fmin(params_.ego_min_y_m, -params_.ego_sweep_half_width_m),
                                 params_.ego_max_z_m);
  const Eigen::Vector3d col_hi_l(params_.ego_max_x_m, std::fmax(params_.ego_max_y_m, params_.ego_sweep_half_width_m),
                                 top_l);
  const Eigen::Vector3d all_lo_l = lo_l.cwiseMin(col_lo_l), all_hi_l = hi_l.cwiseMax(col_hi_l);
  const auto inside = [](const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
  };
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner((c & 1) ? all_hi_l.x() : all_lo_l.x(), (c & 2) ? all_hi_l.y() : all_lo_l.y(),
                                 (c & 4) ? all_hi_l.z() : all_lo_l.z());
    const Eigen::Vector3d m = r * corner + t;
    lo = lo.cwiseMin(m);
    hi = hi.cwiseMax(m);
  }
  const double v = params_.voxel_size_m;
  const VoxelKey k0 = key_of(lo), k1 = key_of(hi);
  for (std::int32_t z = k0.z; z <= k1.z; ++z) {
    for (std::int32_t y = k0.y; y <= k1.y; ++y) {
      for (std::int32_t x = k0.x; x <= k1.x; ++x) {
        const VoxelKey k{x, y, z};
        if (!grid_.brick_occupied(k)) continue;
        const Eigen::Vector3d c_l = r.transpose() * (Eigen::Vector3d((x + 0.5) * v, (y + 0.5) * v, (z + 0.5) * v) - t);
        if (inside(c_l, lo_l, hi_l) || inside(c_l, col_lo_l, col_hi_l)) grid_.carve(k, seq);
      }
    }
  }
}

}  // namespace skyray
