// Eigen-decomposition of a small fixed-size symmetric matrix by cyclic Jacobi
// rotations. Written out because Eigen's SelfAdjointEigenSolver for sizes
// above 3 (tridiagonalisation + Householder sequences) references malloc,
// which the core/ nm check forbids; for 6x6 a few sweeps converge to machine
// precision.
#pragma once
#include <Eigen/Core>
#include <cmath>

namespace skyray {

template <int N>
struct SymmetricEigen {
  Eigen::Matrix<double, N, 1> values;   ///< ascending
  Eigen::Matrix<double, N, N> vectors;  ///< column i belongs to values(i)
};

template <int N>
SymmetricEigen<N> symmetric_eigen(const Eigen::Matrix<double, N, N>& m, int max_sweeps = 12) {
  Eigen::Matrix<double, N, N> a = m;
  Eigen::Matrix<double, N, N> v = Eigen::Matrix<double, N, N>::Identity();
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    double off = 0.0, diag = 0.0;
    for (int i = 0; i < N; ++i) {
      diag += a(i, i) * a(i, i);
      for (int j = i + 1; j < N; ++j) off += a(i, j) * a(i, j);
    }
    if (off <= 1e-30 * diag || off == 0.0) break;
    for (int p = 0; p < N; ++p) {
      for (int q = p + 1; q < N; ++q) {
        if (a(p, q) == 0.0) continue;
        // Rotation that zeroes a(p, q) (Golub & Van Loan, symmetric Schur 2x2).
        const double theta = (a(q, q) - a(p, p)) / (2.0 * a(p, q));
        const double t = (theta >= 0.0 ? 1.0 : -1.0) / (std::fabs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
        for (int k = 0; k < N; ++k) {
          const double akp = a(k, p), akq = a(k, q);
          a(k, p) = c * akp - s * akq;
          a(k, q) = s * akp + c * akq;
        }
        for (int k = 0; k < N; ++k) {
          const double apk = a(p, k), aqk = a(q, k);
          a(p, k) = c * apk - s * aqk;
          a(q, k) = s * apk + c * aqk;
        }
        for (int k = 0; k < N; ++k) {
          const double vkp = v(k, p), vkq = v(k, q);
          v(k, p) = c * vkp - s * vkq;
          v(k, q) = s * vkp + c * vkq;
        }
      }
    }
  }
  // Sort ascending (selection sort; N is tiny).
  SymmetricEigen<N> out;
  for (int i = 0; i < N; ++i) out.values(i) = a(i, i);
  out.vectors = v;
  for (int i = 0; i < N; ++i) {
    int best = i;
    for (int j = i + 1; j < N; ++j)
      if (out.values(j) < out.values(best)) best = j;
    if (best != i) {
      const double tv = out.values(i);
      out.values(i) = out.values(best);
      out.values(best) = tv;
      out.vectors.col(i).swap(out.vectors.col(best));
    }
  }
  return out;
}

}  // namespace skyray
