#include "ports/sim/route_path.hpp"

#include <algorithm>
#include <cmath>

namespace skyray::sim {
namespace {
constexpr double kPi = 3.141592653589793;
double wrap_pi(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a < -kPi) a += 2 * kPi;
  return a;
}
}  // namespace

RoutePath::RoutePath(const std::vector<Eigen::Vector2d>& corners, bool closed, double corner_radius_m,
                     double step_m)
    : corners_(corners), closed_(closed) {
  const int n = static_cast<int>(corners.size());
  // Rounded polyline: each interior corner becomes an arc tangent to both legs.
  std::vector<Eigen::Vector2d> raw;
  auto add_line = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const double len = (b - a).norm();
    const int k = std::max(1, static_cast<int>(std::ceil(len / step_m)));
    for (int i = 0; i < k; ++i) raw.push_back(a + (b - a) * (static_cast<double>(i) / k));
  };
  auto corner_arc = [&](int i, Eigen::Vector2d* in_pt, Eigen::Vector2d* out_pt, std::vector<Eigen::Vector2d>* arc) {
    const Eigen::Vector2d& p = corners[static_cast<std::size_t>((i + n) % n)];
    const Eigen::Vector2d d0 = (p - corners[static_cast<std::size_t>((i - 1 + n) % n)]).normalized();
    const Eigen::Vector2d d1 = (corners[static_cast<std::size_t>((i + 1) % n)] - p).normalized();
    const double turn = wrap_pi(std::atan2(d1.y(), d1.x()) - std::atan2(d0.y(), d0.x()));
    const double tan_len = corner_radius_m * std::tan(std::fabs(turn) / 2.0);
    *in_pt = p - d0 * tan_len;
    *out_pt = p + d1 * tan_len;
    const double sgn = turn > 0 ? 1.0 : -1.0;
    const Eigen::Vector2d left0(-d0.y(), d0.x());
    const Eigen::Vector2d centre = *in_pt + sgn * corner_radius_m * left0;
    const double a0 = std::atan2(in_pt->y() - centre.y(), in_pt->x() - centre.x());
    const int k = std::max(2, static_cast<int>(std::ceil(std::fabs(turn) * corner_radius_m / step_m)));
    for (int j = 0; j < k; ++j) {
      const double a = a0 + turn * static_cast<double>(j) / k;
      arc->push_back(centre + corner_radius_m * Eigen::Vector2d(std::cos(a), std::sin(a)));
    }
  };
  if (!closed) {
    Eigen::Vector2d cur = corners.front();
    for (int i = 1; i + 1 < n; ++i) {
      Eigen::Vector2d in_pt, out_pt;
      std::vector<Eigen::Vector2d> arc;
      corner_arc(i, &in_pt, &out_pt, &arc);
      add_line(cur, in_pt);
      raw.insert(raw.end(), arc.begin(), arc.end());
      cur = out_pt;
    }
    add_line(cur, corners.back());
    raw.push_back(corners.back());
  } else {
    Eigen::Vector2d first_in, cur;
    std::vector<Eigen::Vector2d> first_arc;
    corner_arc(0, &first_in, &cur, &first_arc);
    for (int i = 1; i < n; ++i) {
      Eigen::Vector2d in_pt, out_pt;
      std::vector<Eigen::Vector2d> arc;
      corner_arc(i, &in_pt, &out_pt, &arc);
      add_line(cur, in_pt);
      raw.insert(raw.end(), arc.begin(), arc.end());
      cur = out_pt;
    }
    add_line(cur, first_in);
    raw.insert(raw.end(), first_arc.begin(), first_arc.end());
    raw.push_back(raw.front());
  }
  pts_ = raw;
  s_m_.resize(pts_.size());
  yaw_rad_.resize(pts_.size());
  s_m_[0] = 0.0;
  for (std::size_t i = 1; i < pts_.size(); ++i) s_m_[i] = s_m_[i - 1] + (pts_[i] - pts_[i - 1]).norm();
  for (std::size_t i = 0; i < pts_.size(); ++i) {
    const std::size_t j = i + 1 < pts_.size() ? i + 1 : i;
    const std::size_t h = j == i ? i - 1 : i;
    const Eigen::Vector2d d = pts_[j] - pts_[h];
    yaw_rad_[i] = std::atan2(d.y(), d.x());
  }
}

PathPose RoutePath::at(double s_m, double lateral_m) const {
  const double len = length_m();
  if (closed_) {
    s_m = std::fmod(s_m, len);
    if (s_m < 0) s_m += len;
  } else {
    s_m = std::clamp(s_m, 0.0, len);
  }
  auto it = std::upper_bound(s_m_.begin(), s_m_.end(), s_m);
  std::size_t i = it == s_m_.begin() ? 0 : static_cast<std::size_t>(it - s_m_.begin()) - 1;
  if (i + 1 >= pts_.size()) i = pts_.size() - 2;
  const double seg = s_m_[i + 1] - s_m_[i];
  const double f = seg > 0 ? (s_m - s_m_[i]) / seg : 0.0;
  PathPose pose;
  const Eigen::Vector2d d = pts_[i + 1] - pts_[i];
  const double yaw_seg = std::atan2(d.y(), d.x());
  const double yaw_next =
      i + 2 < pts_.size() ? std::atan2(pts_[i + 2].y() - pts_[i + 1].y(), pts_[i + 2].x() - pts_[i + 1].x())
                          : yaw_seg;
  // Heading interpolated between this segment and the next one for smoothness.
  pose.yaw_rad = wrap_pi(yaw_seg + f * wrap_pi(yaw_next - yaw_seg));
  pose.curvature_1pm = seg > 0 ? wrap_pi(yaw_next - yaw_seg) / seg : 0.0;
  const Eigen::Vector2d left(-std::sin(pose.yaw_rad), std::cos(pose.yaw_rad));
  pose.pos_m = pts_[i] + f * d + lateral_m * left;
  return pose;
}

}  // namespace skyray::sim
