// Per-frame grouping table: collects the points of one frame by voxel so the
// big grid is touched once per voxel, not once per point, on insert and on
// evict. Caller-owned storage.
//
// Layout (why): a 4-byte index table (power of two, load <= 1/2) points into a
// dense array of entries in creation order. For a 65 k-point sweep the index is
// 512 KB and the ~15 k live entries ~0.6 MB, so grouping runs out of L2; the
// former table of 40-byte entries was 5 MB and missed cache on nearly every
// point (session-4 perf: a quarter of the insert time). Reset clears only the
// index slots that were used, O(distinct keys).
#pragma once
#include <cstdint>

#include "core/common/span.hpp"
#include "core/common/status.hpp"
#include "core/map/voxel_key.hpp"

namespace skyray {

/// Flag bits of ScratchEntry::flags.
enum ScratchFlag : std::uint32_t {
  kScratchRefused = 1u,         ///< the grid refused the voxel (full policy)
  kScratchFovInside = 2u,       ///< a point of the voxel had field of view above it (beyond-paper (b))
  kScratchFovEdge = 4u,         ///< a point of the voxel lay at the top beam's edge
  kScratchStored = 8u,          ///< added to the grid (its slot's hit_seq is this frame's)
};

struct ScratchEntry {
  std::uint64_t key = kEmptyVoxelWord;
  std::uint32_t count = 0;
  std::uint32_t slot = 0;       ///< index-table slot
  std::int32_t sum_cm[3] = {0, 0, 0};
  std::uint32_t flags = 0;      ///< ScratchFlag bits
};

class FrameScratch {
 public:
  /// index.size(): power of two >= 2 * entries.size(); entries.size() = max distinct keys.
  Status init(Span<std::uint32_t> index, Span<ScratchEntry> entries);
  void reset();
  /// Adds one point; returns the entry or nullptr when the key budget is exhausted.
  /// A small direct-mapped cache of recent keys is checked before the hash
  /// probe: a laser's next return (one firing later, 32 returns on in a
  /// Velodyne sweep) mostly falls in the same voxel, while the returns in
  /// between are the other lasers' (interleaved elevations, other voxels), so
  /// the last key alone hit 8 % of the adds and 64 slots hit 82 % (callgrind,
  /// the bench street, session 20), sparing the probe's two random loads.
  ScratchEntry* add(std::uint64_t key, const std::int32_t off_cm[3]) {
    RecentSlot& r = recent_[recent_slot(key)];
    ScratchEntry* e = r.key == key ? &entries_[r.entry] : add_slow(key, &r);
    if (e != nullptr) accumulate(e, off_cm);
    return e;
  }
  /// True if the key was already present (downsampling use: insert-if-absent).
  bool test_and_set(std::uint64_t key);
  ScratchEntry* find(std::uint64_t key);
  std::uint32_t size() const { return n_used_; }
  /// Distinct keys it can hold (entries.size() of init).
  std::uint32_t capacity() const { return static_cast<std::uint32_t>(entries_.size()); }
  ScratchEntry& entry(std::uint32_t i) { return entries_[i]; }

 private:
  ScratchEntry* slot_for(std::uint64_t key, bool* created);
  struct RecentSlot {
    std::uint64_t key = kEmptyVoxelWord;
    std::uint32_t entry = 0;
  };
  static constexpr unsigned kRecentBits = 6;
  /// One Fibonacci multiply, not direct_mapped_slot(): a sweep's keys in flight
  /// are near-arithmetic runs, which it spreads evenly over the slots (82 % hits
  /// on the bench street against 74 % with the two-multiply hash).
  static std::uint32_t recent_slot(std::uint64_t key) {
    return static_cast<std::uint32_t>((key * 0x9E3779B97F4A7C15ULL) >> (64 - kRecentBits));
  }
  ScratchEntry* add_slow(std::uint64_t key, RecentSlot* r);
  void clear_recent() {
    for (RecentSlot& r : recent_) r = RecentSlot{};
  }
  ScratchEntry* new_entry(std::uint64_t key, std::uint32_t slot);
  static void accumulate(ScratchEntry* e, const std::int32_t off_cm[3]) {
    ++e->count;
    for (int a = 0; a < 3; ++a) e->sum_cm[a] += off_cm[a];
  }
  Span<std::uint32_t> index_;  ///< 0 = free, else entry index + 1
  Span<ScratchEntry> entries_;
  std::uint32_t mask_ = 0;
  std::uint32_t n_used_ = 0;
  RecentSlot recent_[1 << kRecentBits];  ///< keys of recent add()s, emptied by reset()
};

}  // namespace skyray
