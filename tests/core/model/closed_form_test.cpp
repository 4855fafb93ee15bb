// Kinematics and dynamics of small arms compared with their textbook closed
// forms, including prismatic joints.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "stiffrt/core/model/dynamics.hpp"
#include "stiffrt/core/model/kinematics.hpp"
#include "test_models.hpp"

namespace stiffrt::test {
namespace {

using core::JointType;
using core::JointVector;
using core::RobotModel;
using core::Workspace;

// Izz of the planar test arms' rods (solid cylinders of radius 0.01 m along x).
double rod_izz(double m, double L) { return m * (3.0 * 0.01 * 0.01 + L * L) / 12.0; }

// Paper 2-link arm: x = L1 c1 + L2 c12, the standard planar J, M and c.
TEST(ClosedForm, PaperTwoLinkMatchesTextbookFormulas) {
  const RobotModel model = make_paper_2link();
  const double L1 = 0.14;
  const double L2 = 0.12;
  const double m1 = model.links[0].mass_kg;
  const double m2 = model.links[1].mass_kg;
  const double lc1 = L1 / 2;
  const double lc2 = L2 / 2;
  const double I1 = rod_izz(m1, L1);
  const double I2 = rod_izz(m2, L2);
  Workspace ws(model);
  std::mt19937 rng(3);
  for (int pose = 0; pose < 20; ++pose) {
    const JointVector q = random_q(model, rng);
    const JointVector qd = random_joint_vector(2, 3.0, rng);
    const double c1 = std::cos(q[0]), s1 = std::sin(q[0]);
    const double c12 = std::cos(q[0] + q[1]), s12 = std::sin(q[0] + q[1]);
    const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);

    core::forward_kinematics(model, q, ws);
    core::task_jacobian(model, ws);
    EXPECT_NEAR(ws.x[0], L1 * c1 + L2 * c12, 1e-15);
    EXPECT_NEAR(ws.x[1], L1 * s1 + L2 * s12, 1e-15);
    Eigen::Matrix2d J;
    J << -L1 * s1 - L2 * s12, -L2 * s12, L1 * c1 + L2 * c12, L2 * c12;
    EXPECT_LT((ws.J - J).norm(), 1e-15);

    // ∂(Jᵀf)/∂q of the closed-form J.
    const Eigen::Vector2d f(1.5, -2.5);
    core::jacobian_transpose_force_derivative(model, f, ws);
    Eigen::Matrix2d D;
    D(0, 0) = (-L1 * c1 - L2 * c12) * f[0] + (-L1 * s1 - L2 * s12) * f[1];
    D(0, 1) = -L2 * c12 * f[0] - L2 * s12 * f[1];
    D(1, 0) = D(0, 1);
    D(1, 1) = D(0, 1);
    EXPECT_LT((ws.dJtf_dq - D).norm(), 1e-14);

    core::mass_matrix(model, q, ws);
    Eigen::Matrix2d M;
    M(0, 0) = m1 * lc1 * lc1 + I1 + m2 * (L1 * L1 + lc2 * lc2 + 2 * L1 * lc2 * c2) + I2;
    M(0, 1) = M(1, 0) = m2 * (lc2 * lc2 + L1 * lc2 * c2) + I2;
    M(1, 1) = m2 * lc2 * lc2 + I2;
    EXPECT_LT((ws.M - M).norm(), 1e-14);

    core::coriolis_torque(model, q, qd, ws);
    const double h = m2 * L1 * lc2 * s2;
    EXPECT_NEAR(ws.c[0], -h * (2 * qd[0] * qd[1] + qd[1] * qd[1]), 1e-13);
    EXPECT_NEAR(ws.c[1], h * qd[0] * qd[0], 1e-13);

    // Gravity along −z is normal to the plane of motion.
    core::gravity_torque(model, q, ws);
    EXPECT_LT(ws.g.norm(), 1e-15);
  }
}

// A polar arm: a revolute joint about z, then a prismatic joint along the
// rotating x axis carrying a point-like mass m2 at radius r = q2, with
// gravity along −y: M = diag(Izz1 + Izz2 + m2 r², m2),
// c = [2 m2 r ṙ θ̇, −m2 r θ̇²], g = m2 g0 [r cos θ, sin θ].
TEST(ClosedForm, PolarArmWithPrismaticJointMatchesTextbookFormulas) {
  RobotModel model;
  model.name = "polar";
  model.task = core::TaskSpace::kPlanarXY;
  model.gravity_W = Eigen::Vector3d(0, -9.81, 0);
  model.joints.resize(2);
  model.links.resize(2);
  for (auto& j : model.joints) j.limits.torque_max_Nm = 10;
  model.joints[0].axis = Eigen::Vector3d::UnitZ();
  model.joints[1].type = JointType::kPrismatic;
  model.joints[1].axis = Eigen::Vector3d::UnitX();
  const double m1 = 1.3, m2 = 0.7, Izz1 = 0.02, Izz2 = 0.003;
  model.links[0].mass_kg = m1;
  model.links[0].inertia_com_kgm2 = Eigen::Vector3d(0.03, 0.03, Izz1).asDiagonal();
  model.links[1].mass_kg = m2;
  model.links[1].inertia_com_kgm2 = Eigen::Vector3d(0.002, 0.002, Izz2).asDiagonal();
  ASSERT_NO_THROW(model.validate());

  Workspace ws(model);
  std::mt19937 rng(5);
  for (int pose = 0; pose < 20; ++pose) {
    JointVector q = random_joint_vector(2, 1.0, rng);
    q[0] *= 3.0;
    const JointVector qd = random_joint_vector(2, 2.0, rng);
    const JointVector qdd = random_joint_vector(2, 2.0, rng);
    const double th = q[0], r = q[1];

    core::forward_kinematics(model, q, ws);
    core::task_jacobian(model, ws);
    EXPECT_NEAR(ws.x[0], r * std::cos(th), 1e-15);
    EXPECT_NEAR(ws.x[1], r * std::sin(th), 1e-15);
    Eigen::Matrix2d J;
    J << -r * std::sin(th), std::cos(th), r * std::cos(th), std::sin(th);
    EXPECT_LT((ws.J - J).norm(), 1e-15);

    core::mass_matrix(model, q, ws);
    Eigen::Matrix2d M = Eigen::Vector2d(Izz1 + Izz2 + m2 * r * r, m2).asDiagonal();
    EXPECT_LT((ws.M - M).norm(), 1e-14);

    core::coriolis_torque(model, q, qd, ws);
    const Eigen::Vector2d c(2 * m2 * r * qd[1] * qd[0], -m2 * r * qd[0] * qd[0]);
    EXPECT_LT((ws.c - c).norm(), 1e-14);

    core::gravity_torque(model, q, ws);
    const Eigen::Vector2d g = m2 * 9.81 * Eigen::Vector2d(r * std::cos(th), std::sin(th));
    EXPECT_LT((ws.g - g).norm(), 1e-13);

    core::inverse_dynamics(model, q, qd, qdd, ws);
    EXPECT_LT((ws.tau - (M * qdd + c + g)).norm(), 1e-13);
  }
}

// A vertical lift (one prismatic joint along z): x = q, M = m, g = m g0,
// τ = m (q̈ + g0).
TEST(ClosedForm, VerticalLiftIsAPointMass) {
  RobotModel model;
  model.name = "lift";
  model.joints.resize(1);
  model.links.resize(1);
  model.joints[0].type = JointType::kPrismatic;
  model.joints[0].limits.torque_max_Nm = 100;
  model.links[0].mass_kg = 2.5;
  model.links[0].com_m = Eigen::Vector3d(0.1, 0.2, 0.3);
  model.links[0].inertia_com_kgm2 = Eigen::Matrix3d::Identity() * 0.01;
  ASSERT_NO_THROW(model.validate());
  Workspace ws(model);
  JointVector q(1), qd(1), qdd(1);
  q << 0.4;
  qd << 1.5;
  qdd << -0.7;
  core::forward_kinematics(model, q, ws);
  core::task_jacobian(model, ws);
  EXPECT_NEAR(ws.x[2], 0.4, 1e-15);
  EXPECT_NEAR(ws.J(2, 0), 1.0, 1e-15);
  core::mass_matrix(model, q, ws);
  EXPECT_NEAR(ws.M(0, 0), 2.5, 1e-15);
  core::gravity_torque(model, q, ws);
  EXPECT_NEAR(ws.g[0], 2.5 * 9.81, 1e-13);
  core::coriolis_torque(model, q, qd, ws);
  EXPECT_NEAR(ws.c[0], 0.0, 1e-15);
  core::inverse_dynamics(model, q, qd, qdd, ws);
  EXPECT_NEAR(ws.tau[0], 2.5 * (-0.7 + 9.81), 1e-13);
}

}  // namespace
}  // namespace stiffrt::test
