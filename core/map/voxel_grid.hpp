// Static spatial hash grid: a fixed-size open-addressing table of voxels with
// per-voxel point counts and exact integer centroid sums, plus a torus of
// "bricks" (8x8x8 voxels) counting occupied voxels so a ray can skip empty
// space without touching the table. Updated in O(points) on insert/evict,
// never rebuilt. Storage is owned by the caller (ETL vector_ext / libswiftnav
// fifo style); the grid never allocates.
//
// Full policy: a new voxel is refused (and counted) when the table is above
// max_load or no free slot lies within max_probe of its home slot. Lookups
// probe at most max_probe + 1 slots. Deletion is backward-shift (no
// tombstones), which only moves entries closer to home, so the probe bound
// keeps holding.
#pragma once
#include <cstdint>

#include "core/common/always_inline.hpp"
#include "core/common/span.hpp"
#include "core/common/status.hpp"
#include "core/map/voxel_key.hpp"

namespace skyray {

/// One table slot, 40 bytes.
struct VoxelSlot {
  std::uint64_t key = kEmptyVoxelWord;  ///< pack_voxel_key(), kEmptyVoxelWord = free slot
  std::uint32_t count = 0;              ///< points of the window inside this voxel
  std::uint32_t hit_seq = 0;            ///< sequence number of the newest frame that hit it
  /// Frame whose beam crossed the voxel after its last hit (carving); 0 = not
  /// carved. A new hit resets it: the newest evidence wins. Read only as
  /// "!= 0", so the carve may skip a voxel already carved (carve_beam).
  std::uint32_t free_seq = 0;
  /// Newest frame whose beam crossed the (empty) voxel directly above; 0 = never
  /// (beyond-paper (b): "is the space above this column observed?").
  std::uint32_t above_free_seq = 0;
  std::int32_t sum_cm[3] = {0, 0, 0};   ///< sum of point offsets from the voxel's min corner [cm]
  /// First frame of the voxel's current presence: set when it is created or hit
  /// again after being carved. hit_seq - first_seq short = a transient return
  /// (beyond-paper (a): a moving object's trail, see MapParams::transient_removal).
  std::uint32_t first_seq = 0;
};
/// first_seq of a voxel retired as a transient return (not seen free by a beam:
/// the unobserved-space rule must not take it as an observation).
constexpr std::uint32_t kRetiredTransientSeq = 0xFFFFFFFFu;
static_assert(sizeof(VoxelSlot) == 40, "slot layout");

/// Brick torus: 128 x 128 x 32 bricks of 8^3 voxels (512 m x 512 m x 128 m at 0.5 m).
/// Aliasing bricks share a counter, which only makes skipping less frequent, never wrong.
constexpr int kBrickShift = 3;
constexpr std::uint32_t kBrickDimX = 128, kBrickDimY = 128, kBrickDimZ = 32;
constexpr std::uint32_t kBrickCells = kBrickDimX * kBrickDimY * kBrickDimZ;
/// Height histogram of occupied voxels (for "stop above the map's top"), clamped.
constexpr std::int32_t kHeightLevels = 4096;
static_assert(kBrickDimZ == 32, "a column's brick levels are one 32-bit word");
/// Torus levels bz_lo..bz_hi (brick z coordinates, unbounded) as bits of a
/// column word: all 32 when the range wraps the torus, none when it is empty.
inline std::uint32_t brick_level_mask(std::int32_t bz_lo, std::int32_t bz_hi) {
  if (bz_lo > bz_hi) return 0u;
  if (bz_hi - bz_lo >= static_cast<std::int32_t>(kBrickDimZ) - 1) return ~0u;
  const auto lo = static_cast<std::uint32_t>(bz_lo) & (kBrickDimZ - 1);
  const std::uint32_t run = (1u << (static_cast<std::uint32_t>(bz_hi - bz_lo) + 1u)) - 1u;  // 1..31 bits
  return (run << lo) | (lo == 0 ? 0u : run >> (kBrickDimZ - lo));
}

/// Effective counts are kept per voxel in 4 bits; this value means "15 or
/// more": the exact count is in the voxel's slot.
constexpr std::uint32_t kNibbleSaturated = 15;

/// One occupied brick: which of its 512 voxels hold points, and each voxel's
/// effective count (carved = 0) in a saturating nibble. A march step then
/// reads its 8 (or 27) neighbour counts from one cached brick instead of
/// probing the big table per voxel (session-1 perf: the probes and their
/// neighbourhood loops were most of the LOS time). Exact, no torus aliasing.
struct BrickSlot {
  std::uint64_t key = kEmptyVoxelWord;  ///< pack_voxel_key(brick coordinates)
  std::uint32_t count = 0;              ///< occupied voxels in the brick
  std::uint32_t pad = 0;
  /// Occupancy, bit (z&7) + 8 (x&7) + 64 (y&7): a voxel column (fixed x, y) is
  /// one byte, so the column walks of (b) read it with one shift (column_bits).
  std::uint64_t bits[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  std::uint8_t nibbles[256] = {};  ///< effective count of voxel i in nibble i (low nibble = even i), saturated at 15
};
static_assert(sizeof(BrickSlot) == 336, "brick slot layout");

inline VoxelKey brick_of(const VoxelKey& k) { return VoxelKey{k.x >> kBrickShift, k.y >> kBrickShift, k.z >> kBrickShift}; }
/// Index of voxel k inside its brick: z fastest, then x, then y (the layout of
/// BrickSlot::bits and nibbles).
inline std::uint32_t bit_in_brick(const VoxelKey& k) {
  return static_cast<std::uint32_t>((k.z & 7) | ((k.x & 7) << 3) | ((k.y & 7) << 6));
}
inline bool brick_has(const BrickSlot& b, const VoxelKey& k) {
  const std::uint32_t i = bit_in_brick(k);
  return ((b.bits[i >> 6] >> (i & 63)) & 1u) != 0;
}
/// Occupancy of k's (x, y) column in brick b as 8 bits: bit i is the voxel at
/// z index (k.z & ~7) + i. With z fastest in the layout the column is byte
/// (x & 7) of word (y & 7): one shift replaces up to 8 brick_has() tests in the
/// column walks (with z-major layers it was an 8-step gather, 9 % of the insert's
/// instructions through the carving beams).
inline std::uint32_t column_bits(const BrickSlot& b, const VoxelKey& k) {
  return static_cast<std::uint32_t>((b.bits[k.y & 7] >> ((k.x & 7) * 8)) & 0xFFu);
}
/// Bits lo..hi (0 <= lo <= hi + 1, hi <= 30) set; empty when lo > hi.
constexpr std::uint32_t bit_range(int lo, int hi) {
  return lo > hi ? 0u : ((2u << hi) - 1u) & ~((1u << lo) - 1u);
}
/// Index of the highest set bit of a non-zero x (x < 2^16 without the builtin).
inline int highest_bit(std::uint32_t x) {
#if defined(__GNUC__)
  return 31 - __builtin_clz(x);
#else
  int i = 15;
  while ((x >> i) == 0) --i;
  return i;
#endif
}

/// Effective count of voxel k (in brick b) saturated at kNibbleSaturated.
inline std::uint32_t brick_nibble(const BrickSlot& b, const VoxelKey& k) {
  const std::uint32_t i = bit_in_brick(k);
  return (static_cast<std::uint32_t>(b.nibbles[i >> 1]) >> ((i & 1u) * 4u)) & 15u;
}

struct VoxelGridStats {
  std::uint32_t occupied_voxels = 0;
  std::uint64_t refused_points = 0;   ///< points whose voxel could not be created (full policy)
  std::uint32_t longest_probe = 0;    ///< worst home distance seen on insert [slots]
};

class VoxelGrid {
 public:
  /// slots.size() and brick_slots.size() must be powers of two >= 64; bricks.size() == kBrickCells.
  /// A voxel whose brick cannot be registered (brick table past max_load) is refused like a full table.
  Status init(Span<VoxelSlot> slots, Span<std::uint32_t> bricks, Span<BrickSlot> brick_slots, std::uint32_t max_probe,
              double max_load);
  void clear();

  /// Adds n points with offset sum s_cm to voxel k, stamping hit_seq. Returns
  /// kCapacityExceeded (nothing changed) under the full policy. above_free: also
  /// record, as mark_above_free() would, that frame seq saw the voxel above k
  /// free, in the same slot access (insert's field-of-view mark, beyond-paper (b)).
  Status add(const VoxelKey& k, std::uint32_t n, const std::int32_t s_cm[3], std::uint32_t seq,
             bool above_free = false);
  /// Removes what add() put there. kNotFound / kInvalidArgument mean an inconsistency.
  Status remove(const VoxelKey& k, std::uint32_t n, const std::int32_t s_cm[3]);
  /// Marks an existing voxel observed-free by frame seq (no-op when absent or
  /// when frame seq itself hit it). Returns true when the voxel exists.
  bool carve(const VoxelKey& k, std::uint32_t seq);
  /// Marks voxel k observed-free by frame now_seq when its whole presence was
  /// frame_seq alone or a run of at most max_span_frames frames ending there, i.e.
  /// no later frame confirmed it (a moving object's trail). Returns true when retired.
  bool retire_transient(const VoxelKey& k, std::uint32_t frame_seq, std::uint32_t max_span_frames,
                        std::uint32_t now_seq);
  /// Records that frame seq saw the voxel above k free (no-op when k is absent).
  void mark_above_free(const VoxelKey& k, std::uint32_t seq);
  /// The same for a voxel the caller knows is occupied (it read k's bit in k's
  /// brick): skips the brick probe of the occupancy test, one of the two random
  /// table accesses of a mark (the carving beams mark thousands per frame).
  void mark_above_free_occupied(const VoxelKey& k, std::uint32_t seq) { mark_above_free_word(pack_voxel_key(k), seq); }
  /// mark_above_free_occupied() of the voxel whose pack_voxel_key() is w.
  void mark_above_free_word(std::uint64_t w, std::uint32_t seq);

  const VoxelSlot* find(const VoxelKey& k) const;
  /// Hints the cache about the slot and brick an add/remove of k will touch
  /// (a no-op where the compiler has no prefetch). Forced inline: gcc 12 finds
  /// a function made only of __builtin_prefetch "const" (no side effects) and
  /// then deletes its calls as unused; until session 23 the insert's and
  /// evict's prefetches were not in the binary at all (objdump: no prefetcht0).
  SKYRAY_ALWAYS_INLINE void prefetch(const VoxelKey& k) const {
#if defined(__GNUC__)
    // Both cache lines of the slot: a 40-byte slot straddles two for half of
    // the homes, and add() writes its tail (session 24: whole epoch, 8 + 8
    // pinned alternating rounds, min 25.1 / 24.0 -> 23.7 / 23.3 ms).
    prefetch_slot(pack_voxel_key(k));
    // The brick's key (the probe) and k's nibble, 80-336 bytes further on
    // (another cache line for all but a few voxels of the brick).
    const BrickSlot& b = brick_slots_[brick_home(pack_voxel_key(brick_of(k)))];
    __builtin_prefetch(&b);
    __builtin_prefetch(&b.nibbles[bit_in_brick(k) >> 1]);
#else
    (void)k;
#endif
  }
  /// Hints the cache about the table slot(s) where a lookup of voxel word w starts
  /// (a slot may straddle two cache lines).
  SKYRAY_ALWAYS_INLINE void prefetch_slot(std::uint64_t w) const {
#if defined(__GNUC__)
    const VoxelSlot* s = &slots_[home(w)];
    __builtin_prefetch(s);
    __builtin_prefetch(reinterpret_cast<const char*>(s) + sizeof(VoxelSlot) - 1);
#else
    (void)w;
#endif
  }
  /// Count as the queries see it: 0 when carved after its last hit (beyond-paper (a)).
  std::uint32_t effective_count(const VoxelKey& k) const {
    if (!voxel_occupied(k)) return 0;
    const VoxelSlot* s = find(k);
    return s == nullptr ? 0u : effective_count(*s);
  }
  static std::uint32_t effective_count(const VoxelSlot& s) { return s.free_seq != 0 ? 0u : s.count; }
  /// The occupied brick holding voxel k, or nullptr (exact).
  const BrickSlot* find_brick(const VoxelKey& k) const;
  /// True when voxel k holds points (raw, before carving); exact.
  bool voxel_occupied(const VoxelKey& k) const {
    if (!brick_occupied(k)) return false;
    const BrickSlot* b = find_brick(k);
    return b != nullptr && brick_has(*b, k);
  }
  /// True when the brick (torus cell) of k holds at least one occupied voxel.
  /// Read from the cell's column word (column_levels_, an exact mirror of
  /// bricks_ != 0: 64 KB for the whole torus) rather than from the cell's
  /// counter in the 2 MB bricks_: after a GNSS epoch's ten inserts the marches
  /// find the counters out of cache (perf, session 24: the counter's load was
  /// the hottest instruction of the cold epoch's march).
  bool brick_occupied(const VoxelKey& k) const {
    const auto bz = static_cast<std::uint32_t>(k.z >> kBrickShift) & (kBrickDimZ - 1);
    return ((column_levels(k.x >> kBrickShift, k.y >> kBrickShift) >> bz) & 1u) != 0;
  }
  /// Highest occupied voxel z index (clamped to the histogram; conservative). Empty map: INT32_MIN/2.
  std::int32_t top_z_index() const;
  /// Brick levels holding voxels in the torus column of brick (bx, by): bit
  /// (bz & 31) set while that brick cell counts any (exact mirror of the torus,
  /// so torus aliases in z and in x, y show as occupied). The ray march's
  /// local-top exit reads it: a climbing ray with nothing left ahead at or above
  /// its height stops as it would at the map's top.
  std::uint32_t column_levels(std::int32_t bx, std::int32_t by) const {
    return column_levels_[(static_cast<std::uint32_t>(bx) & (kBrickDimX - 1)) +
                          kBrickDimX * (static_cast<std::uint32_t>(by) & (kBrickDimY - 1))];
  }
  const VoxelGridStats& stats() const { return stats_; }
  std::uint32_t capacity() const { return static_cast<std::uint32_t>(slots_.size()); }
  std::uint32_t occupied_bricks() const { return brick_count_; }
  std::uint32_t brick_capacity() const { return static_cast<std::uint32_t>(brick_slots_.size()); }
  Span<const VoxelSlot> slots() const { return Span<const VoxelSlot>(slots_.data(), slots_.size()); }
  void count_refused(std::uint64_t n) { stats_.refused_points += n; }

  static std::uint32_t brick_index(const VoxelKey& k) {
    const auto bx = static_cast<std::uint32_t>(k.x >> kBrickShift) & (kBrickDimX - 1);
    const auto by = static_cast<std::uint32_t>(k.y >> kBrickShift) & (kBrickDimY - 1);
    const auto bz = static_cast<std::uint32_t>(k.z >> kBrickShift) & (kBrickDimZ - 1);
    return bx + kBrickDimX * (by + kBrickDimY * bz);
  }

 private:
  std::uint32_t home(std::uint64_t w) const { return static_cast<std::uint32_t>(hash_voxel_word(w)) & mask_; }
  std::int64_t find_index(std::uint64_t w) const;
  /// The slot of occupied voxel k and its brick, or nullptr.
  VoxelSlot* occupied_slot(const VoxelKey& k, BrickSlot** brick);
  void erase_at(std::uint32_t i);
  BrickSlot* brick_for_insert(const VoxelKey& k);
  /// The brick of an occupied voxel, through a one-entry cache (insert, evict
  /// and carving visit voxels in scan order, so consecutive calls mostly share a brick).
  BrickSlot* brick_of_voxel(const VoxelKey& k);
  void brick_clear_bit(const VoxelKey& k);
  static void set_nibble(BrickSlot* b, const VoxelKey& k, std::uint32_t effective);
  std::uint32_t brick_home(std::uint64_t w) const { return static_cast<std::uint32_t>(hash_voxel_word(w)) & brick_mask_; }
  static std::int32_t height_level(std::int32_t z) {
    const std::int32_t l = z + kHeightLevels / 2;
    return l < 0 ? 0 : (l >= kHeightLevels ? kHeightLevels - 1 : l);
  }

  Span<VoxelSlot> slots_;
  Span<std::uint32_t> bricks_;
  Span<BrickSlot> brick_slots_;
  std::uint32_t brick_mask_ = 0;
  std::uint64_t cached_brick_key_ = kEmptyVoxelWord;  ///< brick_of_voxel() cache; reset when bricks move
  BrickSlot* cached_brick_ = nullptr;
  std::uint32_t brick_count_ = 0;
  std::uint32_t max_bricks_ = 0;
  std::uint32_t mask_ = 0;
  std::uint32_t max_probe_ = 0;
  std::uint32_t max_voxels_ = 0;
  std::uint32_t height_count_[kHeightLevels] = {};
  /// Per torus brick column, bit (bz & 31) set while that brick cell counts
  /// voxels (an exact mirror of bricks_ != 0): column_levels().
  std::uint32_t column_levels_[kBrickDimX * kBrickDimY] = {};
  void brick_cell_filled(const VoxelKey& k) { column_levels_[column_index(k)] |= level_bit(k); }
  void brick_cell_emptied(const VoxelKey& k) { column_levels_[column_index(k)] &= ~level_bit(k); }
  // The torus cell's column and level, from brick_index() (x fastest, z slowest).
  static std::uint32_t column_index(const VoxelKey& k) { return brick_index(k) % (kBrickDimX * kBrickDimY); }
  static std::uint32_t level_bit(const VoxelKey& k) { return 1u << (brick_index(k) / (kBrickDimX * kBrickDimY)); }
  std::int32_t top_level_ = -1;
  VoxelGridStats stats_;
};

}  // namespace skyray
