// How a satellite's signal reaches the antenna in the scene:
//  - los:        the direct ray is clear;
//  - reflected:  the direct ray is blocked and the shortest valid single
//                specular reflection off a facade or bus side is used: mirror
//                the antenna across the face plane, intersect the mirror-to-
//                satellite line with the plane (that is the reflection point,
//                law of reflection), require it on the face and both legs
//                clear; delay = |S - A'| - |S - A| (reflected minus direct);
//  - diffracted: blocked, no reflection, but the direct ray enters its first
//                blocker < 0.6 m below the roof: knife-edge path over that edge;
//  - blocked:    none of these; the receiver does not track the signal.
// Positions are ENU metres in the scene frame; the satellite is at its real
// (Earth-fixed, at reception) position, so delays are exact path differences.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "ports/sim/scene.hpp"

namespace skyray::sim {

enum class PathKind : int { kLos = 0, kReflected, kDiffracted, kBlocked };
const char* path_kind_name(PathKind k);

struct SignalPath {
  PathKind kind = PathKind::kBlocked;
  double delay_m = 0.0;              ///< extra path length vs the direct ray
  double block_height_m = 0.0;       ///< above the antenna, where the direct ray first enters an object (NaN if los)
  int blocker_id = -1;               ///< first object hit by the direct ray
  bool blocker_moving = false;       ///< that object is a bus
  ObjectKind blocker_kind = ObjectKind::kGround;
  Eigen::Vector3d block_point_enu = Eigen::Vector3d::Zero();  ///< where the direct ray first enters it (if not los)
  int reflector_id = -1;
  int reflector_face = -1;
  Eigen::Vector3d reflection_point = Eigen::Vector3d::Zero();  ///< or the diffraction edge point
};

struct SignalPathOptions {
  double reflector_radius_m = 300.0;  ///< faces farther than this are not tried
  double diffraction_edge_m = 0.6;
};

/// dynamic: bus bodies at the epoch (Scene::buses_at).
SignalPath trace_signal(const Scene& scene, const std::vector<ConvexPrism>& dynamic, const Eigen::Vector3d& antenna_enu,
                        const Eigen::Vector3d& sat_enu, const SignalPathOptions& opt, QueryScratch* scratch);

}  // namespace skyray::sim
