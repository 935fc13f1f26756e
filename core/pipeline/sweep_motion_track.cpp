#include "core/pipeline/sweep_motion_track.hpp"

namespace skyray {

bool sweep_motion_from_track(Span<const TimedPose> track, const InterpolatedPose& start, double t_s, double span_s,
                             std::size_t hint, SweepMotion* m) {
  if (!(span_s > 0.0)) return false;
  const std::size_t hint0 = hint;
  const InterpolatedPose end = interpolate_pose(track, t_s + span_s, &hint);
  const Eigen::Matrix3d r0 = start.q.normalized().toRotationMatrix();
  if (end.status == Status::kOk && end.extrapolated_s == 0.0) {
    *m = sweep_motion_between(r0, start.t_m, end.q.normalized().toRotationMatrix(), end.t_m, span_s);
  } else {
    hint = hint0;
    const InterpolatedPose before = interpolate_pose(track, t_s - span_s, &hint);
    if (before.status != Status::kOk || before.extrapolated_s != 0.0) return false;
    const Eigen::Matrix3d r_before = before.q.normalized().toRotationMatrix();
    const SweepMotion prev = sweep_motion_between(r_before, before.t_m, r0, start.t_m, span_s);
    // That motion is in L at t_s - span; in L at t_s the same rates, rotated once more.
    const Eigen::Matrix3d r_prev_now = r_before.transpose() * r0;
    m->omega_rad_s = r_prev_now.transpose() * prev.omega_rad_s;
    m->velocity_m_s = r_prev_now.transpose() * prev.velocity_m_s;
  }
  return sweep_motion_plausible(*m);
}

}  // namespace skyray
