#pragma once
// Vertices of an H-polytope P = {y ∈ R^k : A y ≤ b} (A: p x k), exactly up to
// a tolerance, by enumeration: every vertex is the solution of k linearly
// independent active constraints, so each k-subset of rows is solved and the
// solution kept if it satisfies every constraint. Boundedness is decided
// explicitly: P (if not empty) is unbounded iff it contains a line (rank A < k)
// or its recession cone {d : A d ≤ 0} has an extreme ray, i.e. a direction
// in the null space of k-1 independent rows with A d ≤ 0 - those (k-1)-subsets
// are enumerated too. Degenerate vertices (more than k active constraints)
// are found by several subsets and kept once.
// Analysis only: allocates; throws std::invalid_argument on bad input.
#include <vector>

#include <Eigen/Core>

namespace stiffrt::core {

enum class HPolytopeStatus {
  kOk,         // bounded and not empty: P = conv(vertices)
  kEmpty,      // no point satisfies every constraint (vertices empty)
  kUnbounded,  // P is not empty and unbounded (vertices: those it has, possibly none)
};

struct HPolytopeVertices {
  HPolytopeStatus status = HPolytopeStatus::kEmpty;
  std::vector<Eigen::VectorXd> vertices;   // distinct within the tolerance
  std::vector<std::vector<int>> active;    // per vertex, the 0-based rows with a_i·v = b_i (≥ k of them)
};

// tol: relative feasibility tolerance; a row counts as satisfied when
// a_i·y − b_i ≤ tol · ‖a_i‖ · (1 + max_j |b_j| / ‖a_j‖). Throws if A or b is
// not finite, sizes disagree, k is not in 1..8, a row of A is zero, or the
// enumeration would exceed 10⁶ subsets.
HPolytopeVertices h_polytope_vertices(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, double tol = 1e-9);

}  // namespace stiffrt::core
