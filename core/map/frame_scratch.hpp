// Per-frame grouping table: collects the points of one frame by voxel so the
// big grid is touched once per voxel, not once per point, on insert and on
// evict. Generation stamps make reset O(1). Caller-owned storage.
#pragma once
#include <cstdint>

#include "core/common/span.hpp"
#include "core/common/status.hpp"
#include "core/map/voxel_key.hpp"

namespace skyray {

struct ScratchEntry {
  std::uint64_t key = kEmptyVoxelWord;
  std::uint32_t gen = 0;
  std::uint32_t count = 0;
  std::int32_t sum_cm[3] = {0, 0, 0};
  std::uint32_t flags = 0;  ///< bit 0: refused by the grid
};

class FrameScratch {
 public:
  /// table.size(): power of two, >= 2 * max distinct keys per frame; used.size() >= max keys.
  Status init(Span<ScratchEntry> table, Span<std::uint32_t> used);
  void reset();
  /// Adds one point; returns the entry or nullptr when the key budget is exhausted.
  ScratchEntry* add(std::uint64_t key, const std::int32_t off_cm[3]);
  /// True if the key was already present (downsampling use: insert-if-absent).
  bool test_and_set(std::uint64_t key);
  ScratchEntry* find(std::uint64_t key);
  std::uint32_t size() const { return n_used_; }
  ScratchEntry& entry(std::uint32_t i) { return table_[used_[i]]; }

 private:
  ScratchEntry* slot_for(std::uint64_t key, bool* created);
  Span<ScratchEntry> table_;
  Span<std::uint32_t> used_;
  std::uint32_t mask_ = 0;
  std::uint32_t gen_ = 0;
  std::uint32_t n_used_ = 0;
};

}  // namespace skyray
