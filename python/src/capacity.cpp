// Velocity polytope and the ellipsoids. The velocity polytope's half-spaces
// come from hyperplane shifting (Gouttefarde & Krut 2010): every facet normal
// of a zonotope is orthogonal to m − 1 of its generators, its offset is the
// support of the box in that direction. The force polytope: force_capacity.cpp.
#include "capacity.hpp"

#include <cmath>
#include <numeric>
#include <stdexcept>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "capacity_detail.hpp"

namespace stiffrt::python {
using namespace detail;

CapacityPolytope velocity_polytope(const Eigen::MatrixXd& J, const Eigen::VectorXd& dq_max,
                                   const Eigen::VectorXd& dq_min) {
  const int m = static_cast<int>(J.rows());
  const int n = static_cast<int>(J.cols());
  check_jacobian(J, "velocity polytope (flat)");
  check_limits(dq_max, dq_min, n, "dq_max", "dq_min");
  std::vector<Eigen::VectorXd> normals;
  if (m == 1) {
    normals.push_back(Eigen::VectorXd::Ones(1));
  } else {
    std::vector<int> idx(m - 1);
    std::iota(idx.begin(), idx.end(), 0);
    if (n >= m - 1) {
      do {
        Eigen::MatrixXd W(m, m - 1);
        for (int k = 0; k < m - 1; ++k) W.col(k) = J.col(idx[k]);
        Eigen::JacobiSVD<Eigen::MatrixXd> svd(W, Eigen::ComputeFullU);
        const auto& s = svd.singularValues();
        if (!(s[m - 2] > 1e-10 * std::max(1.0, s[0]))) continue;  // those generators span less than m−1
        const Eigen::VectorXd c = svd.matrixU().col(m - 1);
        bool seen = false;
        for (const auto& e : normals) seen = seen || std::abs(e.dot(c)) >= 1.0 - 1e-12;
        if (!seen) normals.push_back(c);
      } while (next_combination(idx, n));
    }
  }
  Eigen::MatrixXd H(2 * normals.size(), m);
  Eigen::VectorXd d(2 * normals.size());
  for (std::size_t k = 0; k < normals.size(); ++k) {
    const Eigen::VectorXd& c = normals[k];
    double up = 0.0, down = 0.0;  // support of the box along +c and −c
    for (int i = 0; i < n; ++i) {
      const double g = c.dot(J.col(i));
      up += std::max(g * dq_min[i], g * dq_max[i]);
      down += std::max(-g * dq_min[i], -g * dq_max[i]);
    }
    H.row(2 * k) = c.transpose();
    d[2 * k] = up;
    H.row(2 * k + 1) = -c.transpose();
    d[2 * k + 1] = down;
  }
  if (n > 16) return from_halfspaces(H, d);
  // Every vertex of a zonotope is the image of a box corner, and a point of
  // a polytope is a vertex when its active facets have rank m.
  const RowTolerance tol = uniform_tolerance(d);
  std::vector<SmallVector> verts;
  SmallVector v(m);
  Eigen::MatrixXd active(H.rows(), m);
  for (long corner = 0; corner < (1L << n); ++corner) {
    v.setZero();
    for (int i = 0; i < n; ++i) v += J.col(i) * ((corner >> i & 1) ? dq_max[i] : dq_min[i]);
    int count = 0;
    for (Eigen::Index r = 0; r < H.rows(); ++r) {
      if (H.row(r).dot(v) >= d[r] - tol.at(r, v)) active.row(count++) = H.row(r);
    }
    if (count < m) continue;
    if (Eigen::FullPivLU<Eigen::MatrixXd>(active.topRows(count)).rank() < m) continue;
    add_unique(verts, v, tol.floor);
  }
  return finish(H, d, tol, verts);
}

CapacityEllipsoid force_ellipsoid(const Eigen::MatrixXd& J, const Eigen::VectorXd& t_max) {
  if (J.rows() < 1 || J.cols() < 1) bad("J: is " + shape(J) + ", expected m x n");
  if (!J.allFinite()) bad("J: has a NaN or infinite entry (expected finite numbers)");
  if (t_max.size() != J.cols()) {
    bad("t_max: " + std::to_string(t_max.size()) + " entries, J has " + std::to_string(J.cols()) + " columns");
  }
  if (!(t_max.array() > 0.0).all()) bad("t_max: every limit must be > 0 (the ellipsoid scales by 1/t_max)");
  const Eigen::MatrixXd JW = J * t_max.cwiseInverse().asDiagonal();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(JW, Eigen::ComputeFullU);
  CapacityEllipsoid e;
  e.radii = svd.singularValues().cwiseInverse();  // +inf on a singular axis
  e.rotation = svd.matrixU();
  return e;
}

CapacityEllipsoid velocity_ellipsoid(const Eigen::MatrixXd& J, const Eigen::VectorXd& dq_max) {
  if (J.rows() < 1 || J.cols() < 1) bad("J: is " + shape(J) + ", expected m x n");
  if (!J.allFinite()) bad("J: has a NaN or infinite entry (expected finite numbers)");
  if (dq_max.size() != J.cols()) {
    bad("dq_max: " + std::to_string(dq_max.size()) + " entries, J has " + std::to_string(J.cols()) + " columns");
  }
  if (!(dq_max.array() >= 0.0).all()) bad("dq_max: every limit must be >= 0");
  const Eigen::MatrixXd JW = J * dq_max.asDiagonal();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(JW, Eigen::ComputeFullU);
  CapacityEllipsoid e;
  e.radii = svd.singularValues();
  e.rotation = svd.matrixU();
  return e;
}

}  // namespace stiffrt::python
