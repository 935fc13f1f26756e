// A drivable path in the ENU plane: a polyline of street-centreline corners
// whose corners are replaced by circular arcs, densely sampled and
// parameterised by arc length, so vehicles can be placed at any distance s
// with a continuous heading. Lanes are lateral offsets of the same path.
#pragma once
#include <Eigen/Core>
#include <vector>

namespace skyray::sim {

struct PathPose {
  Eigen::Vector2d pos_m = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;  ///< CCW from east
  double curvature_1pm = 0.0;
};

class RoutePath {
 public:
  RoutePath() = default;
  /// corners: street-centreline vertices; closed: the last corner joins the first.
  RoutePath(const std::vector<Eigen::Vector2d>& corners, bool closed, double corner_radius_m,
            double step_m = 0.25);

  double length_m() const { return s_m_.empty() ? 0.0 : s_m_.back(); }
  bool closed() const { return closed_; }
  /// Pose at arc length s (wrapped on a closed path, clamped on an open one),
  /// shifted left by lateral_m (positive = left of the driving direction).
  PathPose at(double s_m, double lateral_m = 0.0) const;
  const std::vector<Eigen::Vector2d>& corners() const { return corners_; }

 private:
  std::vector<Eigen::Vector2d> corners_;
  std::vector<Eigen::Vector2d> pts_;
  std::vector<double> s_m_;
  std::vector<double> yaw_rad_;
  bool closed_ = false;
};

}  // namespace skyray::sim
