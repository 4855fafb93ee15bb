// Plane sections of the feasibility regions for the figures.
#include "figures/region_section.hpp"

#include <cmath>

#include <Eigen/Eigenvalues>

#include "stiffrt/core/feasibility/force_polytope.hpp"
#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/feasibility/polygon_geometry.hpp"
#include "stiffrt/core/feasibility/sfe.hpp"
#include "stiffrt/core/model/workspace.hpp"

namespace stiffrt::core::cli {
namespace {

std::vector<Eigen::Vector2d> ordered_vertices(const Polytope& p) {
  std::vector<Eigen::Vector2d> v;
  for (const auto& x : p.vertices) v.emplace_back(x.x(), x.y());
  order_convex_polygon(v);
  return v;
}

// Columns a, b of B (n x m).
Eigen::MatrixXd columns(const Eigen::MatrixXd& B, int a, int b) {
  Eigen::MatrixXd out(B.rows(), 2);
  out.col(0) = B.col(a);
  out.col(1) = B.col(b);
  return out;
}

}  // namespace

std::vector<Eigen::Vector2d> ellipse_outline(const Eigen::Matrix2d& G, int count) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(G);
  std::vector<Eigen::Vector2d> out;
  const Eigen::Vector2d ev = eig.eigenvalues();
  if (!(ev.minCoeff() > 0)) return out;  // unbounded section: nothing to draw
  const Eigen::Matrix2d T = eig.eigenvectors() * ev.cwiseSqrt().cwiseInverse().asDiagonal();
  for (int k = 0; k < count; ++k) {
    const double t = 2.0 * M_PI * k / count;
    out.push_back(T * Eigen::Vector2d(std::cos(t), std::sin(t)));
  }
  return out;
}

std::string axis_name(TaskSpace task, int axis) {
  static const char* kPos[] = {"x", "y", "z"};
  static const char* kPose[] = {"x", "y", "z", "wx", "wy", "wz"};
  if (task == TaskSpace::kPose6D) return kPose[axis];
  return kPos[axis];
}

std::vector<std::array<int, 2>> section_planes(TaskSpace task) {
  if (task == TaskSpace::kPlanarXY) return {{0, 1}};
  return {{0, 1}, {0, 2}, {1, 2}};
}

PlaneSection compute_plane_section(const RobotModel& model, const JointVector& q0, const TaskMatrix& Kc, int a,
                                   int b, int directions, const SfrOptions& options) {
  PlaneSection s;
  s.axes = {a, b};
  Workspace ws(model);
  forward_kinematics(model, q0, ws);
  task_jacobian(model, ws);
  const JointVector limits = model.torque_limits();
  const JointVector w = torque_scaling(limits);

  s.region = sfr_region_plane(model, q0, Kc, directions, {a, b}, options);
  for (const auto& ray : s.region.rays) {
    const TaskVector dx = ray.direction * ray.extent_m;
    s.sfr_m.emplace_back(dx[a], dx[b]);
    const TaskVector f = Kc * dx;  // the stiffness law along the ray
    s.sfr_force_N.emplace_back(f[a], f[b]);
  }
  s.sfp_m = ordered_vertices(sfp_polytope(ws.J, Kc, limits, {a, b}));
  s.force_polytope_N = ordered_vertices(force_polytope(ws.J, limits, {a, b}));

  // Sections of the ellipsoids: B = Wτ Jᵀ (force) or Wτ Jᵀ Kc (SFE), eq. (4)/(5),
  // restricted to the plane's coordinates; the section is yᵀ BᵀB y ≤ 1.
  const Eigen::MatrixXd WJt = w.asDiagonal() * Eigen::MatrixXd(ws.J.transpose());
  const Eigen::MatrixXd Bf = columns(WJt, a, b);
  const Eigen::MatrixXd Bx = columns(WJt * Eigen::MatrixXd(Kc), a, b);
  s.force_ellipse_N = ellipse_outline(Bf.transpose() * Bf);
  s.sfe_m = ellipse_outline(Bx.transpose() * Bx);
  return s;
}

}  // namespace stiffrt::core::cli
