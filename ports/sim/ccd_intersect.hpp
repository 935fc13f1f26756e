// Convex intersection tests through libccd (GJK on support functions,
// Gilbert-Johnson-Keerthi 1988). libccd only answers "do these overlap";
// where a distance is needed the exact clip in convex_prism.hpp gives it.
#pragma once
#include <Eigen/Core>

#include "ports/sim/convex_prism.hpp"

namespace skyray::sim {

/// Does the segment a-b touch the prism? (GJK, libccd ccdGJKIntersect)
bool segment_intersects_prism(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const ConvexPrism& p);

/// Do two prisms overlap? Used to keep trees and poles out of buildings.
bool prisms_intersect(const ConvexPrism& p, const ConvexPrism& q);

}  // namespace skyray::sim
