#include "core/pipeline/pose_interpolation.hpp"

namespace skyray {

InterpolatedPose interpolate_pose(Span<const TimedPose> track, double t_s, std::size_t* hint) {
  InterpolatedPose out;
  const std::size_t n = track.size();
  if (n == 0) return out;
  out.status = Status::kOk;
  if (t_s <= track[0].t_s || n == 1) {
    const TimedPose& p = t_s <= track[0].t_s ? track[0] : track[n - 1];
    out.q = p.q.normalized();
    out.t_m = p.t_m;
    out.extrapolated_s = t_s < p.t_s ? p.t_s - t_s : t_s - p.t_s;
    out.nearest_sample_s = out.extrapolated_s;
    return out;
  }
  if (t_s >= track[n - 1].t_s) {
    out.q = track[n - 1].q.normalized();
    out.t_m = track[n - 1].t_m;
    out.extrapolated_s = t_s - track[n - 1].t_s;
    out.nearest_sample_s = out.extrapolated_s;
    return out;
  }
  // First index k with track[k].t_s > t_s (k in [1, n-1]); the hint walks forward.
  std::size_t k = (hint != nullptr && *hint >= 1 && *hint < n && track[*hint - 1].t_s <= t_s) ? *hint : 1;
  while (k < n - 1 && track[k].t_s <= t_s) ++k;
  if (hint != nullptr) *hint = k;
  const TimedPose& a = track[k - 1];
  const TimedPose& b = track[k];
  const double span_s = b.t_s - a.t_s;
  const double f = span_s > 0.0 ? (t_s - a.t_s) / span_s : 0.0;
  out.q = a.q.normalized().slerp(f, b.q.normalized());
  out.t_m = a.t_m + f * (b.t_m - a.t_m);
  const double to_a_s = t_s - a.t_s, to_b_s = b.t_s - t_s;
  out.nearest_sample_s = to_a_s < to_b_s ? to_a_s : to_b_s;
  return out;
}

}  // namespace skyray
