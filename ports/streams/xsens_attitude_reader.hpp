// A raw Xsens MT stream (dataset key xsens) as the run driver's attitude
// track: MTData2 packets through hal::XsensAttitudeSource (time base and
// frame rules there), the same TimedPose track ahrs/attitude.csv gives.
//
// Damage: Xbus frames failing the checksum, malformed MTData2, packets that
// cannot be put on GPST or have no quaternion, and samples that do not move
// time forward are dropped and counted in warnings(). Fatal: the file cannot
// be read, holds no Xbus frame, or gives no timed attitude sample at all
// (typically: no UtcTime item with the UTC-valid flag in the stream).
#pragma once
#include <string>
#include <vector>

#include "core/pipeline/pose_interpolation.hpp"
#include "ports/common/parse_error.hpp"

namespace skyray::ports {

bool read_xsens_attitude(const std::string& path, std::vector<TimedPose>* out, std::vector<std::string>* warnings,
                         ParseError* err);

}  // namespace skyray::ports
