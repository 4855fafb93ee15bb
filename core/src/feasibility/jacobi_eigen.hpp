#pragma once
// Symmetric eigen-decomposition by cyclic Jacobi rotations, started from a
// given orthonormal basis V. When V already nearly diagonalises A (the
// previous control tick's eigenvectors) VᵀAV is almost diagonal and one to
// three sweeps converge (quadratically), several times cheaper at m ≤ 6
// than Eigen's tridiagonalisation + QL, which cannot use a warm start.
// Converged when every pair's coupling is at rounding level or the rotation
// that would remove it turns the axes by less than 1e-9 rad (see
// jacobi_eigen.cpp): eigenvalues to rounding, axes within 1e-9 sqrt(m − 1)
// rad. No allocation.
#include "stiffrt/core/model/types.hpp"

namespace stiffrt::core::detail {

// On entry V (m x m) is orthonormal. On success returns true with V the
// eigenvectors (columns) and lambda the eigenvalues, ascending. False when
// `max_sweeps` sweeps did not converge (then V and lambda are unspecified).
bool jacobi_eigen_warm(const TaskMatrix& A, TaskMatrix& V, TaskVector& lambda, int max_sweeps = 6);

}  // namespace stiffrt::core::detail
