#include "stiffrt/core/feasibility/polytope_projection.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "stiffrt/core/feasibility/polygon_geometry.hpp"

namespace stiffrt::core {

std::vector<Eigen::Vector2d> project_vertices(const std::vector<Eigen::VectorXd>& vertices, std::array<int, 2> axes) {
  std::vector<Eigen::Vector2d> pts;
  pts.reserve(vertices.size());
  for (const Eigen::VectorXd& v : vertices) {
    if (axes[0] < 0 || axes[1] < 0 || axes[0] >= v.size() || axes[1] >= v.size() || axes[0] == axes[1]) {
      throw std::invalid_argument("project_vertices: axes " + std::to_string(axes[0]) + ", " + std::to_string(axes[1]) +
                                  " are not two coordinates of a " + std::to_string(v.size()) + "-D vertex");
    }
    pts.emplace_back(v[axes[0]], v[axes[1]]);
  }
  return convex_hull_2d(std::move(pts), 1e-10);
}

HPolytopeVertices sfp_vertices(const TaskJacobian& J, const TaskMatrix& Kc, const JointVector& torque_limits_Nm) {
  const int m = static_cast<int>(J.rows());
  const int n = static_cast<int>(J.cols());
  if (Kc.rows() != m || Kc.cols() != m || torque_limits_Nm.size() != n || m == 0 || n == 0) {
    throw std::invalid_argument("sfp_vertices: sizes of J (" + std::to_string(m) + "x" + std::to_string(n) + "), Kc (" +
                                std::to_string(Kc.rows()) + "x" + std::to_string(Kc.cols()) + ") and torque limits (" +
                                std::to_string(torque_limits_Nm.size()) + ") disagree");
  }
  if (!J.allFinite() || !Kc.allFinite() || !torque_limits_Nm.allFinite()) {
    throw std::invalid_argument("sfp_vertices: J, Kc or the torque limits are not finite");
  }
  Eigen::MatrixXd B = J.transpose() * Kc;  // n x m: τ per unit δx
  for (int i = 0; i < n; ++i) {
    if (!(torque_limits_Nm[i] > 0.0)) {
      throw std::invalid_argument("sfp_vertices: torque limit of joint " + std::to_string(i + 1) + " must be > 0");
    }
    B.row(i) /= torque_limits_Nm[i];  // Wτ
  }
  // A joint whose torque no δx changes bounds nothing: leave its rows out.
  const double scale = B.cwiseAbs().maxCoeff();
  std::vector<int> rows;
  for (int i = 0; i < n; ++i) {
    if (B.row(i).norm() > 1e-12 * scale) rows.push_back(i);
  }
  const int p = static_cast<int>(rows.size());
  Eigen::MatrixXd A(2 * p, m);
  for (int r = 0; r < p; ++r) {
    A.row(2 * r) = B.row(rows[static_cast<std::size_t>(r)]);
    A.row(2 * r + 1) = -B.row(rows[static_cast<std::size_t>(r)]);
  }
  if (p == 0) {
    HPolytopeVertices out;
    out.status = HPolytopeStatus::kUnbounded;
    return out;
  }
  HPolytopeVertices out = h_polytope_vertices(A, Eigen::VectorXd::Ones(2 * p));
  // Active rows as joint codes: 2i for +(Wτ Jᵀ Kc δx)ᵢ = 1, 2i+1 for −.
  for (auto& act : out.active) {
    for (int& a : act) a = 2 * rows[static_cast<std::size_t>(a / 2)] + a % 2;
  }
  return out;
}

double max_coordinate(const std::vector<Eigen::VectorXd>& vertices, int axis) {
  double best = -std::numeric_limits<double>::infinity();
  for (const Eigen::VectorXd& v : vertices) {
    if (axis < 0 || axis >= v.size()) throw std::invalid_argument("max_coordinate: axis " + std::to_string(axis) + " out of range");
    best = std::max(best, v[axis]);
  }
  return best;
}

}  // namespace stiffrt::core
