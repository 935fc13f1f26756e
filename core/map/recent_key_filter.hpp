// RecentKeyFilter: a direct-mapped set of recently seen voxel words, with a
// fixed size in the type. It remembers "this key was already handled" for as
// long as no other key lands in its slot; a miss only costs the work the
// filter would have saved, so the answer never depends on the size.
//
// Why: a frame's carving beams mark the tops of the columns they pass over
// (beyond-paper (b)); the 32 beams of one firing cross the same columns near
// the sensor, so about 88 % of a frame's ~49 k marks hit a voxel the same frame
// already marked (10 s `medium` drive, 4.87 M marks, 4.27 M repeats). Each mark
// is a probe into a table of tens of MB; a 512-slot filter (4 KB) answers 80 %
// of them. The repeats come within a few beams of each other, so a larger
// filter gains little: 4096 slots saved 0.4 % more instructions but took enough
// L1 to add 5 % D1 misses (callgrind's cache model).
#pragma once
#include <array>
#include <cstdint>

#include "core/map/voxel_key.hpp"

namespace skyray {

template <unsigned kLog2Slots>
class RecentKeyFilter {
  static_assert(kLog2Slots >= 4 && kLog2Slots <= 20, "filter size: 16 .. 1 M slots");

 public:
  static constexpr std::uint32_t kSlots = 1u << kLog2Slots;

  RecentKeyFilter() { clear(); }
  void clear() { words_.fill(kEmptyVoxelWord); }
  /// True when w is remembered; otherwise remembers it (forgetting the key that
  /// held its slot) and returns false. kEmptyVoxelWord is never a voxel's word.
  bool test_and_set(std::uint64_t w) {
    const std::uint32_t i = slot(w);
    if (words_[i] == w) return true;
    words_[i] = w;
    return false;
  }
  /// True when w is remembered (no change).
  bool contains(std::uint64_t w) const { return words_[slot(w)] == w; }

 private:
  /// Multiply, fold, multiply; the top bits index the slot. A single Fibonacci
  /// multiply left half the slots of a patch of neighbouring columns unused (x
  /// and y sit 21 bits apart in the packed word); this spreads them like a
  /// uniform hash (test_recent_key_filter), at two multiplies instead of
  /// splitmix's three steps.
  static std::uint32_t slot(std::uint64_t w) {
    constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ULL;
    w *= kGolden;
    w ^= w >> 32;
    w *= kGolden;
    return static_cast<std::uint32_t>(w >> (64 - kLog2Slots));
  }
  std::array<std::uint64_t, kSlots> words_;
};

}  // namespace skyray
