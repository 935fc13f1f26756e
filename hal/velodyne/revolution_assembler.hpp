// Cuts a stream of decoded data packets into revolutions ("frames") at the
// azimuth wrap, into a fixed-capacity point buffer. The cut is per point, so
// a packet that straddles the cut azimuth is split between two frames.
// Points beyond Capacity are counted in `truncated`, never silently lost.
#pragma once
#include <cstddef>
#include <cstdint>

#include "hal/velodyne/data_packet_decoder.hpp"

namespace skyray::hal {

/// One point of a frame: the decoded point with its time rebased to the
/// frame start, for motion compensation (time_s = seconds since frame_start_s).
struct VelodyneFrameInfo {
  double start_time_s = 0.0;     ///< time of the first point's packet + offset, caller's clock
  std::uint32_t num_points = 0;
  std::uint32_t truncated = 0;   ///< points that did not fit in Capacity
  std::uint32_t packets = 0;     ///< packets that contributed points
};

template <std::size_t Capacity>
class VelodyneRevolutionAssembler {
  static_assert(Capacity > 0, "capacity must be positive");

 public:
  /// cut_azimuth_rad: the frame boundary (scan phase); frames run from it
  /// clockwise through one full turn.
  explicit VelodyneRevolutionAssembler(float cut_azimuth_rad = 0.0f) : cut_rad_(cut_azimuth_rad) {}

  /// Add a decoded packet whose timestamp is packet_time_s on the caller's
  /// clock. Returns true when a frame was completed by this packet: it is then
  /// available in frame()/frame_info() until the next completed frame.
  bool add(const VelodyneDataPacket& packet, double packet_time_s) {
    bool completed = false;
    bool packet_counted = false;
    for (std::size_t i = 0; i < packet.num_points; ++i) {
      const VelodynePoint& p = packet.points[i];
      const float phased = phase(p.azimuth_rad);
      // A wrap is a drop of more than half a turn in phased azimuth (dual
      // pairs and firing order step back by far less).
      if (have_last_ && phased + kHalfTurn < last_phased_) {
        close_frame();
        completed = true;
        packet_counted = false;
      }
      last_phased_ = phased;
      have_last_ = true;
      const double t = packet_time_s + static_cast<double>(p.time_s);
      Frame& f = buffers_[building_];
      if (f.info.num_points == 0 && f.info.truncated == 0) f.info.start_time_s = t;
      if (!packet_counted) {
        ++f.info.packets;
        packet_counted = true;
      }
      if (f.info.num_points < Capacity) {
        VelodynePoint& q = f.points[f.info.num_points++];
        q = p;
        q.time_s = static_cast<float>(t - f.info.start_time_s);
      } else {
        ++f.info.truncated;
      }
    }
    return completed;
  }

  /// Forget every frame (e.g. at a new stream); the cut azimuth is kept.
  void reset() {
    buffers_[0].info = VelodyneFrameInfo{};
    buffers_[1].info = VelodyneFrameInfo{};
    building_ = 0;
    ready_ = 1;
    frames_ = 0;
    have_last_ = false;
    last_phased_ = 0.0f;
  }

  /// Close the frame being built now (end of stream). Returns false if empty.
  bool flush() {
    if (buffers_[building_].info.num_points == 0 && buffers_[building_].info.truncated == 0) return false;
    close_frame();
    have_last_ = false;
    return true;
  }

  const VelodynePoint* frame() const { return buffers_[ready_].points; }
  const VelodyneFrameInfo& frame_info() const { return buffers_[ready_].info; }
  std::uint32_t frames_completed() const { return frames_; }
  static constexpr std::size_t capacity() { return Capacity; }

 private:
  static constexpr float kTwoPi = 6.283185307179586f;
  static constexpr float kHalfTurn = 3.141592653589793f;

  struct Frame {
    VelodyneFrameInfo info;
    VelodynePoint points[Capacity];
  };

  float phase(float azimuth_rad) const {
    float a = azimuth_rad - cut_rad_;
    if (a < 0.0f) a += kTwoPi;
    if (a >= kTwoPi) a -= kTwoPi;
    return a;
  }

  void close_frame() {
    ready_ = building_;
    building_ = 1 - building_;
    buffers_[building_].info = VelodyneFrameInfo{};
    ++frames_;
  }

  float cut_rad_;
  float last_phased_ = 0.0f;
  bool have_last_ = false;
  std::size_t building_ = 0;
  std::size_t ready_ = 1;
  std::uint32_t frames_ = 0;
  Frame buffers_[2];
};

}  // namespace skyray::hal
