#include "hal/app/position_line.hpp"

#include <cstdint>
#include <cstring>

namespace skyray::hal {
namespace {

class LineWriter {
 public:
  LineWriter(char* out, std::size_t cap) : out_(out), cap_(cap) {}
  void ch(char c) {
    if (pos_ + 1 < cap_) out_[pos_++] = c;
    else ok_ = false;
  }
  void str(const char* s) {
    while (*s != '\0') ch(*s++);
  }
  void uint(std::uint64_t v, int min_digits) {
    char tmp[24];
    int n = 0;
    do {
      tmp[n++] = static_cast<char>('0' + static_cast<int>(v % 10u));
      v /= 10u;
    } while (v != 0 || n < min_digits);
    while (n > 0) ch(tmp[--n]);
  }
  /// Fixed point with `decimals` digits, round half away from zero. |v| < 9e14 / 10^decimals.
  void fixed(double v, int decimals) {
    double scale = 1.0;
    for (int i = 0; i < decimals; ++i) scale *= 10.0;
    const bool neg = v < 0.0;
    const double a = (neg ? -v : v) * scale + 0.5;
    if (!(a < 9.0e15)) {  // also NaN
      str("nan");
      return;
    }
    const auto q = static_cast<std::uint64_t>(a);
    std::uint64_t div = 1;
    for (int i = 0; i < decimals; ++i) div *= 10u;
    if (neg && q != 0) ch('-');
    uint(q / div, 1);
    ch('.');
    uint(q % div, decimals);
  }
  void hex64(double v) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    for (int shift = 60; shift >= 0; shift -= 4) ch("0123456789abcdef"[(bits >> shift) & 0xFu]);
  }
  std::size_t finish() {
    if (!ok_ || cap_ == 0) {
      if (cap_ > 0) out_[0] = '\0';
      return 0;
    }
    out_[pos_] = '\0';
    return pos_;
  }

 private:
  char* out_;
  std::size_t cap_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace

std::size_t format_position_line(const PositionReport& report, char* out, std::size_t cap) {
  LineWriter w(out, cap);
  // Epoch time in milliseconds; frac is in [0, 1), so rounding may carry into sec.
  const GnssTime& t = report.epoch_time;
  std::int64_t ms = t.sec * 1000 + static_cast<std::int64_t>(t.frac * 1000.0 + 0.5);
  if (ms < 0) {
    w.ch('-');
    ms = -ms;
  }
  w.uint(static_cast<std::uint64_t>(ms / 1000), 1);
  w.ch('.');
  w.uint(static_cast<std::uint64_t>(ms % 1000), 3);
  const bool has_pos = report.solution != nullptr && report.solution->converged;
  const double zero = 0.0;
  const double* p = has_pos ? report.solution->pos_ecef_m.data() : nullptr;
  for (int k = 0; k < 3; ++k) {
    w.ch(',');
    w.fixed(has_pos ? p[k] : zero, 4);
  }
  w.ch(',');
  w.str(to_string(report.status));
  for (int k = 0; k < 3; ++k) {
    w.ch(',');
    w.hex64(has_pos ? p[k] : zero);
  }
  w.ch('\n');
  return w.finish();
}

}  // namespace skyray::hal
