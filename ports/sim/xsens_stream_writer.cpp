#include "ports/sim/xsens_stream_writer.hpp"

#include <cmath>
#include <cstdio>

#include "core/time/gnss_time.hpp"
#include "hal/xsens/mtdata2_writer.hpp"
#include "hal/xsens/xbus_framer.hpp"

namespace skyray::sim {
namespace {
// Ticks (100 us) the MT has counted since power-up when the drive starts.
constexpr std::uint32_t kPowerUpTicks = 1234567u;
}  // namespace

long write_xsens_stream(const std::string& path, const Trajectory& traj, const PoseOutputSpec& spec) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return -1;
  const GnssTime t0 = GnssTime::from_seconds(spec.t0_gpst_s);
  long frames = 0;
  bool ok = true;
  for (const AttitudeSample& a : simulate_attitude(traj, spec)) {
    // Samples sit on a 10 ms grid: the tick count and the nanoseconds are exact integers.
    const long long ticks = std::llround(a.t_s * 1e4);
    const GnssTime gpst = add_s(t0, static_cast<double>(ticks) * 1e-4);
    const GnssTime utc = gpst_to_utc(gpst);
    int year, month, day, hour, minute;
    double second;
    to_calendar(utc, &year, &month, &day, &hour, &minute, &second);
    long long ns = std::llround(utc.frac * 1e9);
    if (ns >= 1000000000LL) ns = 999999999LL;  // utc.frac < 1, rounding only
    hal::XsensUtcTime u;
    u.nanosecond = static_cast<std::uint32_t>(ns);
    u.year = static_cast<std::uint16_t>(year);
    u.month = static_cast<std::uint8_t>(month);
    u.day = static_cast<std::uint8_t>(day);
    u.hour = static_cast<std::uint8_t>(hour);
    u.minute = static_cast<std::uint8_t>(minute);
    u.second = static_cast<std::uint8_t>(std::floor(second));
    u.flags = 0x07;
    std::uint8_t payload[96];
    hal::MtData2Writer w(payload, sizeof payload);
    w.packet_counter(static_cast<std::uint16_t>(frames & 0xFFFF));
    w.sample_time_fine(static_cast<std::uint32_t>(kPowerUpTicks + static_cast<std::uint64_t>(ticks)));
    w.utc_time(u);
    const double q[4] = {a.q.w(), a.q.x(), a.q.y(), a.q.z()};
    w.quaternion(q, hal::XsensPrecision::kFloat32, hal::XsensCoordinates::kEnu);
    std::uint8_t frame[128];
    const auto n = hal::write_xbus_frame(hal::kXbusBusIdMaster, hal::kXbusMidMtData2, payload, w.size(), frame,
                                         sizeof frame);
    if (!w.ok() || !n.ok() || std::fwrite(frame, 1, n.value(), f) != n.value()) {
      ok = false;
      break;
    }
    ++frames;
  }
  if (std::fclose(f) != 0 || !ok) return -1;
  return frames;
}

}  // namespace skyray::sim
