// The text lines the LiDAR-aided firmware and its host replay print per
// epoch: one per method, `<method>,` + the position line of
// hal/app/position_line.hpp (time, ECEF to 0.1 mm, status, IEEE-754 bits of
// x, y, z), then `classes,<t_s>,<satellites>,<nlos>,<corrected>`. Integer
// formatting only, so newlib-nano and glibc print the same characters.
#pragma once
#include <cstddef>

#include "core/gnss/observation.hpp"
#include "core/pipeline/nlos_pipeline.hpp"

namespace skyray::hal {

inline constexpr std::size_t kPipelineLineMax = 192;

/// Line of method m (NUL-terminated, ends in '\n'). Returns its length, 0 if `cap` is too small.
std::size_t format_method_line(const ObsEpoch& epoch, const EpochOutput& out, Method m, char* line, std::size_t cap);
/// The per-epoch classification summary line.
std::size_t format_classes_line(const ObsEpoch& epoch, const EpochOutput& out, char* line, std::size_t cap);

}  // namespace skyray::hal
