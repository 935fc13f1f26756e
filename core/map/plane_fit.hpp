// Local plane of the map around a voxel, from the count-weighted voxel
// centroids of its 3x3x3 neighbourhood (the grid keeps exact per-voxel sums,
// so no point list is needed). Used by the specular check (beyond-paper (c)).
#pragma once
#include <Eigen/Core>
#include <cstdint>

#include "core/map/voxel_grid.hpp"

namespace skyray {

struct LocalPlane {
  bool valid = false;
  Eigen::Vector3d centroid_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit, sign arbitrary
  std::uint32_t points = 0;
  double flatness = 0.0;  ///< smallest / middle eigenvalue (0 = perfect plane)
};

/// valid only with >= min_points points spread over >= 3 voxels and flatness < 0.3.
LocalPlane fit_local_plane(const VoxelGrid& grid, const VoxelKey& centre, double voxel_m, std::uint32_t min_points);

}  // namespace skyray
