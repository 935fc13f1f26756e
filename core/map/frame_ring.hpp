// FrameRing: the preallocated ring of the last N_sw frames (paper Alg. 1, the
// sliding window). A frame is kept as its voxels, not its points: one record
// per voxel it hit (the voxel key relative to the frame's origin voxel, the
// frame's point count and in-voxel offset sums there), which is exactly what
// evict must subtract from the grid again. Nothing else reads a window frame's
// points: the queries use the grid, the transient-return rule a frame's voxel
// keys. A 0.5 m voxel holds 4-6 points of an HDL-32E sweep on average, so a
// 14-byte record per voxel is about half the memory of 6-byte points, and
// evicting a frame walks its records instead of re-voxelising every point.
// Frame slots have a fixed voxel capacity; the insert refuses (and counts) the
// voxels of a frame beyond it.
#pragma once
#include <Eigen/Core>
#include <cstdint>

#include "core/common/span.hpp"
#include "core/common/status.hpp"
#include "core/map/voxel_key.hpp"

namespace skyray {

/// One voxel of a stored frame, 14 bytes. The sums are split over several
/// records of the same voxel when they would not fit 16 bits (frame_voxel_split).
struct FrameVoxel {
  std::int16_t dk[3] = {0, 0, 0};      ///< voxel key minus the frame's origin voxel key
  std::uint16_t count = 0;             ///< this frame's points in the voxel (this record's share)
  std::uint16_t sum_cm[3] = {0, 0, 0}; ///< sum of their offsets from the voxel's min corner [cm]
};
static_assert(sizeof(FrameVoxel) == 14, "FrameVoxel is a packed 14-byte record");

struct FrameRecord {
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();  ///< sensor origin in the map frame [m]
  VoxelKey origin_key;          ///< voxel of origin_m: the records' keys are relative to it
  std::uint32_t seq = 0;        ///< sequence number (1, 2, ...), 0 = slot unused
  std::uint32_t point_count = 0;  ///< points the frame put into the grid
  std::uint32_t voxel_count = 0;  ///< records in the frame's slot
};

class FrameRing {
 public:
  /// frames.size() = N_sw; voxels.size() = N_sw * voxels_per_frame.
  Status init(Span<FrameRecord> frames, Span<FrameVoxel> voxels, std::uint32_t voxels_per_frame);
  void clear();

  std::uint32_t capacity_frames() const { return static_cast<std::uint32_t>(frames_.size()); }
  std::uint32_t voxels_per_frame() const { return voxels_per_frame_; }
  std::uint32_t size() const { return size_; }
  bool full() const { return size_ == capacity_frames(); }

  /// i = 0 is the oldest frame in the window.
  const FrameRecord& frame(std::uint32_t i) const { return frames_[slot_of(i)]; }
  Span<const FrameVoxel> frame_voxels(std::uint32_t i) const {
    const std::uint32_t s = slot_of(i);
    return Span<const FrameVoxel>(voxels_.data() + std::size_t{s} * voxels_per_frame_, frames_[s].voxel_count);
  }
  /// The window's records oldest first as at most two contiguous runs (the ring
  /// wraps once): frames(0) then frames(1), no modulo per frame for loops over
  /// the whole window (rule (b)'s column view reads every origin).
  Span<const FrameRecord> run(int which) const {
    const std::uint32_t cap = capacity_frames();
    const std::uint32_t first = size_ < cap - head_ ? size_ : cap - head_;
    return which == 0 ? Span<const FrameRecord>(frames_.data() + head_, first)
                      : Span<const FrameRecord>(frames_.data(), size_ - first);
  }
  /// Absolute voxel key of record v of frame f.
  static VoxelKey key_of(const FrameRecord& f, const FrameVoxel& v) {
    return VoxelKey{f.origin_key.x + v.dk[0], f.origin_key.y + v.dk[1], f.origin_key.z + v.dk[2]};
  }
  /// Slot that push_back() will fill; only valid when !full().
  FrameRecord& next_record() { return frames_[slot_of(size_)]; }
  FrameVoxel* next_voxels() { return voxels_.data() + std::size_t{slot_of(size_)} * voxels_per_frame_; }
  void push_back() { ++size_; }
  void pop_front() {
    frames_[head_] = FrameRecord{};
    head_ = (head_ + 1) % capacity_frames();
    --size_;
  }

 private:
  std::uint32_t slot_of(std::uint32_t i) const { return (head_ + i) % capacity_frames(); }
  Span<FrameRecord> frames_;
  Span<FrameVoxel> voxels_;
  std::uint32_t voxels_per_frame_ = 0;
  std::uint32_t head_ = 0;
  std::uint32_t size_ = 0;
};

/// Records needed for a voxel with `count` points of one frame whose offset
/// sums are `sum_cm`: each record's count and sums must fit 16 bits. 0 when the
/// sums cannot be stored (a negative one: offsets from the voxel's min corner
/// are >= 0 by construction, so the caller refuses such a voxel rather than
/// store something evict would not undo).
inline std::uint32_t frame_voxel_records(std::uint32_t count, const std::int32_t sum_cm[3]) {
  std::uint32_t n = (count + 65534u) / 65535u;
  for (int a = 0; a < 3; ++a) {
    if (sum_cm[a] < 0) return 0u;
    const std::uint32_t need = (static_cast<std::uint32_t>(sum_cm[a]) + 65534u) / 65535u;
    n = need > n ? need : n;
  }
  return n == 0 ? 1u : n;
}

/// Writes the n = frame_voxel_records() records of one voxel: count and sums
/// spread evenly (exact totals; evict subtracts every record, so how a voxel's
/// totals are split between its records does not matter). dk is the voxel key
/// minus the frame's origin key, each within int16 (insert_frame's range limit).
/// It comes in as 32-bit values, not an int16 array: insert_frame's int16
/// array on the stack was written with three 2-byte stores and read back by a
/// 4-byte load, a failed store forward on every voxel of every frame (5 % of
/// insert_frame's samples in perf, session 26).
inline void frame_voxel_split(const VoxelKey& dk, std::uint32_t count, const std::int32_t sum_cm[3],
                              std::uint32_t n, FrameVoxel* out) {
  // Field by field from the 32-bit values: through a local int16 array gcc -O2
  // still built the record on the stack and copied it with the same 4-byte load.
  const auto set_key = [&dk](FrameVoxel* v) {
    v->dk[0] = static_cast<std::int16_t>(dk.x);
    v->dk[1] = static_cast<std::int16_t>(dk.y);
    v->dk[2] = static_cast<std::int16_t>(dk.z);
  };
  if (n == 1) {  // nearly every voxel: no runtime divisions (four per record below)
    FrameVoxel& v = out[0];
    set_key(&v);
    for (int a = 0; a < 3; ++a) v.sum_cm[a] = static_cast<std::uint16_t>(sum_cm[a]);
    v.count = static_cast<std::uint16_t>(count);
    return;
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    FrameVoxel& v = out[i];
    set_key(&v);
    for (int a = 0; a < 3; ++a) {
      const auto s = static_cast<std::uint32_t>(sum_cm[a]);
      v.sum_cm[a] = static_cast<std::uint16_t>(s / n + (i < s % n ? 1u : 0u));
    }
    v.count = static_cast<std::uint16_t>(count / n + (i < count % n ? 1u : 0u));
  }
}

}  // namespace skyray
