#include "ports/streams/xsens_attitude_reader.hpp"

#include <memory>

#include "hal/app/xsens_attitude_source.hpp"
#include "ports/streams/ubx_log_reader.hpp"

namespace skyray::ports {

bool read_xsens_attitude(const std::string& path, std::vector<TimedPose>* out, std::vector<std::string>* warnings,
                         ParseError* err) {
  std::vector<std::uint8_t> bytes;
  if (!read_binary_file(path, &bytes)) return fail(err, path, 0, "", "cannot read file");
  auto src = std::make_unique<hal::XsensAttitudeSource>();
  out->clear();
  std::size_t pos = 0, first_bad = 0;
  std::uint32_t not_forward = 0;
  bool have_bad = false;
  while (pos < bytes.size()) {
    const std::uint32_t ck = src->framer_counters().bad_checksum;
    const std::uint32_t bad = src->stats().malformed;
    hal::XsensAttitudeSample s;
    bool ready = false;
    pos += src->consume(&bytes[pos], bytes.size() - pos, &s, &ready);
    if (!have_bad && (src->framer_counters().bad_checksum != ck || src->stats().malformed != bad)) {
      have_bad = true;
      first_bad = pos;
    }
    if (!ready) continue;
    if (!out->empty() && !(s.t_gpst_s > out->back().t_s)) {
      ++not_forward;  // a repeated or reordered packet: the track must increase in time
      continue;
    }
    TimedPose p;
    p.t_s = s.t_gpst_s;
    p.q = Eigen::Quaterniond(s.q_wxyz[0], s.q_wxyz[1], s.q_wxyz[2], s.q_wxyz[3]);
    out->push_back(p);
  }
  const hal::XbusCounters& fc = src->framer_counters();
  const hal::XsensAttitudeStats& st = src->stats();
  if (fc.frames == 0) return fail(err, path, 0, "", "no Xbus frame found (byte offset 0)");
  if (out->empty()) {
    std::string why = st.mtdata2 == 0 ? "no MTData2 packet" : "no packet could be put on GPST with an orientation";
    if (st.mtdata2 > 0 && st.no_time == st.mtdata2)
      why = "no MTData2 packet has a UtcTime item with the UTC-valid flag, so the stream cannot be put on GPST";
    else if (st.unsupported_frame > 0)
      why = "orientation is output in NED; set the device to ENU (or NWU)";
    return fail(err, path, 0, "", why);
  }
  const auto note = [&](std::uint32_t n, const char* what) {
    if (n > 0) warnings->push_back(path + ": " + std::to_string(n) + " " + what);
  };
  if (have_bad)
    warnings->push_back(path + ": byte offset " + std::to_string(first_bad) + ": " +
                        std::to_string(fc.bad_checksum + st.malformed) +
                        " damaged Xbus frame(s) dropped (checksum or MTData2 layout; first ends here)");
  note(st.no_time, "MTData2 packet(s) without a usable time (no valid UtcTime and no SampleTimeFine anchor) dropped");
  note(st.no_orientation, "MTData2 packet(s) without a quaternion dropped");
  note(st.unsupported_frame, "MTData2 packet(s) in NED dropped");
  note(not_forward, "attitude sample(s) not later than the previous one dropped");
  return true;
}

}  // namespace skyray::ports
