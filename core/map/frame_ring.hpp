// PointRing: the preallocated ring of the last N_sw frames (paper Alg. 1, the
// sliding window). Frame slots have a fixed point capacity; a frame larger
// than its slot is truncated by the caller and the loss counted.
#pragma once
#include <Eigen/Core>
#include <cstdint>

#include "core/common/span.hpp"
#include "core/common/status.hpp"
#include "core/map/lidar_frame.hpp"

namespace skyray {

struct FrameRecord {
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();  ///< sensor origin in the map frame [m]
  std::uint32_t seq = 0;        ///< sequence number (1, 2, ...), 0 = slot unused
  std::uint32_t point_count = 0;
};

class PointRing {
 public:
  /// frames.size() = N_sw; points.size() = N_sw * points_per_frame.
  Status init(Span<FrameRecord> frames, Span<PackedPoint> points, std::uint32_t points_per_frame);
  void clear();

  std::uint32_t capacity_frames() const { return static_cast<std::uint32_t>(frames_.size()); }
  std::uint32_t points_per_frame() const { return points_per_frame_; }
  std::uint32_t size() const { return size_; }
  bool full() const { return size_ == capacity_frames(); }

  /// i = 0 is the oldest frame in the window.
  const FrameRecord& frame(std::uint32_t i) const { return frames_[slot_of(i)]; }
  Span<const PackedPoint> frame_points(std::uint32_t i) const {
    const std::uint32_t s = slot_of(i);
    return Span<const PackedPoint>(points_.data() + std::size_t{s} * points_per_frame_, frames_[s].point_count);
  }
  /// Slot that push_back() will fill; only valid when !full().
  FrameRecord& next_record() { return frames_[slot_of(size_)]; }
  PackedPoint* next_points() { return points_.data() + std::size_t{slot_of(size_)} * points_per_frame_; }
  void push_back() { ++size_; }
  void pop_front() {
    frames_[head_] = FrameRecord{};
    head_ = (head_ + 1) % capacity_frames();
    --size_;
  }

 private:
  std::uint32_t slot_of(std::uint32_t i) const { return (head_ + i) % capacity_frames(); }
  Span<FrameRecord> frames_;
  Span<PackedPoint> points_;
  std::uint32_t points_per_frame_ = 0;
  std::uint32_t head_ = 0;
  std::uint32_t size_ = 0;
};

}  // namespace skyray
