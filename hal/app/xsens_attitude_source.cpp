#include "hal/app/xsens_attitude_source.hpp"

#include <cmath>

namespace skyray::hal {

Status xsens_utc_to_gpst(const XsensUtcTime& utc, GnssTime* gpst) {
  if ((utc.flags & kXsensUtcValid) == 0) return Status::kInvalidArgument;
  // A leap second (sec 60) cannot be told apart on the GPST scale; it is
  // refused rather than placed a second off.
  if (utc.year < 1980 || utc.month < 1 || utc.month > 12 || utc.day < 1 || utc.day > 31 || utc.hour > 23 ||
      utc.minute > 59 || utc.second > 59 || utc.nanosecond >= 1000000000u)
    return Status::kInvalidArgument;
  GnssTime t = from_calendar(utc.year, utc.month, utc.day, utc.hour, utc.minute, static_cast<double>(utc.second));
  t.frac = static_cast<double>(utc.nanosecond) * 1e-9;
  *gpst = utc_to_gpst(t);
  return Status::kOk;
}

void XsensAttitudeSource::reset() {
  framer_.reset();
  have_anchor_ = false;
  last_status_ = Status::kOk;
  stats_ = XsensAttitudeStats{};
}

std::size_t XsensAttitudeSource::consume(const std::uint8_t* data, std::size_t n, XsensAttitudeSample* sample,
                                         bool* ready) {
  *ready = false;
  XbusFrame frame;
  bool frame_ready = false;
  const std::size_t used = framer_.consume(data, n, frame, frame_ready);
  if (!frame_ready) return used;
  if (frame.message_id != kXbusMidMtData2) {
    ++stats_.other_messages;
    return used;
  }
  ++stats_.mtdata2;
  last_status_ = decode_mtdata2(frame.data, frame.size, packet_);
  if (last_status_ != Status::kOk) {
    ++stats_.malformed;
    return used;
  }
  *ready = to_sample(packet_, sample);
  if (*ready) ++stats_.samples;
  return used;
}

bool XsensAttitudeSource::to_sample(const MtData2& m, XsensAttitudeSample* s) {
  const bool has_ticks = (m.present & kXsSampleTimeFine) != 0;
  GnssTime t;
  if ((m.present & kXsUtcTime) != 0 && xsens_utc_to_gpst(m.utc, &t) == Status::kOk) {
    s->from_utc = true;
    have_anchor_ = has_ticks;
    if (has_ticks) {
      anchor_ticks_ = m.sample_time_fine;
      anchor_gpst_ = t;
    }
  } else if (has_ticks && have_anchor_) {
    // Unsigned difference: right across the 32-bit wrap (4.97 days of ticks).
    const std::uint32_t dticks = m.sample_time_fine - anchor_ticks_;
    t = add_s(anchor_gpst_, static_cast<double>(dticks) * 1e-4);
    s->from_utc = false;
  } else {
    ++stats_.no_time;
    return false;
  }
  if ((m.present & kXsQuaternion) == 0) {
    ++stats_.no_orientation;
    return false;
  }
  const double* q = m.quaternion;
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(norm > 0.5 && norm < 1.5)) {  // a float quaternion is unit to 1e-7; anything else is garbage
    ++stats_.no_orientation;
    return false;
  }
  double w = q[0] / norm, x = q[1] / norm, y = q[2] / norm, z = q[3] / norm;
  switch (m.orientation_frame) {
    case XsensCoordinates::kEnu:
      break;
    case XsensCoordinates::kNwu: {
      // q_enu = r * q_nwu with r = +90 deg about up (north -> y, west -> -x).
      const double c = std::sqrt(0.5);
      const double rw = c, rz = c;
      const double nw = rw * w - rz * z, nx = rw * x - rz * y, ny = rw * y + rz * x, nz = rw * z + rz * w;
      w = nw, x = nx, y = ny, z = nz;
      break;
    }
    default:
      ++stats_.unsupported_frame;
      return false;
  }
  s->t_gpst_s = t.to_seconds();
  s->q_wxyz[0] = w;
  s->q_wxyz[1] = x;
  s->q_wxyz[2] = y;
  s->q_wxyz[3] = z;
  return true;
}

}  // namespace skyray::hal
