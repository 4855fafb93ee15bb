#pragma once
// Force and velocity polytopes and ellipsoids of a Jacobian, with the
// conventions of pycapacity.robot (vertices as columns, H x <= d with unit
// normals, triangulated faces for m = 3, ordered edges for m = 2), for the
// Python module. Pure Eigen, no Python; throws std::invalid_argument with a
// message naming the argument and what was expected.
#include <vector>

#include <Eigen/Core>

namespace stiffrt::python {

struct CapacityPolytope {
  Eigen::MatrixXd vertices;         // m x k, one vertex a column
  Eigen::MatrixXd H;                // f x m, unit rows: the facets
  Eigen::VectorXd d;                // f
  // m = 3: triangles (t x 3 vertex indices, counter-clockwise seen from
  // outside); m = 2: the edges (k x 2) of the polygon, counter-clockwise;
  // other m: empty.
  Eigen::MatrixXi face_indices;
  // m = 2 only: the vertex indices in the order of pycapacity's
  // order_index (increasing angle about the vertex mean).
  std::vector<int> polygon_order;
};

// {f : t_min - t_bias <= Jᵀ f <= t_max - t_bias}; J is m x n with n >= m and
// rank m, 1 <= m <= 6. t_bias may be empty (zero).
CapacityPolytope force_polytope(const Eigen::MatrixXd& J, const Eigen::VectorXd& t_max, const Eigen::VectorXd& t_min,
                                const Eigen::VectorXd& t_bias);

// {J dq : dq_min <= dq <= dq_max} (a zonotope); J is m x n, rank m.
CapacityPolytope velocity_polytope(const Eigen::MatrixXd& J, const Eigen::VectorXd& dq_max,
                                   const Eigen::VectorXd& dq_min);

struct CapacityEllipsoid {
  Eigen::VectorXd radii;     // min(m, n)
  Eigen::MatrixXd rotation;  // m x m, column i = axis of radii[i]
};

// {f : ‖diag(1/t_max) Jᵀ f‖ <= 1}: radii = 1/σ_i(J diag(1/t_max)), rotation = U
// (pycapacity: radii ascending). t_max > 0.
CapacityEllipsoid force_ellipsoid(const Eigen::MatrixXd& J, const Eigen::VectorXd& t_max);

// {J dq : ‖diag(1/dq_max) dq‖ <= 1}: radii = σ_i(J diag(dq_max)), rotation = U.
CapacityEllipsoid velocity_ellipsoid(const Eigen::MatrixXd& J, const Eigen::VectorXd& dq_max);

}  // namespace stiffrt::python

namespace stiffrt::python {

// The convex hull of the columns of `points` (m x k, full-dimensional in R^m,
// 1 <= m <= 6): its facets (unit rows), vertices and faces, by brute force
// over the m-subsets of the points (a facet's plane has every point on one
// side). For pycapacity's find_halfplanes, find_from_point_cloud and +.
CapacityPolytope polytope_from_points(const Eigen::MatrixXd& points);

// {x : H x <= d} (rows of any length > 0): vertices, irredundant facets and
// faces. For pycapacity's find_vertices and &.
CapacityPolytope polytope_from_halfspaces(const Eigen::MatrixXd& H, const Eigen::VectorXd& d);

// The largest ball inside {x : H x <= d}: centre and radius, the linear
// programme max r s.t. h_i·x + ‖h_i‖ r <= d_i solved exactly at a vertex of
// its feasible set (the (m+1)-subsets of constraints). pycapacity's chebyshev_ball.
struct ChebyshevBall {
  Eigen::VectorXd center;
  double radius = 0.0;
};
ChebyshevBall chebyshev_ball(const Eigen::MatrixXd& H, const Eigen::VectorXd& d);

}  // namespace stiffrt::python
