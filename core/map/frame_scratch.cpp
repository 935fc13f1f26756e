#include "core/map/frame_scratch.hpp"

namespace skyray {

Status FrameScratch::init(Span<std::uint32_t> index, Span<ScratchEntry> entries) {
  const std::size_t n = index.size();
  if (n < 2 || (n & (n - 1)) != 0 || entries.empty() || entries.size() > n / 2) return Status::kInvalidArgument;
  index_ = index;
  entries_ = entries;
  mask_ = static_cast<std::uint32_t>(n - 1);
  for (std::uint32_t& i : index_) i = 0;
  n_used_ = 0;
  clear_recent();
  return Status::kOk;
}

void FrameScratch::reset() {
  for (std::uint32_t i = 0; i < n_used_; ++i) index_[entries_[i].slot] = 0;
  n_used_ = 0;
  clear_recent();
}

ScratchEntry* FrameScratch::new_entry(std::uint64_t key, std::uint32_t slot) {
  if (n_used_ >= entries_.size()) return nullptr;
  ScratchEntry& e = entries_[n_used_++];
  e.key = key;
  e.count = 0;
  e.slot = slot;
  e.sum_cm[0] = e.sum_cm[1] = e.sum_cm[2] = 0;
  e.flags = 0;
  return &e;
}

ScratchEntry* FrameScratch::slot_for(std::uint64_t key, bool* created) {
  *created = false;
  std::uint32_t i = static_cast<std::uint32_t>(hash_voxel_word(key)) & mask_;
  // Load stays <= 1/2 (entries.size() <= index/2), so a free slot is always reached.
  for (std::uint32_t d = 0; d <= mask_; ++d, i = (i + 1) & mask_) {
    const std::uint32_t v = index_[i];
    if (v == 0) {
      ScratchEntry* e = new_entry(key, i);
      if (e == nullptr) return nullptr;
      index_[i] = n_used_;  // entry index + 1
      *created = true;
      return e;
    }
    if (entries_[v - 1].key == key) return &entries_[v - 1];
  }
  return nullptr;
}

ScratchEntry* FrameScratch::add_slow(std::uint64_t key, RecentSlot* r) {
  bool created = false;
  ScratchEntry* e = slot_for(key, &created);
  if (e != nullptr) *r = RecentSlot{key, static_cast<std::uint32_t>(e - entries_.data())};
  return e;
}

bool FrameScratch::test_and_set(std::uint64_t key) {
  bool created = false;
  ScratchEntry* e = slot_for(key, &created);
  return e == nullptr || !created;  // budget exhausted: treat as seen (drop), counted by caller
}

ScratchEntry* FrameScratch::find(std::uint64_t key) {
  std::uint32_t i = static_cast<std::uint32_t>(hash_voxel_word(key)) & mask_;
  for (std::uint32_t d = 0; d <= mask_; ++d, i = (i + 1) & mask_) {
    const std::uint32_t v = index_[i];
    if (v == 0) return nullptr;
    if (entries_[v - 1].key == key) return &entries_[v - 1];
  }
  return nullptr;
}

}  // namespace skyray
