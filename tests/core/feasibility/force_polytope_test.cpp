// Force polytope, SFP polytope and force ellipsoid: closed forms for square
// Jacobians, vertex/constraint structure, radial boundary checks, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "feasibility_planar_arm.hpp"
#include "stiffrt/core/feasibility/force_polytope.hpp"
#include "stiffrt/core/feasibility/polygon_geometry.hpp"
#include "stiffrt/core/feasibility/sfe.hpp"

using namespace stiffrt::core;
using stiffrt::test::deg;
using stiffrt::test::PlanarArm;
using stiffrt::test::q2;

namespace {

// Radius of {y : |B y|∞ ≤ 1} along unit u: 1 / max |B u|.
double radial(const Eigen::MatrixXd& B, const Eigen::VectorXd& u) { return 1.0 / (B * u).cwiseAbs().maxCoeff(); }

}  // namespace

// Non-redundant 2-link arm: the force polytope is J⁻ᵀ of the torque box — 4
// vertices J⁻ᵀ(±τ1, ±τ2), area 4 τ1 τ2 / |det J|.
TEST(ForcePolytope, SquareJacobianMapsTheTorqueBoxVertices) {
  const PlanarArm arm{{0.14, 0.12}};
  const TaskJacobian J = arm.jacobian(q2(10, 110));
  const JointVector lim = stiffrt::test::paper_limits();
  const Polytope p = force_polytope(J, lim);
  ASSERT_EQ(p.dim, 2);
  ASSERT_EQ(p.vertices.size(), 4u);
  const Eigen::Matrix2d JinvT = Eigen::Matrix2d(J).transpose().inverse();
  for (int sx : {-1, 1})
    for (int sy : {-1, 1}) {
      const Eigen::Vector2d f = JinvT * Eigen::Vector2d(sx * lim[0], sy * lim[1]);
      double best = 1e9;
      for (const auto& v : p.vertices) best = std::min(best, (v.head<2>() - f).norm());
      EXPECT_LT(best, 1e-9 * f.norm());
    }
  EXPECT_NEAR(p.measure, 4 * lim[0] * lim[1] / std::abs(Eigen::Matrix2d(J).determinant()), 1e-9 * p.measure);
}

// 3-D, n = m = 3: 8 vertices, volume 8 τ1 τ2 τ3 / |det J|, 6 faces.
TEST(ForcePolytope, CubeImageVolumeIn3d) {
  std::srand(21u);
  const TaskJacobian J = TaskJacobian::Random(3, 3) + 2.0 * TaskJacobian::Identity(3, 3);
  JointVector lim(3);
  lim << 3, 5, 7;
  const Polytope p = force_polytope(J, lim);
  EXPECT_EQ(p.vertices.size(), 8u);
  EXPECT_EQ(p.faces.size(), 6u);
  EXPECT_NEAR(p.measure, 8 * 3 * 5 * 7 / std::abs(Eigen::Matrix3d(J).determinant()), 1e-9 * p.measure);
}

// Redundant arms (2-D with 4 joints, 3-D with 7): every vertex maps to a
// point of the torque box with at least m joints on their limits (a face or
// vertex of the box); every vertex satisfies all constraints; the boundary
// along any direction (closed form 1/max|Wτ Jᵀ u|) lies on the polygon
// (2-D area equals the area through many boundary points; 3-D volume equals
// the radial quadrature).
TEST(ForcePolytope, RedundantVerticesSitOnTorqueBoxFaces) {
  const PlanarArm arm{{0.2, 0.2, 0.2, 0.2}};
  JointVector q(4);
  q << 0.3, 0.6, -0.4, 0.8;
  JointVector lim(4);
  lim << 5, 4, 3, 2;
  const TaskJacobian J = arm.jacobian(q);
  const Polytope p = force_polytope(J, lim);
  ASSERT_GE(p.vertices.size(), 4u);
  const Eigen::MatrixXd B = Eigen::VectorXd(torque_scaling(lim)).asDiagonal() * Eigen::MatrixXd(J.transpose());
  for (std::size_t k = 0; k < p.vertices.size(); ++k) {
    const Eigen::VectorXd tau_hat = B * Eigen::VectorXd(p.vertices[k].head<2>());
    EXPECT_LE(tau_hat.cwiseAbs().maxCoeff(), 1.0 + 1e-9);
    EXPECT_GE(p.active[k].size(), 2u);
    for (int c : p.active[k]) EXPECT_NEAR(tau_hat[c / 2], c % 2 == 0 ? 1.0 : -1.0, 1e-7);
  }
  std::vector<Eigen::Vector2d> ring;
  for (const auto& u : circle_directions(20000)) ring.push_back(radial(B, u) * u);
  EXPECT_NEAR(p.measure, polygon_area(ring), 1e-5 * p.measure);

  std::srand(33u);
  const TaskJacobian J7 = TaskJacobian::Random(3, 7);
  JointVector lim7(7);
  lim7 << 176, 176, 100, 100, 100, 38, 38;
  const Polytope p7 = force_polytope(J7, lim7);
  const Eigen::MatrixXd B7 = Eigen::VectorXd(torque_scaling(lim7)).asDiagonal() * Eigen::MatrixXd(J7.transpose());
  for (std::size_t k = 0; k < p7.vertices.size(); ++k) {
    EXPECT_LE((B7 * p7.vertices[k]).cwiseAbs().maxCoeff(), 1.0 + 1e-9);
    EXPECT_GE(p7.active[k].size(), 3u);
  }
  std::vector<double> radii;
  for (const auto& u : fibonacci_sphere(40000)) radii.push_back(radial(B7, u));
  EXPECT_NEAR(p7.measure, star_volume_from_radii(radii), 2e-3 * p7.measure);
}

// SFP polytope = force polytope with J → Kc J; the SFE is inscribed in it
// (every SFE boundary point satisfies the SFP constraints).
TEST(ForcePolytope, SfeIsInscribedInTheSfp) {
  const PlanarArm arm{{0.14, 0.12}};
  for (const JointVector& q : {q2(10, 110), q2(31, 59)}) {
    const TaskJacobian J = arm.jacobian(q);
    const JointVector lim = stiffrt::test::paper_limits();
    const TaskMatrix Kc = stiffrt::test::paper_kc();
    const Polytope sfp = sfp_polytope(J, Kc, lim);
    const Polytope fp = force_polytope(TaskJacobian(Kc * J), lim);
    EXPECT_NEAR(sfp.measure, fp.measure, 1e-12 * fp.measure);
    TaskMatrix A;
    sfe_matrix(J, Kc, torque_scaling(lim), A);
    const Eigen::MatrixXd B = Eigen::VectorXd(torque_scaling(lim)).asDiagonal() * Eigen::MatrixXd(J.transpose() * Kc);
    for (const auto& u : circle_directions(360)) {
      double s = 0.0;
      ASSERT_EQ(sfe_sigma(A, TaskVector(u), s), FeasibilityStatus::kOk);
      EXPECT_LE((B * (s * u)).cwiseAbs().maxCoeff(), 1.0 + 1e-12);
    }
  }
}

// Yoshikawa ellipsoid (unit limits): semi-axes 1/singular values of J.
TEST(ForceEllipsoid, SemiAxesAreReciprocalSingularValues) {
  const PlanarArm arm{{0.14, 0.12}};
  const TaskJacobian J = arm.jacobian(q2(10, 110));
  const Ellipsoid e = force_ellipsoid(J, JointVector::Ones(2));
  Eigen::JacobiSVD<Eigen::MatrixXd> svd{Eigen::MatrixXd(J)};
  EXPECT_NEAR(e.semi_axes[0], 1.0 / svd.singularValues()[1], 1e-9);
  EXPECT_NEAR(e.semi_axes[1], 1.0 / svd.singularValues()[0], 1e-9);
  // Scaled variant eq. (4): boundary forces produce |Wτ Jᵀ f|₂ = 1.
  const JointVector lim = stiffrt::test::paper_limits();
  const Ellipsoid es = force_ellipsoid(J, lim);
  for (int i = 0; i < 2; ++i) {
    const Eigen::VectorXd f = es.semi_axes[i] * es.axes.col(i);
    EXPECT_NEAR((Eigen::VectorXd(torque_scaling(lim)).asDiagonal() * Eigen::MatrixXd(J.transpose()) * f).norm(), 1.0,
                1e-12);
  }
}

// 6-D task: the translational section is the polytope of the position rows.
TEST(ForcePolytope, SixDimensionalSectionUsesTheChosenAxes) {
  std::srand(44u);
  const TaskJacobian J = TaskJacobian::Random(6, 7);
  const JointVector lim = JointVector::Constant(7, 50.0);
  const Polytope sec = force_polytope(J, lim, {0, 1, 2});
  const Polytope pos = force_polytope(TaskJacobian(J.topRows(3)), lim);
  EXPECT_NEAR(sec.measure, pos.measure, 1e-12 * pos.measure);
  const Polytope plane = force_polytope(J, lim, {0, 4});
  EXPECT_EQ(plane.dim, 2);
}

// Bad input: clear exceptions.
TEST(ForcePolytope, BadInputThrowsWithAMessage) {
  const PlanarArm arm{{0.14, 0.12}};
  JointVector lim(2);
  lim << 3.0, -1.0;
  try {
    force_polytope(arm.jacobian(q2(10, 110)), lim);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("joint 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(force_polytope(arm.jacobian(q2(10, 0)), stiffrt::test::paper_limits()), std::invalid_argument);
  std::srand(1u);
  EXPECT_THROW(force_polytope(TaskJacobian::Random(6, 7), JointVector::Ones(7)), std::invalid_argument);
  EXPECT_THROW(force_polytope(TaskJacobian::Random(6, 7), JointVector::Ones(7), {0, 9}), std::invalid_argument);
  EXPECT_THROW(sfp_polytope(arm.jacobian(q2(10, 110)), TaskMatrix::Identity(3, 3), stiffrt::test::paper_limits()),
               std::invalid_argument);
  EXPECT_THROW(circle_directions(2), std::invalid_argument);
}
