// The text line both the firmware and the host replay print per epoch:
//   t_s,x_m,y_m,z_m,status,xbits,ybits,zbits
// t_s = GPST seconds since 1980-01-06 (3 decimals), x/y/z ECEF metres rounded
// to 0.1 mm, then the IEEE-754 bits of x, y, z in hex, so two lines are equal
// only if the positions are bit-identical. Formatted here with integer
// arithmetic only (no printf), so newlib-nano and glibc cannot format differently.
#pragma once
#include <cstddef>

#include "hal/app/ubx_position_engine.hpp"

namespace skyray::hal {

/// Longest line including the terminating NUL.
constexpr std::size_t kPositionLineMax = 160;

/// Writes a NUL-terminated line ending in '\n'. Returns its length, 0 if `cap` is too small.
std::size_t format_position_line(const PositionReport& report, char* out, std::size_t cap);

}  // namespace skyray::hal
