#include "jacobi_eigen.hpp"

#include <algorithm>
#include <cmath>

namespace stiffrt::core::detail {

namespace {

// The sweeps on a matrix type whose size the compiler knows for the common
// task sizes (2, 3, 6: the loops unroll), or on TaskMatrix otherwise.
template <typename Mat>
bool sweeps(Mat& B, Mat& V, int max_sweeps) {
  const int m = static_cast<int>(B.rows());
  // A pair counts as decoupled once its coupling is below 1e-15 of its
  // diagonal (relative accuracy of each eigenvalue), with a floor at 1e-30 of
  // the largest so that a null space (singular J) does not keep rotating.
  double diag_max = 0.0;
  for (int i = 0; i < m; ++i) diag_max = std::max(diag_max, std::abs(B(i, i)));
  const double floor = 1e-30 * diag_max;
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    bool rotated = false;
    for (int p = 0; p < m - 1; ++p) {
      for (int q = p + 1; q < m; ++q) {
        const double bpq = B(p, q);
        const double scale = std::max(std::abs(B(p, p)), std::abs(B(q, q)));
        if (std::abs(bpq) <= 1e-15 * scale + floor) continue;
        rotated = true;
        // Rotation that zeroes B(p, q) (Golub & Van Loan, Alg. 8.5.1).
        const double theta = (B(q, q) - B(p, p)) / (2.0 * bpq);
        double t = 0.0, c = 1.0, s = 0.0;
        if (std::abs(theta) > 1e8) {
          // Warm-started sweeps mostly see tiny couplings: t = 1/(2θ) and
          // c = 1 − t²/2 are then exact in double precision, without the sqrts.
          t = 0.5 / theta;
          c = 1.0 - 0.5 * t * t;
          s = t * c;
        } else {
          t = (theta >= 0.0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
          c = 1.0 / std::sqrt(t * t + 1.0);
          s = t * c;
        }
        for (int k = 0; k < m; ++k) {  // B ← B P
          const double bkp = B(k, p), bkq = B(k, q);
          B(k, p) = c * bkp - s * bkq;
          B(k, q) = s * bkp + c * bkq;
        }
        for (int k = 0; k < m; ++k) {  // B ← Pᵀ B
          const double bpk = B(p, k), bqk = B(q, k);
          B(p, k) = c * bpk - s * bqk;
          B(q, k) = s * bpk + c * bqk;
        }
        B(p, q) = 0.0;
        B(q, p) = 0.0;
        for (int k = 0; k < m; ++k) {  // V ← V P
          const double vkp = V(k, p), vkq = V(k, q);
          V(k, p) = c * vkp - s * vkq;
          V(k, q) = s * vkp + c * vkq;
        }
      }
    }
    if (!rotated) return true;
  }
  return false;
}

template <typename Mat>
bool solve(const TaskMatrix& A, TaskMatrix& V_io, TaskVector& lambda, int max_sweeps) {
  const Mat Af = A;
  Mat V = V_io;
  Mat B;
  B.noalias() = V.transpose() * (Af * V);
  if (!sweeps(B, V, max_sweeps)) return false;
  const int m = static_cast<int>(A.rows());
  lambda = B.diagonal();
  // Ascending order (insertion sort; m ≤ 6), columns of V alongside.
  for (int i = 1; i < m; ++i) {
    for (int j = i; j > 0 && lambda[j] < lambda[j - 1]; --j) {
      std::swap(lambda[j], lambda[j - 1]);
      V.col(j).swap(V.col(j - 1));
    }
  }
  V_io = V;
  return true;
}

}  // namespace

bool jacobi_eigen_warm(const TaskMatrix& A, TaskMatrix& V, TaskVector& lambda, int max_sweeps) {
  switch (A.rows()) {
    case 2:
      return solve<Eigen::Matrix2d>(A, V, lambda, max_sweeps);
    case 3:
      return solve<Eigen::Matrix3d>(A, V, lambda, max_sweeps);
    case 6:
      return solve<Eigen::Matrix<double, 6, 6>>(A, V, lambda, max_sweeps);
    default:
      return solve<TaskMatrix>(A, V, lambda, max_sweeps);
  }
}

}  // namespace stiffrt::core::detail
