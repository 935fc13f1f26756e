#include "core/map/ray_marcher.hpp"

#include <cmath>
#include <limits>

#include "core/map/voxel_dda.hpp"

namespace skyray {
namespace {

bool finite_vec(const Eigen::Vector3d& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

/// Cache of brick lookups: consecutive steps mostly stay in a few bricks (and
/// the column look-down of (b) in the ones below), so most steps cost no hash
/// probe at all; voxel counts then come from the brick's nibbles.
/// Direct-mapped on the brick coordinates' low bits (x, y: 1 bit, z: 2 bits), so
/// a march's 2x2x2 block and a column walk 2-3 bricks down never evict each
/// other. It was a 4-entry move-to-front list: the column walks alternating with
/// the block kept reordering it, and the reordering stores were 15 % of
/// process_epoch's instructions (callgrind, 10 s medium drive).
class BrickCache {
 public:
  explicit BrickCache(const VoxelGrid& g) : g_(&g) {
    for (std::uint64_t& k : key_) k = kEmptyVoxelWord;
  }
  const BrickSlot* get(const VoxelKey& voxel) {
    const VoxelKey b = brick_of(voxel);
    // Brick coordinates packed into one word: one compare per lookup.
    const std::uint64_t w = pack_voxel_key(b);
    const auto i = static_cast<std::uint32_t>((b.x & 1) | ((b.y & 1) << 1) | ((b.z & 3) << 2));
    if (key_[i] != w) {
      key_[i] = w;
      slot_[i] = g_->brick_occupied(voxel) ? g_->find_brick(voxel) : nullptr;
    }
    return slot_[i];
  }
  /// Exact effective count of voxel k: the nibble, or the slot when it saturated.
  std::uint32_t effective(const VoxelKey& k) {
    const BrickSlot* b = get(k);
    if (b == nullptr) return 0u;
    const std::uint32_t c = brick_nibble(*b, k);
    if (c < kNibbleSaturated) return c;
    const VoxelSlot* s = g_->find(k);
    return s == nullptr ? 0u : VoxelGrid::effective_count(*s);
  }
  /// The nibble alone: a lower bound of the effective count (exact below kNibbleSaturated).
  std::uint32_t nibble(const VoxelKey& k) {
    const BrickSlot* b = get(k);
    return b == nullptr ? 0u : brick_nibble(*b, k);
  }

 private:
  static constexpr int kEntries = 16;
  const VoxelGrid* g_;
  std::uint64_t key_[kEntries];
  const BrickSlot* slot_[kEntries] = {};
};

/// True when the empty voxel k sits right above an occupied column whose top
/// was never observed free in the window (beyond-paper (b)).
// True when a brick below k's brick, within the column depth the unobserved rule
// looks down, holds points (torus-aliased: may say true for nothing, never false
// for something). A climbing ray over such a brick cannot skip its own brick.
// One read of the column's brick-level word (VoxelGrid::column_levels mirrors
// brick_occupied exactly) instead of a lookup per brick below: a reflector
// leg's 80-voxel look-down spans 10 bricks.
std::uint32_t levels_below(const VoxelGrid& g, const VoxelKey& k, std::uint32_t depth_voxels) {
  const auto n = static_cast<std::int32_t>((depth_voxels + (1u << kBrickShift) - 1) >> kBrickShift);
  const std::int32_t bz = k.z >> kBrickShift;
  return g.column_levels(k.x >> kBrickShift, k.y >> kBrickShift) & brick_level_mask(bz - n, bz - 1);
}

bool column_bricks_below(const VoxelGrid& g, const VoxelKey& k, std::uint32_t depth_voxels) {
  return levels_below(g, k, depth_voxels) != 0u;
}

/// The (x, y) voxel columns of brick b that hold any occupied voxel, as bit
/// (x & 7) + 8 (y & 7): per 64-bit layer word (one byte per x column, z bits),
/// its non-zero bytes folded to their low bits and gathered into one byte.
inline std::uint64_t occupied_columns(const BrickSlot& b) {
  std::uint64_t m = 0;
  for (int y = 0; y < 8; ++y) {
    std::uint64_t t = b.bits[y];
    t |= t >> 4;
    t |= t >> 2;
    t |= t >> 1;
    t &= 0x0101010101010101ULL;
    m |= ((t * 0x0102040810204080ULL) >> 56) << (8 * y);
  }
  return m;
}

/// True when the occupied column whose top voxel is `top` stands on the ground:
/// a chain of voxels with a non-zero effective count from the top down to the
/// voxel `foot`, no two of them more than max_gap + 1 apart. A carved or
/// retired voxel is a gap. Walks the column's 8 occupancy bits per brick like
/// unobserved_above_column; at most (top - foot) + max_gap + 1 voxels.
bool column_stands_on_ground(const MapParams& prm, const VoxelKey& top, std::int32_t foot, BrickCache* cache) {
  const auto max_step = static_cast<std::int32_t>(prm.grounded_column_max_gap_voxels) + 1;
  std::int32_t last = top.z;  // lowest voxel of the chain so far
  std::int32_t z = top.z - 1;  // next voxel to look at
  while (last > foot) {
    const std::int32_t z_min = last - max_step;  // lowest voxel that still continues the chain
    if (z < z_min) return false;
    const std::int32_t brick_lo = z & ~((1 << kBrickShift) - 1);
    const std::int32_t lo = brick_lo > z_min ? brick_lo : z_min;
    VoxelKey k{top.x, top.y, z};
    const BrickSlot* b = cache->get(k);
    std::uint32_t col = b == nullptr ? 0u : column_bits(*b, k) & bit_range(lo - brick_lo, z - brick_lo);
    bool found = false;
    while (col != 0) {
      const int bit = highest_bit(col);
      col &= ~(1u << bit);
      k.z = brick_lo + bit;
      if (brick_nibble(*b, k) != 0) {
        found = true;
        break;
      }
    }
    if (found) {
      last = k.z;
      z = k.z - 1;
    } else {
      z = lo - 1;
    }
  }
  return true;
}

/// Whether rule (b)'s premise (the wall continues upward) may hold over the
/// occupied column whose unobserved top voxel is `top`: its top rises above
/// the tallest road vehicle if the window looked at it from far enough, and,
/// while the car moves, it stands on the ground (MapParams
/// unobserved_column_min_height_m / _min_view_m, unobserved_requires_grounded_column,
/// grounded_column_min_travel_m), both measured from the road under the window
/// frame nearest to the column.
bool column_may_continue_upward(const SlidingWindowMap& map, const MapParams& prm, const VoxelKey& top,
                                BrickCache* cache) {
  if (!prm.unobserved_requires_grounded_column && prm.unobserved_column_min_height_m <= 0.0) return true;
  const double v = prm.voxel_size_m;
  const SlidingWindowMap::ColumnView view = map.column_view((top.x + 0.5) * v, (top.y + 0.5) * v);
  const double road_z_m = view.road_z_m;
  if (prm.unobserved_column_min_height_m > 0.0 && view.farthest_m >= prm.unobserved_column_min_view_m &&
      (top.z + 1) * v <= road_z_m + prm.unobserved_column_min_height_m)
    return false;
  if (!prm.unobserved_requires_grounded_column ||
      map.recent_travel_m(prm.grounded_column_travel_frames) < prm.grounded_column_min_travel_m)
    return true;
  return column_stands_on_ground(prm, top, voxel_index(road_z_m + prm.grounded_column_foot_m, 1.0 / v), cache);
}

bool unobserved_above_column(const SlidingWindowMap& map, const MapParams& prm, const VoxelKey& k,
                             BrickCache* cache, VoxelKey* top_out) {
  const std::uint32_t depth = prm.unobserved_column_depth;
  const std::uint32_t oldest = map.ring().size() > 0 ? map.ring().frame(0).seq : 0u;
  const std::int32_t z_end = k.z - static_cast<std::int32_t>(depth);
  std::int32_t z = k.z - 1;
  // The column's occupied brick levels (VoxelGrid::column_levels): bricks
  // without one are passed without a cache lookup (a reflector leg looks 10
  // bricks down, and the direct-mapped cache holds 4 levels).
  const std::uint32_t levels = map.grid().column_levels(k.x >> kBrickShift, k.y >> kBrickShift);
  // Brick by brick: one cache lookup per brick, then the column's bits in it
  // (a deep column would otherwise cost a lookup per voxel at every step).
  while (z >= z_end) {
    const std::int32_t brick_lo = z & ~((1 << kBrickShift) - 1);  // lowest z index of this brick
    const std::int32_t lo = brick_lo > z_end ? brick_lo : z_end;
    if (((levels >> (static_cast<std::uint32_t>(z >> kBrickShift) & (kBrickDimZ - 1))) & 1u) == 0u) {
      z = brick_lo - 1;
      continue;
    }
    VoxelKey below{k.x, k.y, z};
    const BrickSlot* b = cache->get(below);
    if (b == nullptr) {
      z = brick_lo - 1;
      continue;
    }
    // The column's occupancy in this brick, limited to [lo, z]; its occupied
    // voxels are visited top-down by their highest set bit instead of testing
    // each voxel (the walk was ~15 % of the sweep's time in perf; same order,
    // so the same answer).
    std::uint32_t col = column_bits(*b, below) & bit_range(lo - brick_lo, z - brick_lo);
    while (col != 0) {
      const int top = highest_bit(col);
      col &= ~(1u << top);
      below.z = brick_lo + top;
      const VoxelSlot* s = map.grid().find(below);
      if (s == nullptr) continue;
      if (brick_nibble(*b, below) == 0) {
        // A transient return (a mover's trail) says nothing about the column: look further down.
        if (s->first_seq == kRetiredTransientSeq) continue;
        // An occupied voxel with effective count 0 was carved: a beam saw it free,
        // the column is observed here.
        return false;
      }
      // The top of this occupied column: observed if some beam of the window
      // crossed the voxel above it, or the field of view reached over it.
      if (s->above_free_seq != 0 && s->above_free_seq >= oldest) return false;
      *top_out = below;
      return column_may_continue_upward(map, prm, below, cache);
    }
    z = lo - 1;
  }
  return false;
}

/// Nibbles of brick voxel i and of the one above it (i + 1: z is fastest in the
/// brick layout; the caller ensures z & 7 <= 6) as one byte, voxel i in the low
/// half: one byte of the nibble array when i is even, the high half of one byte
/// and the low half of the next when it is odd.
inline std::uint32_t nibble_pair(const BrickSlot& b, std::uint32_t i) {
  const std::uint32_t byte = i >> 1;
  return (i & 1u) != 0 ? (std::uint32_t{b.nibbles[byte]} >> 4) | ((std::uint32_t{b.nibbles[byte + 1]} & 15u) << 4)
                       : std::uint32_t{b.nibbles[byte]};
}

/// Adds a nibble pair to a block sum; saturated: one of them is "15 or more".
inline void add_pair(std::uint32_t pair, std::uint32_t* n, bool* saturated) {
  const std::uint32_t lo = pair & 15u, hi = pair >> 4;
  *n += lo + hi;
  *saturated = *saturated || lo == kNibbleSaturated || hi == kNibbleSaturated;
}

/// Sum of the nibbles of the 2x2x2 block with base voxel k, all inside brick b
/// (the common case of a march step), and whether one of them saturated: the
/// block's four (x, y) columns are four nibble pairs. Eight brick_nibble()
/// calls, each with its own index arithmetic, were a quarter of the sweep's
/// march instructions.
inline std::uint32_t block2_nibble_sum(const BrickSlot& b, const VoxelKey& k, bool* saturated) {
  const std::uint32_t i0 = bit_in_brick(k);
  std::uint32_t n = 0;
  *saturated = false;
  for (std::uint32_t col = 0; col < 4; ++col) add_pair(nibble_pair(b, i0 + ((col & 1u) << 3) + ((col >> 1) << 6)), &n, saturated);
  return n;
}

/// The same for a block that spans two bricks along some axis (a third of the
/// steps): per (x, y) column one cached brick lookup, and a second one only
/// when the column's z pair itself crosses into the brick above. Asking the
/// cache for each of the 8 voxels, with the z crossing tested inside the loop,
/// was the march's slowest code (perf: a stall reloading the voxel key).
inline std::uint32_t block2_nibble_sum_across(BrickCache* cache, const VoxelKey& k, bool* saturated) {
  std::uint32_t n = 0;
  *saturated = false;
  if ((k.z & 7) != 7) {
    for (std::int32_t col = 0; col < 4; ++col) {
      const VoxelKey q{k.x + (col & 1), k.y + (col >> 1), k.z};
      const BrickSlot* bq = cache->get(q);
      if (bq != nullptr) add_pair(nibble_pair(*bq, bit_in_brick(q)), &n, saturated);
    }
  } else {
    for (std::int32_t col = 0; col < 4; ++col) {
      const VoxelKey q{k.x + (col & 1), k.y + (col >> 1), k.z};
      const VoxelKey up{q.x, q.y, k.z + 1};
      const BrickSlot* bq = cache->get(q);
      const BrickSlot* bu = cache->get(up);
      add_pair((bq == nullptr ? 0u : brick_nibble(*bq, q)) | ((bu == nullptr ? 0u : brick_nibble(*bu, up)) << 4), &n,
               saturated);
    }
  }
  return n;
}

/// Alg. 2, fixed step, with an NB^3 voxel block (NB = 2: the 8 voxels nearest
/// the point; NB = 3: its voxel and the 26 neighbours). NB is a template
/// parameter so the block loops unroll (a run-time NB cost integer divisions per voxel).
template <int NB>
MarchResult march_fixed_block(const SlidingWindowMap& map, const MapParams& prm, const Eigen::Vector3d& o,
                              const Eigen::Vector3d& u, double start_m, Span<std::uint16_t> profile) {
  MarchResult r;
  const VoxelGrid& g = map.grid();
  const double v = prm.voxel_size_m;
  const double inv = 1.0 / v;
  const double step = prm.step_m;
  // The block of a step point p starts at floor(p/v - off); once that exceeds
  // the top voxel and the ray climbs, nothing can be found any more.
  const bool climbing = u.z() >= 0.0;
  const auto n_steps = static_cast<std::uint32_t>(std::floor((prm.max_distance_m - start_m) / step)) + 1u;
  const bool unobs = prm.unobserved_outcome && climbing;
  const double top_z_m =
      (static_cast<double>(g.top_z_index()) + 2.0 +
       (unobs && prm.unobserved_above_map_top ? static_cast<double>(prm.unobserved_column_depth) : 0.0)) *
      v;
  const double hz = std::sqrt(u.x() * u.x() + u.y() * u.y());  // horizontal share of a step
  // Block base: floor(p/v - 1/2) for 2x2x2, floor(p/v) - 1 for 3x3x3.
  const double off = NB == 3 ? 1.0 : 0.5;
  BrickCache cache(g);
  r.distance_m = prm.max_distance_m;
  // First step above the top (evaluated with the loop's own expression), so an
  // empty-brick skip never jumps past it: left_top reports where it happened.
  std::uint32_t k_top = n_steps;
  if (climbing && u.z() > 0.0) {
    const auto above = [&](std::uint32_t j) { return (o + (start_m + j * step) * u).z() > top_z_m; };
    const double est = std::ceil(((top_z_m - o.z()) / u.z() - start_m) / step);
    k_top = est <= 0.0 ? 0u : (est >= static_cast<double>(n_steps) ? n_steps : static_cast<std::uint32_t>(est));
    while (k_top > 0 && above(k_top - 1)) --k_top;             // rounding: at most a step or two
    while (k_top < n_steps && !above(k_top)) ++k_top;
  }
  // Per brick of the block base: is the brick empty, and (with (b)) does its
  // column hold points below? Both depend on the brick alone, so consecutive
  // steps in one brick reuse them instead of re-reading the brick torus (up to
  // three scattered loads into a 2 MB array per step).
  std::uint64_t memo_brick = kEmptyVoxelWord;
  const BrickSlot* memo_slot = nullptr;
  bool memo_empty = false, memo_look_down = false;
  // With (b): the voxel columns occupied in the block's brick or in the bricks
  // the column walk reaches below it (occupied_columns of each).
  std::uint64_t memo_columns_below = 0;
  std::uint32_t k = 0;
  const auto base_at = [&](const Eigen::Vector3d& pt) {
    return VoxelKey{voxel_index(pt.x() * inv - off, 1.0), voxel_index(pt.y() * inv - off, 1.0),
                    voxel_index(pt.z() * inv - off, 1.0)};
  };
  const auto in_one_brick = [](const VoxelKey& b) {
    return (b.x >> kBrickShift) == ((b.x + NB - 1) >> kBrickShift) &&
           (b.y >> kBrickShift) == ((b.y + NB - 1) >> kBrickShift) &&
           (b.z >> kBrickShift) == ((b.z + NB - 1) >> kBrickShift);
  };
  const double inv_step = 1.0 / step;
  const Eigen::Vector3d inv_u(u.x() != 0.0 ? 1.0 / u.x() : 0.0, u.y() != 0.0 ? 1.0 / u.y() : 0.0,
                              u.z() != 0.0 ? 1.0 / u.z() : 0.0);
  // Block bases whose NB^3 voxels all lie in the bricks lo..hi: [lo 8, hi 8 + 8 - NB] per axis.
  const auto base_in_bricks = [](const VoxelKey& b, const VoxelKey& lo, const VoxelKey& hi) {
    return b.x >= lo.x * 8 && b.x <= hi.x * 8 + 8 - NB && b.y >= lo.y * 8 && b.y <= hi.y * 8 + 8 - NB &&
           b.z >= lo.z * 8 && b.z <= hi.z * 8 + 8 - NB;
  };
  // Skips every step after k whose block stays in the empty bricks lo..hi:
  // block base in [L, H] per axis <=> p in [(L+off) v, (H+1+off) v). The
  // steps inside are k..k_last (steps and block bases are monotone along the
  // ray, the box is convex); k_last comes from the box exit, with the per-march
  // inverse direction (four divisions per skip were a fifth of the sweep's time
  // in perf). Written out rather than a ray_box_exit_m variant taking the
  // inverse: through lo/hi vectors the sweep was 5 % slower (0.200 -> 0.210 ms,
  // three alternating runs), only the face the ray leaves by is computed here.
  const double exact_u_below = 1e-7 * (o.cwiseAbs().maxCoeff() + prm.max_distance_m + 1.0) * inv_step;
  const auto skip_empty = [&](std::uint32_t k_now, const VoxelKey& lo, const VoxelKey& hi) {
    if (k_now < profile.size()) profile[k_now] = 0;
    double t_exit = std::numeric_limits<double>::infinity();
    double u_exit = 1.0;  // |u| along the axis the ray leaves by
    for (int a = 0; a < 3; ++a) {
      if (u[a] == 0.0) continue;
      const std::int32_t lo_a = a == 0 ? lo.x : (a == 1 ? lo.y : lo.z);
      const std::int32_t hi_a = a == 0 ? hi.x : (a == 1 ? hi.y : hi.z);
      const double face = u[a] > 0.0 ? ((hi_a * 8 + off) + (8 - (NB - 1))) * v : (lo_a * 8 + off) * v;
      const double t = (face - o[a]) * inv_u[a];
      if (t < t_exit) {
        t_exit = t;
        u_exit = std::fabs(u[a]);
      }
    }
    // The last step before the exit less 1e-5 of a step. Unless the ray is
    // nearly parallel to the face it leaves by (|u| < exact_u_below on that
    // axis), that step's point lies >= 1e-12 x (the largest coordinate or
    // distance + 1 m) inside the face, 10^4 times the rounding of the step
    // points and of t_exit, so its block is inside the box without recomputing
    // its base (that check was a fifth of the skip's time), and an exit that
    // falls on a step is never crossed (test EmptyBrickSkipStopsBeforeAStepOnTheBrickFace).
    // A grazing ray checks and backs off (test RaysGrazingABrickFaceMatchTheReference).
    // Landing a step early costs one more skip. Truncation is the floor here
    // (x >= 1): std::floor is a library call without SSE4.1 (a fifth of the
    // skip's time in perf).
    const double x = (t_exit - start_m) * inv_step - 1e-5;
    const std::uint32_t k_cap = (n_steps < k_top ? n_steps : k_top) - 1;  // k < n_steps, k < k_top here
    if (!(x >= static_cast<double>(k_now) + 1.0)) return k_now;            // also NaN
    std::uint32_t k_new = x >= static_cast<double>(k_cap) ? k_cap : static_cast<std::uint32_t>(x);
    if (u_exit < exact_u_below) {
      while (k_new > k_now && !base_in_bricks(base_at(o + (start_m + k_new * step) * u), lo, hi)) --k_new;
    }
    for (std::uint32_t j = k_now + 1; j <= k_new && j < profile.size(); ++j) profile[j] = 0;
    return k_new;  // the loop increment moves to the first step outside
  };
  // A block across brick faces (a third of all block positions, and most of
  // the steps left once empty bricks are skipped: a ray that leaves an empty
  // brick enters the next one through such positions) is empty when every brick
  // it touches is, and then (with (b)) no brick within the column depth below
  // holds points either. The last answer is kept: the next steps mostly touch
  // the same bricks.
  std::uint64_t memo_span_lo = kEmptyVoxelWord, memo_span_hi = kEmptyVoxelWord;
  bool memo_span_empty = false;
  const auto span_empty = [&](const VoxelKey& lo, const VoxelKey& hi) {
    const std::uint64_t wl = pack_voxel_key(lo), wh = pack_voxel_key(hi);
    if (wl == memo_span_lo && wh == memo_span_hi) return memo_span_empty;
    memo_span_lo = wl;
    memo_span_hi = wh;
    memo_span_empty = false;
    for (std::int32_t by = lo.y; by <= hi.y; ++by) {
      for (std::int32_t bx = lo.x; bx <= hi.x; ++bx) {
        for (std::int32_t bz = lo.z; bz <= hi.z; ++bz)
          if (cache.get(VoxelKey{bx * 8, by * 8, bz * 8}) != nullptr) return false;
        if (unobs && column_bricks_below(g, VoxelKey{bx * 8, by * 8, lo.z * 8}, prm.unobserved_column_depth))
          return false;
      }
    }
    memo_span_empty = true;
    return true;
  };
  // Local-top exit (MapParams::local_top_exit_min_steps): after a skip, a
  // climbing ray whose remaining way up to the map's top (or to D_thres) passes
  // no occupied brick at or above the lowest level a later step could read
  // there (its block, or with (b) the column depth below it) cannot be blocked
  // any more: it jumps to the step the loop would have stopped at, with the
  // same zero profile. On the bench street four fifths of a LOS ray's skips
  // came after its last non-empty step, flying through empty air toward the
  // top of the window's tallest building. The test walks the brick columns
  // (4 m at 0.5 m voxels) under the rest of the ray in 2D (Amanatides-Woo),
  // each at the ray's height where it enters it (the ray climbs, so that is its
  // lowest there), with the columns a block within 2 voxels of the ray reaches;
  // at most kMaxExitColumns, and again only once the ray has climbed a level.
  constexpr std::uint32_t kMaxExitColumns = 48;
  const std::uint32_t k_end = n_steps < k_top ? n_steps : k_top;
  const bool local_exit = climbing && u.z() > 0.0 && k_end > 0;
  const std::int32_t top_level = g.top_z_index() >> kBrickShift;
  const auto below_voxels = static_cast<std::int32_t>(unobs ? prm.unobserved_column_depth : 0u) + 2;
  const double col_m = v * (1 << kBrickShift), reach_m = 2.0 * v;
  std::int32_t failed_level = std::numeric_limits<std::int32_t>::min();
  const auto column_of_m = [&](double c_m) { return voxel_index(c_m, inv) >> kBrickShift; };
  const auto rest_is_clear = [&](double t, double t_end) {
    std::int32_t cx = column_of_m(o.x() + t * u.x()), cy = column_of_m(o.y() + t * u.y());
    for (std::uint32_t n = 0; n < kMaxExitColumns; ++n) {
      const double tx = u.x() > 0.0 ? ((cx + 1) * col_m - o.x()) * inv_u.x()
                                    : (u.x() < 0.0 ? (cx * col_m - o.x()) * inv_u.x() : t_end);
      const double ty = u.y() > 0.0 ? ((cy + 1) * col_m - o.y()) * inv_u.y()
                                    : (u.y() < 0.0 ? (cy * col_m - o.y()) * inv_u.y() : t_end);
      double t_out = tx < ty ? tx : ty;
      if (t_out > t_end) t_out = t_end;
      if (t_out < t) t_out = t;  // rounding at a column face
      const std::uint32_t levels =
          brick_level_mask((voxel_index(o.z() + t * u.z(), inv) - below_voxels) >> kBrickShift, top_level);
      if (levels == 0u) return true;  // above the top from here on
      const double xa = o.x() + t * u.x(), xb = o.x() + t_out * u.x();
      const double ya = o.y() + t * u.y(), yb = o.y() + t_out * u.y();
      const std::int32_t x0 = column_of_m((xa < xb ? xa : xb) - reach_m), x1 = column_of_m((xa < xb ? xb : xa) + reach_m);
      const std::int32_t y0 = column_of_m((ya < yb ? ya : yb) - reach_m), y1 = column_of_m((ya < yb ? yb : ya) + reach_m);
      for (std::int32_t by = y0; by <= y1; ++by)
        for (std::int32_t bx = x0; bx <= x1; ++bx)
          if ((g.column_levels(bx, by) & levels) != 0u) return false;
      if (t_out >= t_end) return true;
      if (tx <= ty) cx += u.x() > 0.0 ? 1 : -1;
      else cy += u.y() > 0.0 ? 1 : -1;
      t = t_out;
    }
    return false;
  };
  std::uint32_t skips_in_a_row = 0;
  const auto local_top_exit = [&](std::uint32_t k_now, const VoxelKey& b) {
    if (++skips_in_a_row < 2) return k_now;
    if (!local_exit || r.steps < prm.local_top_exit_min_steps || k_now + 1 >= k_end) return k_now;
    if (b.z <= failed_level) return k_now;
    if (!rest_is_clear(start_m + (k_now + 1) * step, start_m + (k_end - 1) * step)) {
      failed_level = b.z | ((1 << kBrickShift) - 1);  // retry once the block has climbed out of this level
      return k_now;
    }
    for (std::uint32_t j = k_now + 1; j < k_end && j < profile.size(); ++j) profile[j] = 0;
    return k_end - 1;  // the loop increment lands on k_end: above the top, or past D_thres
  };
  for (; k < n_steps; ++k) {
    const double d = start_m + k * step;
    const Eigen::Vector3d pt = o + d * u;
    if (climbing && pt.z() > top_z_m) {
      r.left_top = true;
      r.distance_m = d;
      break;
    }
    ++r.steps;
    const VoxelKey b = base_at(pt);
    const bool one_brick = in_one_brick(b);
    // With (b) on, a climbing ray over an occupied brick must look down into it.
    // Only a block inside one brick asks (the two tests below), so only it pays.
    bool look_down = false;
    if (one_brick) {
      const std::uint64_t bw = pack_voxel_key(brick_of(b));
      if (bw != memo_brick) {
        memo_brick = bw;
        // The brick itself, once per brick (the block reads its nibbles at every
        // step in it); a torus alias (no slot) is as empty as an empty cell.
        memo_slot = cache.get(b);
        memo_empty = memo_slot == nullptr;
        const std::uint32_t levels = unobs ? levels_below(g, b, prm.unobserved_column_depth) : 0u;
        memo_look_down = levels != 0u;
        memo_columns_below = 0;
        if (unobs && !(memo_empty && !memo_look_down)) {
          if (memo_slot != nullptr) memo_columns_below = occupied_columns(*memo_slot);
          // Only the occupied brick levels (the others have no slot: the cache would say null).
          const auto n_below = static_cast<std::int32_t>((prm.unobserved_column_depth + 7u) >> kBrickShift);
          const std::int32_t bz = b.z >> kBrickShift;
          for (std::int32_t i = 1; i <= n_below && levels != 0u; ++i) {
            if (((levels >> (static_cast<std::uint32_t>(bz - i) & (kBrickDimZ - 1))) & 1u) == 0u) continue;
            const BrickSlot* below = cache.get(VoxelKey{b.x, b.y, b.z - i * (1 << kBrickShift)});
            if (below != nullptr) memo_columns_below |= occupied_columns(*below);
          }
        }
      }
      look_down = memo_look_down;
      if (memo_empty && !look_down) {
        const VoxelKey bk = brick_of(b);
        k = local_top_exit(skip_empty(k, bk, bk), b);
        continue;
      }
    } else {
      const VoxelKey lo = brick_of(b), hi = brick_of(VoxelKey{b.x + NB - 1, b.y + NB - 1, b.z + NB - 1});
      if (span_empty(lo, hi)) {
        k = local_top_exit(skip_empty(k, lo, hi), b);
        continue;
      }
    }
    skips_in_a_row = 0;
    // One brick lookup per brick serves the whole block in the common case.
    const BrickSlot* brick = one_brick ? memo_slot : nullptr;
    // N_k from the nibbles: exact unless one saturated, and then a lower bound
    // that already exceeds any threshold below 15 (near facades almost every
    // voxel holds more than 15 window points, so this saves the slot reads).
    std::uint32_t n = 0;
    bool saturated = false;
    if (NB == 2 && one_brick) {
      if (brick != nullptr) n = block2_nibble_sum(*brick, b, &saturated);
    } else if (NB == 2) {
      n = block2_nibble_sum_across(&cache, b, &saturated);
    } else {
      for (int dz = 0; dz < NB; ++dz) {
        for (int dy = 0; dy < NB; ++dy) {
          for (int dx = 0; dx < NB; ++dx) {
            const VoxelKey q{b.x + dx, b.y + dy, b.z + dz};
            const BrickSlot* bq = one_brick ? brick : cache.get(q);
            if (bq == nullptr) continue;
            const std::uint32_t c = brick_nibble(*bq, q);
            n += c;
            saturated = saturated || c == kNibbleSaturated;
          }
        }
      }
    }
    if (saturated) {
      // Exact N_k: a block (its count; once per ray), or a threshold >= 15.
      n = 0;
      for (int dz = 0; dz < NB; ++dz) {
        for (int dy = 0; dy < NB; ++dy) {
          for (int dx = 0; dx < NB; ++dx) n += cache.effective(VoxelKey{b.x + dx, b.y + dy, b.z + dz});
        }
      }
    }
    if (k < profile.size()) profile[k] = static_cast<std::uint16_t>(n > 65535u ? 65535u : n);
    if (n > prm.count_threshold) {
      // Blocking point: count-weighted centroid of the block's voxels, from
      // their exact integer sums (one slot read per non-empty voxel, once per ray).
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (int dz = 0; dz < NB; ++dz) {
        for (int dy = 0; dy < NB; ++dy) {
          for (int dx = 0; dx < NB; ++dx) {
            const VoxelKey q{b.x + dx, b.y + dy, b.z + dz};
            if (cache.nibble(q) == 0) continue;
            const VoxelSlot* s = g.find(q);
            if (s == nullptr) continue;
            const double c = s->count;
            sum += c * Eigen::Vector3d(q.x * v, q.y * v, q.z * v) +
                   0.01 * Eigen::Vector3d(s->sum_cm[0], s->sum_cm[1], s->sum_cm[2]);
          }
        }
      }
      r.outcome = RayOutcome::kNlos;
      r.distance_m = d;
      r.blocking_count = n;
      r.blocking_point_m = sum / static_cast<double>(n);
      break;
    }
    if (unobs && d * hz >= prm.unobserved_min_distance_m) {
      const VoxelKey here{voxel_index(pt.x(), inv), voxel_index(pt.y(), inv), voxel_index(pt.z(), inv)};
      // In a one-brick block, here lies in the block's brick: the walk can only
      // find a column top in it or in the bricks below, so with none in here's
      // column there is no walk (3.5 of 7.2 walks per ray on the bench street).
      const bool column_below =
          !one_brick || ((memo_columns_below >> ((here.x & 7) + 8 * (here.y & 7))) & 1u) != 0;
      if (column_below && cache.nibble(here) == 0 &&
          unobserved_above_column(map, prm, here, &cache, &r.column_top)) {
        r.outcome = RayOutcome::kLikelyBlocked;
        r.distance_m = d;
        r.blocking_point_m = pt;
        break;
      }
    }
  }
  // Steps 0..k were covered (evaluated or skipped as empty); a stop above the
  // top at step k wrote nothing for k.
  const std::size_t covered = r.left_top ? std::size_t{k} : (k < n_steps ? std::size_t{k} + 1 : std::size_t{n_steps});
  r.profile_size = static_cast<std::uint32_t>(covered < profile.size() ? covered : profile.size());
  return r;
}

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

MarchResult RayMarcher::march_fixed(const Eigen::Vector3d& o, const Eigen::Vector3d& u, double start_m,
                                    Span<std::uint16_t> profile) const {
  return params_.neighbourhood == Neighbourhood::k3x3x3 ? march_fixed_block<3>(*map_, params_, o, u, start_m, profile)
                                                        : march_fixed_block<2>(*map_, params_, o, u, start_m, profile);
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
  const double hz = std::sqrt(u.x() * u.x() + u.y() * u.y());  // horizontal share of the distance
  BrickCache cache(g);
  VoxelDda dda;
  dda.init(o, u, start_m, v);
  r.distance_m = prm.max_distance_m;
  const auto max_iter = static_cast<std::uint32_t>(3.0 * prm.max_distance_m / v) + 8u;
  std::uint32_t written = 0;
  for (std::uint32_t it = 0; it < max_iter && dda.t_m <= prm.max_distance_m; ++it) {
    if (climbing && dda.kz > top) {
      r.left_top = true;
      r.distance_m = dda.t_m;
      break;
    }
    ++r.steps;
    // (b): a climbing ray over an occupied column must look down into it; asked
    // only of an empty brick (an occupied one is traversed anyway).
    if (!g.brick_occupied(dda.key()) &&
        !(prm.unobserved_outcome && climbing && column_bricks_below(g, dda.key(), prm.unobserved_column_depth))) {
      const double t_exit = dda.cube_exit_m(o, brick_of(dda.key()), brick_m);
      if (climbing && u.z() > 0.0) {
        // Leaves the map's top inside this empty brick: stop where an
        // unskipped traversal would (entering voxel row top + 1).
        const double t_top = ((top + 1) * v - o.z()) / u.z();
        if (t_top <= t_exit && t_top <= prm.max_distance_m) {
          r.left_top = true;
          r.distance_m = t_top > dda.t_m ? t_top : dda.t_m;
          break;
        }
      }
      if (!(t_exit <= prm.max_distance_m)) break;
      dda.restart(o, u, t_exit + 1e-6, v);
      const double entered = dda.entry_m();
      if (entered > start_m && entered < dda.t_m) dda.t_m = entered;  // as an unskipped traversal reports it
      continue;
    }
    std::uint32_t c = cache.nibble(dda.key());
    // A saturated nibble is a lower bound; the exact count is needed for a
    // block (its count), the profile, or a threshold of 15 or more.
    if (c == kNibbleSaturated) c = cache.effective(dda.key());
    if (written < profile.size()) profile[written++] = static_cast<std::uint16_t>(c > 65535u ? 65535u : c);
    const VoxelSlot* s = c > prm.dda_count_threshold ? g.find(dda.key()) : nullptr;
    if (s != nullptr) {
      r.outcome = RayOutcome::kNlos;
      r.distance_m = dda.t_m;
      r.blocking_count = c;
      r.blocking_point_m = Eigen::Vector3d(dda.kx * v, dda.ky * v, dda.kz * v) +
                           0.01 / c * Eigen::Vector3d(s->sum_cm[0], s->sum_cm[1], s->sum_cm[2]);
      break;
    }
    if (prm.unobserved_outcome && climbing && c == 0 && dda.t_m * hz >= prm.unobserved_min_distance_m &&
        unobserved_above_column(*map_, prm, dda.key(), &cache, &r.column_top)) {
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
