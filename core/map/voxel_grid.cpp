#include "core/map/voxel_grid.hpp"

namespace skyray {

namespace {
bool pow2_at_least_64(std::size_t n) { return n >= 64 && (n & (n - 1)) == 0 && n <= (std::size_t{1} << 31); }
}  // namespace

Status VoxelGrid::init(Span<VoxelSlot> slots, Span<std::uint32_t> bricks, Span<BrickSlot> brick_slots,
                       std::uint32_t max_probe, double max_load) {
  const std::size_t n = slots.size();
  if (!pow2_at_least_64(n) || !pow2_at_least_64(brick_slots.size())) return Status::kInvalidArgument;
  if (bricks.size() != kBrickCells || max_probe == 0 || !(max_load > 0.0 && max_load <= 1.0)) {
    return Status::kInvalidArgument;
  }
  slots_ = slots;
  bricks_ = bricks;
  brick_slots_ = brick_slots;
  brick_mask_ = static_cast<std::uint32_t>(brick_slots.size() - 1);
  max_bricks_ = static_cast<std::uint32_t>(max_load * static_cast<double>(brick_slots.size()));
  mask_ = static_cast<std::uint32_t>(n - 1);
  max_probe_ = max_probe < mask_ ? max_probe : mask_;
  max_voxels_ = static_cast<std::uint32_t>(max_load * static_cast<double>(n));
  clear();
  return Status::kOk;
}

void VoxelGrid::clear() {
  for (VoxelSlot& s : slots_) s = VoxelSlot{};
  for (std::uint32_t& b : bricks_) b = 0;
  for (BrickSlot& b : brick_slots_) b = BrickSlot{};
  brick_count_ = 0;
  cached_brick_key_ = kEmptyVoxelWord;
  cached_brick_ = nullptr;
  for (std::uint32_t& h : height_count_) h = 0;
  for (std::uint32_t& c : column_levels_) c = 0;
  top_level_ = -1;
  stats_ = VoxelGridStats{};
}

std::int64_t VoxelGrid::find_index(std::uint64_t w) const {
  std::uint32_t i = home(w);
  for (std::uint32_t d = 0; d <= max_probe_; ++d, i = (i + 1) & mask_) {
    const std::uint64_t k = slots_[i].key;
    if (k == w) return i;
    if (k == kEmptyVoxelWord) return -1;
  }
  return -1;
}

const BrickSlot* VoxelGrid::find_brick(const VoxelKey& k) const {
  const std::uint64_t w = pack_voxel_key(brick_of(k));
  std::uint32_t i = brick_home(w);
  for (std::uint32_t d = 0; d <= brick_mask_; ++d, i = (i + 1) & brick_mask_) {
    const std::uint64_t key = brick_slots_[i].key;
    if (key == w) return &brick_slots_[i];
    if (key == kEmptyVoxelWord) return nullptr;
  }
  return nullptr;
}

BrickSlot* VoxelGrid::brick_for_insert(const VoxelKey& k) {
  const std::uint64_t w = pack_voxel_key(brick_of(k));
  std::uint32_t i = brick_home(w);
  for (std::uint32_t d = 0; d <= brick_mask_; ++d, i = (i + 1) & brick_mask_) {
    BrickSlot& b = brick_slots_[i];
    if (b.key == w) return &b;
    if (b.key == kEmptyVoxelWord) {
      if (brick_count_ >= max_bricks_) return nullptr;
      b = BrickSlot{};
      b.key = w;
      ++brick_count_;
      return &b;
    }
  }
  return nullptr;
}

BrickSlot* VoxelGrid::brick_of_voxel(const VoxelKey& k) {
  const std::uint64_t w = pack_voxel_key(brick_of(k));
  if (w == cached_brick_key_) return cached_brick_;
  std::uint32_t i = brick_home(w);
  for (std::uint32_t d = 0; d <= brick_mask_; ++d, i = (i + 1) & brick_mask_) {
    BrickSlot& b = brick_slots_[i];
    if (b.key == w) {
      cached_brick_key_ = w;
      cached_brick_ = &b;
      return &b;
    }
    if (b.key == kEmptyVoxelWord) return nullptr;
  }
  return nullptr;
}

void VoxelGrid::set_nibble(BrickSlot* b, const VoxelKey& k, std::uint32_t effective) {
  const std::uint32_t i = bit_in_brick(k);
  const std::uint32_t v = effective < kNibbleSaturated ? effective : kNibbleSaturated;
  const std::uint32_t shift = (i & 1u) * 4u;
  std::uint8_t& byte = b->nibbles[i >> 1];
  byte = static_cast<std::uint8_t>((byte & ~(15u << shift)) | (v << shift));
}

void VoxelGrid::brick_clear_bit(const VoxelKey& k) {
  const std::uint64_t w = pack_voxel_key(brick_of(k));
  std::uint32_t i = brick_home(w);
  for (std::uint32_t d = 0; d <= brick_mask_; ++d, i = (i + 1) & brick_mask_) {
    BrickSlot& b = brick_slots_[i];
    if (b.key == kEmptyVoxelWord) return;
    if (b.key != w) continue;
    const std::uint32_t bit = bit_in_brick(k);
    b.bits[bit >> 6] &= ~(std::uint64_t{1} << (bit & 63));
    set_nibble(&b, k, 0);
    if (--b.count != 0) return;
    cached_brick_key_ = kEmptyVoxelWord;  // the shift below moves bricks
    cached_brick_ = nullptr;
    // Backward-shift deletion, as for voxels.
    std::uint32_t hole = i, j = i;
    for (std::uint32_t guard = 0; guard <= brick_mask_; ++guard) {
      j = (j + 1) & brick_mask_;
      if (brick_slots_[j].key == kEmptyVoxelWord) break;
      const std::uint32_t h = brick_home(brick_slots_[j].key);
      if (((j - h) & brick_mask_) >= ((j - hole) & brick_mask_)) {
        brick_slots_[hole] = brick_slots_[j];
        hole = j;
      }
    }
    brick_slots_[hole] = BrickSlot{};
    --brick_count_;
    return;
  }
}

const VoxelSlot* VoxelGrid::find(const VoxelKey& k) const {
  const std::int64_t i = find_index(pack_voxel_key(k));
  return i < 0 ? nullptr : &slots_[static_cast<std::size_t>(i)];
}

Status VoxelGrid::add(const VoxelKey& k, std::uint32_t n, const std::int32_t s_cm[3], std::uint32_t seq,
                      bool above_free) {
  if (n == 0) return Status::kOk;
  if (!voxel_key_in_range(k)) return Status::kInvalidArgument;
  const std::uint64_t w = pack_voxel_key(k);
  std::uint32_t i = home(w);
  for (std::uint32_t d = 0; d <= max_probe_; ++d, i = (i + 1) & mask_) {
    VoxelSlot& s = slots_[i];
    if (s.key == w) {
      // The nibble mirrors min(effective count, 15): one that was saturated and
      // not carved stays 15, and its brick is not touched (near facades most
      // voxels of a frame; each brick access is a cache line or two in a table
      // of MB, and the insert's voxel loop waits on memory).
      const bool nibble_stays = s.free_seq == 0 && s.count >= kNibbleSaturated;
      s.count += n;
      if (s.free_seq != 0) s.first_seq = seq;  // back after being carved: a new presence
      s.hit_seq = seq;
      s.free_seq = 0;
      if (above_free && seq > s.above_free_seq) s.above_free_seq = seq;
      for (int a = 0; a < 3; ++a) s.sum_cm[a] += s_cm[a];
      if (nibble_stays) return Status::kOk;
      BrickSlot* b = brick_of_voxel(k);
      if (b != nullptr) set_nibble(b, k, s.count);
      return Status::kOk;
    }
    if (s.key == kEmptyVoxelWord) {
      if (stats_.occupied_voxels >= max_voxels_) break;
      BrickSlot* b = brick_for_insert(k);
      if (b == nullptr) break;
      const std::uint32_t bit = bit_in_brick(k);
      b->bits[bit >> 6] |= std::uint64_t{1} << (bit & 63);
      ++b->count;
      set_nibble(b, k, n);
      s.key = w;
      s.count = n;
      s.hit_seq = seq;
      s.first_seq = seq;
      s.free_seq = 0;
      s.above_free_seq = above_free ? seq : 0u;
      for (int a = 0; a < 3; ++a) s.sum_cm[a] = s_cm[a];
      ++stats_.occupied_voxels;
      if (d > stats_.longest_probe) stats_.longest_probe = d;
      if (bricks_[brick_index(k)]++ == 0) brick_cell_filled(k);
      const std::int32_t l = height_level(k.z);
      ++height_count_[l];
      if (l > top_level_) top_level_ = l;
      return Status::kOk;
    }
  }
  stats_.refused_points += n;
  return Status::kCapacityExceeded;
}

void VoxelGrid::erase_at(std::uint32_t i) {
  // Backward-shift deletion for linear probing (Knuth 6.4 algorithm R).
  std::uint32_t hole = i;
  std::uint32_t j = i;
  for (std::uint32_t guard = 0; guard <= mask_; ++guard) {
    j = (j + 1) & mask_;
    if (slots_[j].key == kEmptyVoxelWord) break;
    const std::uint32_t h = home(slots_[j].key);
    // Move j into the hole unless its home lies cyclically in (hole, j].
    const std::uint32_t dist_home = (j - h) & mask_;
    const std::uint32_t dist_hole = (j - hole) & mask_;
    if (dist_home >= dist_hole) {
      slots_[hole] = slots_[j];
      hole = j;
    }
  }
  slots_[hole] = VoxelSlot{};
}

Status VoxelGrid::remove(const VoxelKey& k, std::uint32_t n, const std::int32_t s_cm[3]) {
  if (n == 0) return Status::kOk;
  const std::int64_t found = find_index(pack_voxel_key(k));
  if (found < 0) return Status::kNotFound;
  const auto i = static_cast<std::uint32_t>(found);
  VoxelSlot& s = slots_[i];
  if (s.count < n) return Status::kInvalidArgument;
  s.count -= n;
  for (int a = 0; a < 3; ++a) s.sum_cm[a] -= s_cm[a];
  if (s.count != 0) {
    // Unchanged nibble (as in add): carved (0 before and after) or still saturated.
    if (s.free_seq != 0 || s.count >= kNibbleSaturated) return Status::kOk;
    BrickSlot* b = brick_of_voxel(k);
    if (b != nullptr) set_nibble(b, k, effective_count(s));
    return Status::kOk;
  }
  --stats_.occupied_voxels;
  if (--bricks_[brick_index(k)] == 0) brick_cell_emptied(k);
  brick_clear_bit(k);
  const std::int32_t l = height_level(k.z);
  --height_count_[l];
  while (top_level_ >= 0 && height_count_[top_level_] == 0) --top_level_;
  erase_at(i);
  return Status::kOk;
}

VoxelSlot* VoxelGrid::occupied_slot(const VoxelKey& k, BrickSlot** brick) {
  if (!brick_occupied(k)) return nullptr;
  BrickSlot* b = brick_of_voxel(k);
  if (b == nullptr || !brick_has(*b, k)) return nullptr;
  const std::int64_t i = find_index(pack_voxel_key(k));
  if (i < 0) return nullptr;
  *brick = b;
  return &slots_[static_cast<std::size_t>(i)];
}

bool VoxelGrid::carve(const VoxelKey& k, std::uint32_t seq) {
  BrickSlot* b = nullptr;
  VoxelSlot* slot = occupied_slot(k, &b);
  if (slot == nullptr) return false;
  VoxelSlot& s = *slot;
  if (s.hit_seq != seq && seq > s.free_seq) {
    s.free_seq = seq;
    set_nibble(b, k, 0);
  }
  return true;
}

bool VoxelGrid::retire_transient(const VoxelKey& k, std::uint32_t frame_seq, std::uint32_t max_span_frames,
                                 std::uint32_t now_seq) {
  BrickSlot* b = nullptr;
  VoxelSlot* slot = occupied_slot(k, &b);
  if (slot == nullptr) return false;
  VoxelSlot& s = *slot;
  if (s.free_seq != 0 || s.hit_seq != frame_seq || s.hit_seq - s.first_seq >= max_span_frames) return false;
  s.free_seq = now_seq;
  s.first_seq = kRetiredTransientSeq;
  set_nibble(b, k, 0);  // the queries' count, as carve() does
  return true;
}

void VoxelGrid::mark_above_free(const VoxelKey& k, std::uint32_t seq) {
  if (voxel_occupied(k)) mark_above_free_occupied(k, seq);
}

void VoxelGrid::mark_above_free_word(std::uint64_t w, std::uint32_t seq) {
  const std::int64_t i = find_index(w);
  if (i < 0) return;
  VoxelSlot& s = slots_[static_cast<std::size_t>(i)];
  if (seq > s.above_free_seq) s.above_free_seq = seq;
}

std::int32_t VoxelGrid::top_z_index() const {
  if (top_level_ < 0) return INT32_MIN / 2;
  // A clamped top level means "at least this high": report the real maximum possible.
  if (top_level_ == kHeightLevels - 1) return kVoxelIndexLimit;
  return top_level_ - kHeightLevels / 2;
}

}  // namespace skyray
