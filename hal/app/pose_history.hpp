// Bounded, time-ordered history of streamed poses (attitude or odometry) for
// the pipeline's interpolation: the ECU cannot keep a whole drive's track as
// the host does, only the last Capacity samples. When full, the oldest half
// is dropped in one move (amortised O(1) per sample, and the kept samples
// stay contiguous, which is what a Span needs). Results do not depend on
// when the history slides as long as it still brackets the query times
// (Capacity x sample period >> the runner's sensor wait).
#pragma once
#include <cstdint>

#include "core/common/span.hpp"
#include "core/pipeline/pose_interpolation.hpp"

namespace skyray::hal {

template <std::uint32_t Capacity>
class PoseHistory {
  static_assert(Capacity >= 4, "a history needs room to bracket a query");

 public:
  /// Appends a sample. One not after the newest is refused (counted): the
  /// interpolation needs strictly increasing times.
  bool push(const TimedPose& p) {
    if (n_ > 0 && !(p.t_s > buf_[n_ - 1].t_s)) {
      ++out_of_order_;
      return false;
    }
    if (n_ == Capacity) {
      const std::uint32_t keep = Capacity / 2;
      for (std::uint32_t i = 0; i < keep; ++i) buf_[i] = buf_[Capacity - keep + i];
      n_ = keep;
      ++slides_;
    }
    buf_[n_++] = p;
    return true;
  }
  Span<const TimedPose> span() const { return Span<const TimedPose>(buf_, n_); }
  std::uint32_t size() const { return n_; }
  std::uint32_t out_of_order() const { return out_of_order_; }
  std::uint32_t slides() const { return slides_; }

 private:
  TimedPose buf_[Capacity];
  std::uint32_t n_ = 0;
  std::uint32_t out_of_order_ = 0;
  std::uint32_t slides_ = 0;
};

}  // namespace skyray::hal
