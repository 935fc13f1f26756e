// Xsens byte stream -> timestamped attitude samples (rotation B -> ENU), the
// same samples the pipeline takes from ahrs/attitude.csv. Allocation-free:
// an Xbus framer and one MTData2 decode per frame, usable on the ECU.
//
// Time base. The pipeline runs on GPST seconds since 1980-01-06. An MT's own
// SampleTimeFine (10 kHz ticks since power-up) has no epoch, so:
//  * a packet with a UtcTime item whose UTC-valid flag is set is placed at
//    that UTC time + the leap seconds of core's table (GPST = UTC + leap);
//    it also becomes the anchor: (its SampleTimeFine, its GPST);
//  * a packet without a valid UtcTime but with SampleTimeFine is placed at
//    anchor GPST + (ticks - anchor ticks) x 100 us (32-bit wrap handled), so a
//    short loss of the UTC source does not lose samples;
//  * anything else (no anchor yet, or no sample time at all) cannot be put on
//    GPST: the packet is counted in no_time and gives no sample.
// Orientation: the Quaternion item, rotation sensor -> local frame. The
// sensor frame is taken to be the body frame B (x forward, y left, z up: the
// MT mounted aligned, or its object-alignment set, since dataset.yaml has no
// AHRS extrinsics). ENU output is used as is, NWU is turned into ENU (a +90
// deg turn about up); NED output flips the sensor axes too and is refused
// (counted in unsupported_frame).
#pragma once
#include <cstddef>
#include <cstdint>

#include "core/common/status.hpp"
#include "core/time/gnss_time.hpp"
#include "hal/xsens/mtdata2.hpp"
#include "hal/xsens/xbus_framer.hpp"

namespace skyray::hal {

struct XsensAttitudeSample {
  double t_gpst_s = 0.0;             ///< GPST seconds since 1980-01-06
  double q_wxyz[4] = {1, 0, 0, 0};   ///< unit quaternion, rotation B -> ENU
  bool from_utc = false;             ///< time from this packet's UtcTime (else from the anchor)
};

struct XsensAttitudeStats {
  std::uint32_t mtdata2 = 0;            ///< MTData2 frames seen
  std::uint32_t samples = 0;            ///< samples produced
  std::uint32_t other_messages = 0;     ///< Xbus frames that are not MTData2
  std::uint32_t malformed = 0;          ///< MTData2 payloads the decoder rejected
  std::uint32_t no_time = 0;            ///< no valid UtcTime and no anchor / sample time
  std::uint32_t no_orientation = 0;     ///< no Quaternion item
  std::uint32_t unsupported_frame = 0;  ///< NED (or reserved) orientation output
};

/// GPST of an Xsens UtcTime (calendar UTC + leap seconds). kInvalidArgument
/// when the flags do not say UTC is valid or a field is out of range.
Status xsens_utc_to_gpst(const XsensUtcTime& utc, GnssTime* gpst);

class XsensAttitudeSource {
 public:
  /// Consume up to n bytes; stops right after a complete Xbus frame. *ready
  /// tells whether *sample was filled. Returns the bytes consumed; 0 is possible
  /// while frames already buffered (found inside a rejected one) are handed
  /// out, so call again until the input is used up.
  std::size_t consume(const std::uint8_t* data, std::size_t n, XsensAttitudeSample* sample, bool* ready);

  /// Forget the partial frame, the time anchor and the sample counters (a new
  /// stream); the framer keeps its own counters, as XbusFramer::reset() does.
  void reset();

  const XsensAttitudeStats& stats() const { return stats_; }
  const XbusCounters& framer_counters() const { return framer_.counters(); }
  /// The last frame's decode status (kMalformed after a rejected MTData2).
  Status last_status() const { return last_status_; }

 private:
  bool to_sample(const MtData2& m, XsensAttitudeSample* sample);

  XbusFramer<1024> framer_;  // an MTData2 of every item the MTi-300 has is < 300 bytes
  MtData2 packet_;
  bool have_anchor_ = false;
  std::uint32_t anchor_ticks_ = 0;
  GnssTime anchor_gpst_;
  Status last_status_ = Status::kOk;
  XsensAttitudeStats stats_;
};

}  // namespace skyray::hal
