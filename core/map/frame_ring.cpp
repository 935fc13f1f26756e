#include "core/map/frame_ring.hpp"

namespace skyray {

Status FrameRing::init(Span<FrameRecord> frames, Span<FrameVoxel> voxels, std::uint32_t voxels_per_frame) {
  if (frames.empty() || voxels_per_frame == 0 || voxels.size() != frames.size() * voxels_per_frame) {
    return Status::kInvalidArgument;
  }
  frames_ = frames;
  voxels_ = voxels;
  voxels_per_frame_ = voxels_per_frame;
  clear();
  return Status::kOk;
}

void FrameRing::clear() {
  for (FrameRecord& f : frames_) f = FrameRecord{};
  head_ = 0;
  size_ = 0;
}

}  // namespace skyray
