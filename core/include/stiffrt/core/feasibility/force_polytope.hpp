#pragma once
// Polytopes of the form {y ∈ R^k : |B y|∞ ≤ 1} (B: n x k, k = 2 or 3): the
// force polytope (B = Wτ Jᵀ, Kokkinis–Paden) and the SFP (B = Wτ Jᵀ Kc).
// Every torque Jᵀ f lies in the image of Jᵀ, so for a redundant arm this is
// already the reduced polytope of Sec. III (torque box ∩ image of Jᵀ, mapped
// back to forces) — no internal-motion torques are counted.
// For 6-D tasks pass `axes` to take the section through the origin spanned by
// those task coordinates (e.g. {0, 1, 2}: pure forces, zero moment).
// Analysis only: allocates; throws std::invalid_argument on bad input.
#include <vector>

#include <Eigen/Core>

#include "stiffrt/core/model/types.hpp"

namespace stiffrt::core {

struct Polytope {
  int dim = 0;                              // 2 or 3
  std::vector<Eigen::Vector3d> vertices;    // (x, y, 0) in 2-D
  // Per vertex, the active constraints ±(B y)_i = 1, coded 2i (+) and 2i+1 (−);
  // i is the 0-based joint. A simple vertex has exactly `dim` of them.
  std::vector<std::vector<int>> active;
  double measure = 0.0;                     // area (m², N²) in 2-D, volume in 3-D
  // 3-D only: faces as counter-clockwise (seen from outside) vertex index lists.
  std::vector<std::vector<int>> faces;
};

// Vertices of {y : |B y|∞ ≤ 1} by enumerating the k-subsets of joints and
// the 2^k sign patterns: y = S⁻¹ s for the k rows S, kept if every other
// constraint holds. Throws if k ∉ {2, 3}, B is not finite, or rank B < k
// (the set is unbounded: the arm is singular in that section).
Polytope box_preimage_polytope(const Eigen::MatrixXd& B);

// Force polytope {f : |Wτ Jᵀ f|∞ ≤ 1} (N, N·m). `axes`: task coordinates of
// the section (empty: all; then m must be 2 or 3).
Polytope force_polytope(const TaskJacobian& J, const JointVector& torque_limits_Nm,
                        const std::vector<int>& axes = {});

// SFP {δx : |Wτ Jᵀ Kc δx|∞ ≤ 1} (m, rad), same conventions.
Polytope sfp_polytope(const TaskJacobian& J, const TaskMatrix& Kc, const JointVector& torque_limits_Nm,
                      const std::vector<int>& axes = {});

// Force ellipsoid fᵀ J Wτ² Jᵀ f ≤ 1, eq. (4) (Yoshikawa's fᵀ J Jᵀ f ≤ 1 with
// unit limits): principal axes (columns, major first) and semi-axes (N).
struct Ellipsoid {
  Eigen::MatrixXd axes;
  Eigen::VectorXd semi_axes;  // +inf on an unbounded (singular) axis
};
Ellipsoid force_ellipsoid(const TaskJacobian& J, const JointVector& torque_limits_Nm);

}  // namespace stiffrt::core
