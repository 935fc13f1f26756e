// The simulated city: static convex prisms in a uniform 2-D grid (for ray
// casting and visibility queries), the road plane z = 0, and double-decker
// buses that move along the route's lanes.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "ports/sim/convex_prism.hpp"
#include "ports/sim/trajectory.hpp"

namespace skyray::sim {

/// Double-decker bus body (e.g. ADL Enviro500: 12 m x 2.55 m x 4.4 m).
constexpr double kBusLength_m = 12.0;
constexpr double kBusWidth_m = 2.5;
constexpr double kBusHeight_m = 4.4;

struct BusTrack {
  double lateral_m = 0.0;  ///< lane offset from the route centreline (+ left of the route direction)
  int direction = 1;       ///< +1 with the route, -1 against it
  double s0_m = 0.0;
  double speed_mps = 0.0;
  /// A bus in the ego lane ahead of the ego: s = ego s + gap_m while t is
  /// inside one of the windows (it has turned off elsewhere).
  bool follows_ego = false;
  double gap_m = 0.0;
  std::vector<Eigen::Vector2d> windows_s;  ///< [t_start, t_end] pairs
};

/// Per-thread scratch for grid traversal (object mail-box stamps).
struct QueryScratch {
  std::vector<std::uint32_t> stamp;
  std::uint32_t counter = 0;
};

struct RayHit {
  double t = 0.0;              ///< distance along the (unit) direction [m]
  const ConvexPrism* object = nullptr;  ///< nullptr = ground
  int face = -1;
  ObjectKind kind = ObjectKind::kGround;
};

class Scene {
 public:
  std::vector<ConvexPrism> statics;
  std::vector<BusTrack> buses;
  Trajectory ego;  ///< the route and ego motion (followers need it)

  /// Build the grid over the static objects. Call after filling statics.
  void build_index(double cell_m = 8.0);
  /// Bus bodies at time t_s (only active ones), ids starting at bus_id_base().
  std::vector<ConvexPrism> buses_at(double t_s) const;
  int bus_id_base() const { return static_cast<int>(statics.size()); }
  double max_height_m() const { return max_height_m_; }
  void make_scratch(QueryScratch* s) const;

  /// Nearest hit of origin + t*dir (dir unit), t in (0, t_max], against the
  /// static objects, the given dynamic objects and the road plane z = 0.
  bool first_hit(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_max,
                 const std::vector<ConvexPrism>& dynamic, QueryScratch* scratch, RayHit* hit) const;

  /// Is the segment a-b blocked by any object other than exclude_id?
  /// Candidates come from the grid; the decision is libccd GJK.
  bool segment_blocked(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const std::vector<ConvexPrism>& dynamic,
                       int exclude_id, QueryScratch* scratch) const;

  /// Static objects whose footprint bounds come within radius_m of p (2-D).
  void objects_near(const Eigen::Vector2d& p, double radius_m, std::vector<int>* out) const;

 private:
  template <typename Visit>
  void traverse(const Eigen::Vector3d& o, const Eigen::Vector3d& u, double t_max, QueryScratch* scratch,
                Visit&& visit) const;

  Eigen::Vector2d grid_lo_ = Eigen::Vector2d::Zero();
  double cell_m_ = 8.0;
  int nx_ = 0, ny_ = 0;
  std::vector<int> cell_start_;
  std::vector<int> cell_items_;
  std::vector<double> cell_max_h_;
  double max_height_m_ = 0.0;
};

}  // namespace skyray::sim
