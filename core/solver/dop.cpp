#include "core/solver/dop.hpp"

#include "core/solver/small_cholesky.hpp"
#include <cmath>

namespace skyray {

Dops compute_dops(const AzEl* azel, int n, double elmin_rad) {
  Dops d;
  Eigen::Matrix4d nmat = Eigen::Matrix4d::Zero();
  int used = 0;
  for (int i = 0; i < n; ++i) {
    const double el = azel[i].el_rad;
    if (el < elmin_rad || el <= 0.0) continue;
    const Eigen::Vector4d h(std::cos(el) * std::sin(azel[i].az_rad), std::cos(el) * std::cos(azel[i].az_rad),
                            std::sin(el), 1.0);
    nmat += h * h.transpose();
    ++used;
  }
  if (used < 4) return d;
  SmallCholesky<4> chol;
  if (!chol.compute(nmat)) return d;
  const Eigen::Matrix4d q = chol.inverse();
  d.gdop = std::sqrt(q(0, 0) + q(1, 1) + q(2, 2) + q(3, 3));
  d.pdop = std::sqrt(q(0, 0) + q(1, 1) + q(2, 2));
  d.hdop = std::sqrt(q(0, 0) + q(1, 1));
  d.vdop = std::sqrt(q(2, 2));
  return d;
}

}  // namespace skyray
