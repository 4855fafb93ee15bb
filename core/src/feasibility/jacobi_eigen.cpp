#include "feasibility/jacobi_eigen.hpp"

#include <algorithm>
#include <cmath>

namespace stiffrt::core::detail {

namespace {
// A pair (p, q) is left unrotated when either
//  - its coupling is at rounding level: |b_pq| ≤ 1e-15 max(|b_pp|, |b_qq|)
//    (with a floor at 1e-30 of the largest diagonal, so that a null space,
//    singular J, does not keep rotating); or
//  - the rotation that would zero it turns the axes by less than 1e-9 rad:
//    its angle is φ ≈ b_pq / (b_qq − b_pp), and leaving it moves each of the
//    two eigenvalues by ≈ φ² |b_qq − b_pp| ≤ 2e-18 of the largest (below
//    double rounding) and each axis by ≤ φ. Over the m − 1 partners of an
//    axis that is ≤ 1e-9 sqrt(m − 1) rad (2.2e-9 rad at m = 6).
// The second test is what saves a warm-started call its second rotating
// sweep: after one sweep the couplings are of the order of the squared
// per-tick change, angles ~1e-10, far below what the first test needs to
// stop (1e-15). Near-equal eigenvalues (large φ for a small coupling) still
// rotate to rounding level, as a cold start does.
constexpr double kCouplingTolerance = 1e-15;
constexpr double kAngleTolerance = 1e-9;

// The sweeps on a matrix type whose size the compiler knows for the common
// task sizes (2, 3, 6: the loops unroll), or on TaskMatrix otherwise.
template <typename Mat>
bool sweeps(Mat& B, Mat& V, int max_sweeps) {
  const int m = static_cast<int>(B.rows());
  double diag_max = 0.0;
  for (int i = 0; i < m; ++i) diag_max = std::max(diag_max, std::abs(B(i, i)));
  const double floor = 1e-30 * diag_max;
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    bool rotated = false;
    for (int p = 0; p < m - 1; ++p) {
      for (int q = p + 1; q < m; ++q) {
        const double bpq = B(p, q);
        const double bpp = B(p, p), bqq = B(q, q);
        const double abs_bpq = std::abs(bpq);
        if (abs_bpq <= kCouplingTolerance * std::max(std::abs(bpp), std::abs(bqq)) + floor ||
            abs_bpq <= kAngleTolerance * std::abs(bqq - bpp)) {
          continue;
        }
        rotated = true;
        // Rotation that zeroes B(p, q) (Golub & Van Loan, Alg. 8.5.1):
        // t = tan φ the smaller root of t² + 2θt − 1 = 0, θ = (b_qq − b_pp)/(2 b_pq).
        const double gap = bqq - bpp;
        double t = 0.0, c = 1.0, s = 0.0;
        if (std::abs(bpq) < 5e-5 * std::abs(gap)) {
          // Warm-started sweeps mostly see small couplings: with x = 1/(2θ),
          // |x| < 5e-5, t = x − x³ (next term 2x⁵: below 1.3e-17 relative)
          // and c = 1 − t²/2 (next term 3t⁴/8 < 3e-18) are exact in double
          // precision, and need one division instead of a division and two
          // square roots.
          const double x = bpq / gap;
          t = x * (1.0 - x * x);
          c = 1.0 - 0.5 * t * t;
          s = t * c;
        } else {
          const double theta = gap / (2.0 * bpq);
          t = (theta >= 0.0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
          c = 1.0 / std::sqrt(t * t + 1.0);
          s = t * c;
        }
        // B ← Pᵀ B P on the symmetric B: only rows and columns p and q
        // change; the 2 x 2 block in closed form (b_pp − t b_pq, b_qq + t b_pq,
        // 0), the rest of the two columns rotated and mirrored into the rows.
        B(p, p) = bpp - t * bpq;
        B(q, q) = bqq + t * bpq;
        B(p, q) = 0.0;
        B(q, p) = 0.0;
        for (int k = 0; k < m; ++k) {
          if (k == p || k == q) continue;
          const double bkp = B(k, p), bkq = B(k, q);
          const double new_kp = c * bkp - s * bkq;
          const double new_kq = s * bkp + c * bkq;
          B(k, p) = new_kp;
          B(p, k) = new_kp;
          B(k, q) = new_kq;
          B(q, k) = new_kq;
        }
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
  // The sweeps update B as exactly symmetric: mirror the lower triangle over
  // the rounding-level asymmetry of the product.
  for (int c = 0; c < B.cols(); ++c) {
    for (int r = c + 1; r < B.rows(); ++r) B(c, r) = B(r, c);
  }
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
