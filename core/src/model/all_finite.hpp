#pragma once
// Finiteness check for the per-tick input guards.
#include <Eigen/Core>

namespace stiffrt::core::detail {

// True when every coefficient is finite. x · 0 is 0 for a finite x and NaN
// for ±inf or NaN, so the sum is exactly 0 when all are finite: one
// vectorised reduction without early exit, several times cheaper on these
// small dynamic-size matrices than Eigen's allFinite (a compare and a branch
// per coefficient). An empty matrix is finite, as for allFinite.
template <typename Derived>
bool all_finite(const Eigen::DenseBase<Derived>& x) {
  return (x.derived().array() * 0.0).sum() == 0.0;
}

}  // namespace stiffrt::core::detail
