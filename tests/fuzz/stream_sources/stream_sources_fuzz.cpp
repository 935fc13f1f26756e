// Fuzz target: the hal/app stream adapters. Byte 0 picks the adapter:
//  even -> XsensAttitudeSource over the rest: one-shot and 1-byte feeding must
//          give the same samples, each with a finite time and a unit quaternion;
//  odd  -> VelodyneFrameSource<4096>: the rest is cut into 8-byte receive
//          clocks + 1206-byte payloads; frames never exceed the capacity and
//          carry finite times, bad packets are refused without effect.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "hal/app/velodyne_frame_source.hpp"
#include "hal/app/xsens_attitude_source.hpp"

namespace {

using skyray::hal::XsensAttitudeSample;
using skyray::hal::XsensAttitudeSource;

constexpr std::size_t kMaxSamples = 256;

struct Samples {
  std::size_t n = 0;
  XsensAttitudeSample s[kMaxSamples];
};

void feed_xsens(const std::uint8_t* data, std::size_t size, std::size_t chunk, Samples& out) {
  static XsensAttitudeSource src;
  src.reset();
  out.n = 0;
  int stalled = 0;  // calls without new bytes: frames found inside a rejected one, bounded by the buffer
  for (std::size_t pos = 0; pos < size;) {
    const std::size_t n = size - pos < chunk ? size - pos : chunk;
    XsensAttitudeSample s;
    bool ready = false;
    const std::size_t used = src.consume(data + pos, n, &s, &ready);
    stalled = used == 0 ? stalled + 1 : 0;
    if (stalled > 2048) std::abort();  // the framer's 1031-byte buffer holds far fewer frames
    pos += used;
    if (!ready) continue;
    if (!std::isfinite(s.t_gpst_s)) std::abort();
    const double norm = s.q_wxyz[0] * s.q_wxyz[0] + s.q_wxyz[1] * s.q_wxyz[1] + s.q_wxyz[2] * s.q_wxyz[2] +
                        s.q_wxyz[3] * s.q_wxyz[3];
    if (std::fabs(norm - 1.0) > 1e-9) std::abort();
    if (out.n < kMaxSamples) out.s[out.n] = s;
    ++out.n;
  }
}

void fuzz_velodyne(const std::uint8_t* data, std::size_t size) {
  static skyray::hal::VelodyneFrameSource<4096> src;
  static bool init = false;
  if (!init) {
    if (src.init(skyray::hal::VelodyneModel::kHdl32e, skyray::hal::default_hdl32e_calibration(), {}) !=
        skyray::Status::kOk)
      std::abort();
    init = true;
  }
  constexpr std::size_t kRecord = 8 + skyray::hal::kVelodyneDataPacketBytes;
  for (std::size_t pos = 0; pos + kRecord <= size; pos += kRecord) {
    std::int64_t clock_ns = 0;
    std::memcpy(&clock_ns, data + pos, sizeof clock_ns);
    bool ready = false;
    src.add_packet(data + pos + 8, skyray::hal::kVelodyneDataPacketBytes, clock_ns, &ready);
    if (ready && (src.frame_size() > 4096 || !std::isfinite(src.frame_time_gpst_s()))) std::abort();
  }
  if (src.flush() && src.frame_size() > 4096) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  if ((data[0] & 1) == 0) {
    static Samples whole, bytewise;
    feed_xsens(data + 1, size - 1, size, whole);
    feed_xsens(data + 1, size - 1, 1, bytewise);
    if (whole.n != bytewise.n) std::abort();
    for (std::size_t i = 0; i < whole.n && i < kMaxSamples; ++i)
      if (std::memcmp(&whole.s[i], &bytewise.s[i], sizeof(XsensAttitudeSample)) != 0) std::abort();
  } else {
    fuzz_velodyne(data + 1, size - 1);
  }
  return 0;
}
