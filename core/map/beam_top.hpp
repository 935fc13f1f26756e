// The top of a LiDAR frame's field of view, for the field-of-view rule of
// beyond-paper (b): a voxel seen below the frame's highest beam had beams pass
// above it, so the space over it was observed (docs/map.md "Beyond the paper").
#pragma once

#include "core/map/lidar_frame.hpp"

namespace skyray {

/// Tangent of the elevation of the frame's highest beam, over its returns and
/// its no-return directions (sensor frame; beams with a horizontal length of
/// 1 mm or less and non-finite ones are ignored); -1e300 when no beam counts.
/// Why written this way: rising beams compare z^2 / rh^2 cross-multiplied, so
/// there is no sqrt or division per return (they were a tenth of the insert's
/// per-point pass in perf), and z > 0 rejects the other returns with one
/// compare; a frame without any rising beam takes a second pass.
double max_beam_tan(const LidarFrameInput& frame);

}  // namespace skyray
