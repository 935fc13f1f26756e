#include "core/map/beam_top.hpp"

#include <cmath>

namespace skyray {
namespace {

/// Squared horizontal length of beam lp.
double horizontal_sq(const LidarPoint& lp) { return double{lp.x_m} * lp.x_m + double{lp.y_m} * lp.y_m; }

/// Whether beam lp, of squared horizontal length rh2, counts: more than 1 mm
/// horizontally and finite.
bool beam_counts(const LidarPoint& lp, double rh2) { return rh2 > 1e-6 && std::isfinite(rh2) && std::isfinite(lp.z_m); }

}  // namespace

double max_beam_tan(const LidarFrameInput& in) {
  // Rising beams first: z > 0 is false for NaN and rejects most returns with
  // one compare. Only a frame without any rising beam (not a real sensor,
  // kept exact) needs the max of z / rh over all beams.
  double best_z2 = -1.0, best_rh2 = 1.0;  // max z^2 / rh^2 over beams with z > 0 (as a fraction)
  const auto rising = [&](const LidarPoint& lp) {
    if (!(lp.z_m > 0.0f)) return;
    // The comparison first: after the first few beams almost every one fails
    // it, and the validity tests are needed only for a beam that would win. A
    // beam they reject fails the comparison anyway or is dropped after it: NaN
    // compares false, an infinite rh2 loses to any best, an infinite z wins and
    // is then refused.
    const double rh2 = horizontal_sq(lp);
    const double z2 = double{lp.z_m} * lp.z_m;
    if (!(z2 * best_rh2 > best_z2 * rh2) || !beam_counts(lp, rh2)) return;
    best_z2 = z2;
    best_rh2 = rh2;
  };
  for (const LidarPoint& lp : in.points) rising(lp);
  for (const LidarPoint& lp : in.no_return_dirs) rising(lp);
  if (best_z2 >= 0.0) return std::sqrt(best_z2 / best_rh2);
  double best_neg = -1e300;  // max z / rh when no beam rises
  const auto level = [&](const LidarPoint& lp) {
    const double rh2 = horizontal_sq(lp);
    if (!beam_counts(lp, rh2)) return;
    const double t = lp.z_m / std::sqrt(rh2);
    if (t > best_neg) best_neg = t;
  };
  for (const LidarPoint& lp : in.points) level(lp);
  for (const LidarPoint& lp : in.no_return_dirs) level(lp);
  return best_neg;
}

}  // namespace skyray
