// A vertical convex prism: a convex footprint polygon (counter-clockwise, ENU
// east/north in metres) extruded from z_bottom_m to z_top_m. Every scene
// object is one (buildings, bus bodies, poles, tree crowns, gantry beams), so
// one exact ray clip and one support function serve all of them.
#pragma once
#include <Eigen/Core>
#include <vector>

namespace skyray::sim {

enum class ObjectKind : int { kBuilding = 0, kBus, kPole, kTreeTrunk, kTreeCrown, kGantry, kGround };

const char* object_kind_name(ObjectKind k);

struct FacePlane;

struct ConvexPrism {
  std::vector<Eigen::Vector2d> footprint;  ///< CCW, convex, >= 3 vertices
  /// Side-face planes cached by cache_planes() (ray casting calls clip_ray
  /// hundreds of millions of times); empty = computed on the fly.
  std::vector<Eigen::Vector3d> plane_cache;  ///< (nx, ny, offset) per side face
  double z_bottom_m = 0.0;
  double z_top_m = 0.0;
  ObjectKind kind = ObjectKind::kBuilding;
  bool reflective = false;  ///< facades (buildings) and bus sides reflect GNSS
  int id = -1;

  int vertex_count() const { return static_cast<int>(footprint.size()); }
  void cache_planes();
};

/// Outward unit normal and offset of side face i (edge i -> i+1): inside is n.x <= d.
struct FacePlane {
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  double offset_m = 0.0;
};
FacePlane side_face_plane(const ConvexPrism& p, int face);

/// Exact ray/prism clip (Cyrus-Beck against the side half-spaces plus the top
/// and bottom planes). The ray is origin + t*dir, t in [t_min, t_max].
/// On a hit, *t_enter_out is the first t inside the prism (t_min if the origin
/// is already inside) and *face_out the entered face: 0..n-1 side faces,
/// n top, n+1 bottom, -1 when the origin is inside.
bool clip_ray(const ConvexPrism& p, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_min,
              double t_max, double* t_enter_out, int* face_out);

/// Is a point on the plane of side face i inside that face's rectangle
/// (edge span and height span), with tolerance tol_m?
bool side_face_contains(const ConvexPrism& p, int face, const Eigen::Vector3d& point, double tol_m);

/// Support point in direction d (farthest vertex), as GJK/MPR need it.
Eigen::Vector3d prism_support(const ConvexPrism& p, const Eigen::Vector3d& d);

/// Rectangle of length x width centred at centre, rotated by yaw_rad (CCW from east).
std::vector<Eigen::Vector2d> box_footprint(const Eigen::Vector2d& centre, double length_m, double width_m,
                                           double yaw_rad);
/// Regular polygon (n vertices) of circumradius r.
std::vector<Eigen::Vector2d> regular_footprint(const Eigen::Vector2d& centre, double radius_m, int n);

/// Axis-aligned bounds of the footprint.
void footprint_bounds(const ConvexPrism& p, Eigen::Vector2d* lo, Eigen::Vector2d* hi);

}  // namespace skyray::sim
