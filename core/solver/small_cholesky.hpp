// Cholesky factorisation and solve for small fixed-size symmetric positive
// definite systems (the 8x8 / 4x4 normal equations of the WLS solver and DOPs).
// Written out instead of Eigen's LDLT/LU because Eigen's generic kernels keep a
// reference to aligned_malloc for dynamic temporaries; the ECU build proves
// "no heap" by finding no malloc symbol in core/ objects at all (nm check).
#pragma once
#include <Eigen/Core>
#include <cmath>

namespace skyray {

template <int N>
class SmallCholesky {
 public:
  using Mat = Eigen::Matrix<double, N, N>;
  using Vec = Eigen::Matrix<double, N, 1>;

  /// Factor A = L L^T. Returns false if A is not (numerically) positive definite:
  /// a pivot below rel_tol times the largest diagonal entry.
  bool compute(const Mat& a, double rel_tol = 1e-14) {
    ok_ = false;
    double dmax = 0.0;
    for (int i = 0; i < N; ++i) dmax = std::fmax(dmax, std::fabs(a(i, i)));
    if (!(dmax > 0.0) || !std::isfinite(dmax)) return false;
    l_.setZero();
    for (int j = 0; j < N; ++j) {
      double d = a(j, j);
      for (int k = 0; k < j; ++k) d -= l_(j, k) * l_(j, k);
      if (!(d > rel_tol * dmax)) return false;
      const double ljj = std::sqrt(d);
      l_(j, j) = ljj;
      for (int i = j + 1; i < N; ++i) {
        double s = a(i, j);
        for (int k = 0; k < j; ++k) s -= l_(i, k) * l_(j, k);
        l_(i, j) = s / ljj;
      }
    }
    ok_ = true;
    return true;
  }
  bool ok() const { return ok_; }

  Vec solve(const Vec& b) const {
    Vec y;
    for (int i = 0; i < N; ++i) {
      double s = b(i);
      for (int k = 0; k < i; ++k) s -= l_(i, k) * y(k);
      y(i) = s / l_(i, i);
    }
    Vec x;
    for (int i = N - 1; i >= 0; --i) {
      double s = y(i);
      for (int k = i + 1; k < N; ++k) s -= l_(k, i) * x(k);
      x(i) = s / l_(i, i);
    }
    return x;
  }

  Mat inverse() const {
    Mat inv;
    for (int c = 0; c < N; ++c) {
      Vec e = Vec::Zero();
      e(c) = 1.0;
      inv.col(c) = solve(e);
    }
    return inv;
  }

 private:
  Mat l_ = Mat::Zero();
  bool ok_ = false;
};

}  // namespace skyray
