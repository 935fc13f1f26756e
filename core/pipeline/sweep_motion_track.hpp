// The LiDAR's motion over one sweep from the odometry track (for the map's
// motion compensation, core/map/sweep_motion.hpp).
#pragma once
#include <cstddef>

#include "core/common/span.hpp"
#include "core/map/sweep_motion.hpp"
#include "core/pipeline/pose_interpolation.hpp"

namespace skyray {

/// Constant motion of L over [t_s, t_s + span_s], in L at t_s (`start`, the
/// track interpolated there): the relative pose to the track at t_s + span_s,
/// or, where the track ends before that (online, before the next pose exists),
/// the relative pose over [t_s - span_s, t_s] turned into L at t_s. False when
/// neither lies inside the track or the motion is not plausible for a road
/// vehicle (a pose glitch: the sweep then stays rigid). hint: as for
/// interpolate_pose, by value (the caller's own hint is left alone).
bool sweep_motion_from_track(Span<const TimedPose> track, const InterpolatedPose& start, double t_s, double span_s,
                             std::size_t hint, SweepMotion* m);

}  // namespace skyray
