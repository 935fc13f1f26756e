#include "core/map/plane_fit.hpp"

#include <Eigen/Eigenvalues>

namespace skyray {

LocalPlane fit_local_plane(const VoxelGrid& grid, const VoxelKey& c, double v, std::uint32_t min_points) {
  LocalPlane out;
  Eigen::Vector3d cen[27];
  double w[27];
  int n = 0;
  double total = 0.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const VoxelKey k{c.x + dx, c.y + dy, c.z + dz};
        if (!grid.brick_occupied(k)) continue;
        const VoxelSlot* s = grid.find(k);
        if (s == nullptr) continue;
        const std::uint32_t cnt = VoxelGrid::effective_count(*s);
        if (cnt == 0) continue;
        const double wc = cnt;
        cen[n] = Eigen::Vector3d(k.x * v, k.y * v, k.z * v) +
                 0.01 / wc * Eigen::Vector3d(s->sum_cm[0], s->sum_cm[1], s->sum_cm[2]);
        w[n] = wc;
        mean += wc * cen[n];
        total += wc;
        out.points += cnt;
        ++n;
      }
    }
  }
  if (n < 3 || out.points < min_points) return out;
  mean /= total;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d d = cen[i] - mean;
    cov += w[i] * d * d.transpose();
  }
  cov /= total;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  if (es.info() != Eigen::Success) return out;
  const Eigen::Vector3d ev = es.eigenvalues();  // ascending
  out.centroid_m = mean;
  out.normal = es.eigenvectors().col(0).normalized();
  out.flatness = ev(1) > 0.0 ? ev(0) / ev(1) : 1.0;
  out.valid = ev(1) > 0.0 && out.flatness < 0.3;
  return out;
}

}  // namespace skyray
