#pragma once
// Exact projections of a polytope onto a coordinate plane (the paper's
// Fig. 11 draws the 6-D SFP projected on xy, xz and yz): the projection of a
// bounded polytope is the convex hull of its projected vertices, so the
// polygon is computed from the vertex enumeration of polytope_vertices.hpp,
// not sampled. For the SFP {δx : |Wτ Jᵀ Kc δx|∞ ≤ 1} the H-form is
// A = [B; −B], b = 1 with B = Wτ Jᵀ Kc (2n half-spaces in m dimensions).
// Analysis only: allocates; throws std::invalid_argument on bad input.
#include <array>
#include <vector>

#include <Eigen/Core>

#include "stiffrt/core/feasibility/polytope_vertices.hpp"
#include "stiffrt/core/model/types.hpp"

namespace stiffrt::core {

// Convex polygon (counter-clockwise) of the vertices' coordinates `axes`
// (0-based); a segment (2 points) or a point when the projection is flat.
std::vector<Eigen::Vector2d> project_vertices(const std::vector<Eigen::VectorXd>& vertices, std::array<int, 2> axes);

// The vertices of the full SFP (all m task coordinates), eq. (7)'s
// linearisation of the SFR. status kUnbounded at a pose where Jᵀ Kc has a
// kernel (a singular arm: the SFP contains a line). Throws on sizes, a
// non-finite input or a torque limit ≤ 0. `active` holds joint codes, as
// force_polytope.hpp's: 2i for +(Wτ Jᵀ Kc δx)ᵢ = 1 and 2i+1 for −1 (i the
// 0-based joint). A joint whose torque no δx changes bounds nothing and is
// left out of the enumeration.
HPolytopeVertices sfp_vertices(const TaskJacobian& J, const TaskMatrix& Kc, const JointVector& torque_limits_Nm);

// Largest value of coordinate `axis` over the vertices (the support of the
// polytope along that axis: the extent of its projection).
double max_coordinate(const std::vector<Eigen::VectorXd>& vertices, int axis);

}  // namespace stiffrt::core
