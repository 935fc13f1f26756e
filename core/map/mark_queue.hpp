// MarkQueue: a short FIFO in front of the voxel table for the "observed above"
// marks that carving writes (beyond-paper (b), VoxelGrid::mark_above_free_word).
//
// Why: each mark is a probe into a table of tens of MB at a scattered slot, and
// the carving beams write about 10^4 of them per frame. Called in place, every
// one stalled on its cache miss: in a wall-clock profile (perf, cpu-clock, the
// 10 s `medium` drive replayed by `skyray run`) the probe was 11 % of the whole
// run, more than the DDA steps of carving. Queued, the slot is prefetched when
// the mark is queued and written kDepth marks later, so the miss overlaps with
// the traversal in between.
//
// Exact: the queue is drained before carve_frame() returns, nothing adds or
// removes voxels while it runs, and a mark only raises above_free_seq to this
// frame's seq, so the order of the writes does not change the grid.
#pragma once
#include <array>
#include <cstdint>

#include "core/map/voxel_grid.hpp"

namespace skyray {

template <std::uint32_t kDepth>
class MarkQueue {
  static_assert(kDepth >= 1 && (kDepth & (kDepth - 1)) == 0, "queue depth: a power of two");

 public:
  MarkQueue() { words_.fill(kEmptyVoxelWord); }

  /// Queues the mark of voxel word w (an occupied voxel) by frame seq; writes the
  /// one queued kDepth marks ago. Every mark between two drain() calls must carry
  /// the same seq (one carve_frame()).
  void push(VoxelGrid* grid, std::uint64_t w, std::uint32_t seq) {
    grid->prefetch_slot(w);
    const std::uint64_t due = words_[head_];
    words_[head_] = w;
    head_ = (head_ + 1) & (kDepth - 1);
    if (due != kEmptyVoxelWord) grid->mark_above_free_word(due, seq);
  }
  /// Writes every queued mark; the queue is empty afterwards.
  void drain(VoxelGrid* grid, std::uint32_t seq) {
    for (std::uint64_t& w : words_) {
      if (w != kEmptyVoxelWord) grid->mark_above_free_word(w, seq);
      w = kEmptyVoxelWord;
    }
    head_ = 0;
  }
  bool empty() const {
    for (const std::uint64_t w : words_)
      if (w != kEmptyVoxelWord) return false;
    return true;
  }

 private:
  std::array<std::uint64_t, kDepth> words_{};
  std::uint32_t head_ = 0;
};

}  // namespace skyray
