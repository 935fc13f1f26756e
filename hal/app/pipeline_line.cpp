#include "hal/app/pipeline_line.hpp"

#include <cstdint>

#include "hal/app/position_line.hpp"

namespace skyray::hal {
namespace {

/// Appends s at line[pos]; false (nothing promised about line) when it does not fit.
bool append(char* line, std::size_t cap, std::size_t* pos, const char* s) {
  while (*s != '\0') {
    if (*pos + 1 >= cap) return false;
    line[(*pos)++] = *s++;
  }
  line[*pos] = '\0';
  return true;
}

bool append_uint(char* line, std::size_t cap, std::size_t* pos, std::uint64_t v) {
  char tmp[24];
  int n = 0;
  do {
    tmp[n++] = static_cast<char>('0' + static_cast<int>(v % 10u));
    v /= 10u;
  } while (v != 0);
  char rev[24];
  for (int i = 0; i < n; ++i) rev[i] = tmp[n - 1 - i];
  rev[n] = '\0';
  return append(line, cap, pos, rev);
}

}  // namespace

std::size_t format_method_line(const ObsEpoch& epoch, const EpochOutput& out, Method m, char* line, std::size_t cap) {
  std::size_t pos = 0;
  if (cap == 0 || !append(line, cap, &pos, method_name(m)) || !append(line, cap, &pos, ",")) return 0;
  const SppSolution& sol = out.sol[static_cast<int>(m)];
  PositionReport r;
  r.epoch_time = epoch.time;
  r.status = sol.status;
  r.solution = &sol;
  r.n_obs = epoch.n;
  const std::size_t n = format_position_line(r, line + pos, cap - pos);
  return n == 0 ? 0 : pos + n;
}

std::size_t format_classes_line(const ObsEpoch& epoch, const EpochOutput& out, char* line, std::size_t cap) {
  std::size_t pos = 0;
  // Whole milliseconds of GPST, like the position line's 3 decimals.
  const double t_ms = epoch.time.to_seconds() * 1000.0 + 0.5;
  const auto ms = t_ms > 0.0 ? static_cast<std::uint64_t>(t_ms) : 0u;
  char frac[5] = {'.', static_cast<char>('0' + ms / 100 % 10), static_cast<char>('0' + ms / 10 % 10),
                  static_cast<char>('0' + ms % 10), '\0'};
  const bool ok = cap > 0 && append(line, cap, &pos, "classes,") && append_uint(line, cap, &pos, ms / 1000) &&
                  append(line, cap, &pos, frac) && append(line, cap, &pos, ",") &&
                  append_uint(line, cap, &pos, static_cast<std::uint64_t>(out.n)) && append(line, cap, &pos, ",") &&
                  append_uint(line, cap, &pos, out.n_nlos) && append(line, cap, &pos, ",") &&
                  append_uint(line, cap, &pos, out.n_corrected) && append(line, cap, &pos, "\n");
  return ok ? pos : 0;
}

}  // namespace skyray::hal
