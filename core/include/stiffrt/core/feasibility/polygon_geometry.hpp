#pragma once
// Small geometry helpers of the feasibility analysis (analysis only: these
// allocate): direction sets, polygon area, convex ordering, star-shaped
// volume.
#include <vector>

#include <Eigen/Core>

namespace stiffrt::core {

// N unit directions evenly spaced on the circle, angle 2πk/N from +x.
std::vector<Eigen::Vector2d> circle_directions(int count);

// N unit directions evenly covering the sphere (Fibonacci lattice: equal
// area per point, so the mean over them is a quadrature of the sphere).
std::vector<Eigen::Vector3d> fibonacci_sphere(int count);

// Signed area of a polygon with vertices in order (counter-clockwise > 0).
double polygon_area(const std::vector<Eigen::Vector2d>& ordered);

// Orders the vertices of a convex polygon counter-clockwise about their
// centroid (in place).
void order_convex_polygon(std::vector<Eigen::Vector2d>& vertices);

// Convex hull of a point set, counter-clockwise, without repeated or
// collinear points (Andrew's monotone chain). Points closer than `tol`
// (relative to the set's extent) count as one. A set whose hull has no area
// gives its two extreme points (a segment) or one point.
std::vector<Eigen::Vector2d> convex_hull_2d(std::vector<Eigen::Vector2d> points, double tol = 1e-12);

// Volume of a star-shaped body from its radial function sampled on an even
// sphere covering (fibonacci_sphere): V = ∫ r³/3 dΩ ≈ (4π/N) Σ rᵢ³/3.
double star_volume_from_radii(const std::vector<double>& radii);

}  // namespace stiffrt::core
