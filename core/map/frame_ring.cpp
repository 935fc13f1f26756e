#include "core/map/point_ring.hpp"

namespace skyray {

Status PointRing::init(Span<FrameRecord> frames, Span<PackedPoint> points, std::uint32_t points_per_frame) {
  if (frames.empty() || points_per_frame == 0 || points.size() != frames.size() * points_per_frame) {
    return Status::kInvalidArgument;
  }
  frames_ = frames;
  points_ = points;
  points_per_frame_ = points_per_frame;
  clear();
  return Status::kOk;
}

void PointRing::clear() {
  for (FrameRecord& f : frames_) f = FrameRecord{};
  head_ = 0;
  size_ = 0;
}

}  // namespace skyray
