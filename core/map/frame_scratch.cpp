#include "core/map/frame_scratch.hpp"

namespace skyray {

Status FrameScratch::init(Span<ScratchEntry> table, Span<std::uint32_t> used) {
  const std::size_t n = table.size();
  if (n < 2 || (n & (n - 1)) != 0 || used.empty() || used.size() > n / 2) return Status::kInvalidArgument;
  table_ = table;
  used_ = used;
  mask_ = static_cast<std::uint32_t>(n - 1);
  for (ScratchEntry& e : table_) e = ScratchEntry{};
  gen_ = 0;
  reset();
  return Status::kOk;
}

void FrameScratch::reset() {
  ++gen_;
  if (gen_ == 0) {  // wrapped after 2^32 frames: really clear once
    for (ScratchEntry& e : table_) e = ScratchEntry{};
    gen_ = 1;
  }
  n_used_ = 0;
}

ScratchEntry* FrameScratch::slot_for(std::uint64_t key, bool* created) {
  *created = false;
  std::uint32_t i = static_cast<std::uint32_t>(hash_voxel_word(key)) & mask_;
  // Load stays <= 1/2 (used.size() <= table/2), so an empty slot is always reached.
  for (std::uint32_t d = 0; d <= mask_; ++d, i = (i + 1) & mask_) {
    ScratchEntry& e = table_[i];
    if (e.gen != gen_) {
      if (n_used_ >= used_.size()) return nullptr;
      e.key = key;
      e.gen = gen_;
      e.count = 0;
      e.sum_cm[0] = e.sum_cm[1] = e.sum_cm[2] = 0;
      e.flags = 0;
      used_[n_used_++] = i;
      *created = true;
      return &e;
    }
    if (e.key == key) return &e;
  }
  return nullptr;
}

ScratchEntry* FrameScratch::add(std::uint64_t key, const std::int32_t off_cm[3]) {
  bool created = false;
  ScratchEntry* e = slot_for(key, &created);
  if (e == nullptr) return nullptr;
  ++e->count;
  for (int a = 0; a < 3; ++a) e->sum_cm[a] += off_cm[a];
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
    ScratchEntry& e = table_[i];
    if (e.gen != gen_) return nullptr;
    if (e.key == key) return &e;
  }
  return nullptr;
}

}  // namespace skyray
