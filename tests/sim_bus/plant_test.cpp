// The plant against closed forms and independent computations (core's
// dynamics, Eigen's full-pivot LU instead of the plant's LDLT).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/LU>

#include "sim_test_util.hpp"
#include "stiffrt/core/model/dynamics.hpp"
#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/sim_bus/plant.hpp"
#include "test_models.hpp"

namespace stiffrt::sim_bus {
namespace {

using core::JointVector;

// Total energy ½ q̇ᵀ M q̇ − Σ m_k g·c_k, computed here from core's M and FK
// (link COMs from the link poses), not by the plant.
double energy(const core::RobotModel& model, const JointVector& q, const JointVector& qd) {
  core::Workspace ws(model);
  core::mass_matrix(model, q, ws);
  const double kinetic = 0.5 * qd.dot(ws.M * qd);
  core::forward_kinematics(model, q, ws);
  double potential = 0.0;
  for (int k = 0; k < model.dof(); ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const Eigen::Vector3d com = ws.X_W_link[ku] * model.links[ku].com_m;
    potential -= model.links[ku].mass_kg * model.gravity_W.dot(com);
  }
  return kinetic + potential;
}

struct EnergyRun {
  double max_error_J = 0.0;
  double max_kinetic_J = 0.0;
};

EnergyRun max_energy_error(const core::RobotModel& model, const JointVector& q0, int substeps) {
  Plant plant(model, test::bare_plant());
  plant.reset(q0, JointVector::Zero(model.dof()));
  ConstantTorque none(JointVector::Zero(model.dof()));
  const double e0 = energy(model, q0, JointVector::Zero(model.dof()));
  EnergyRun run;
  core::Workspace ws(model);
  for (int t = 0; t < 500; ++t) {
    plant.step(none, 1e-3, substeps);
    run.max_error_J = std::max(run.max_error_J, std::abs(energy(model, plant.q(), plant.qd()) - e0));
    core::mass_matrix(model, plant.q(), ws);
    run.max_kinetic_J = std::max(run.max_kinetic_J, 0.5 * plant.qd().dot(ws.M * plant.qd()));
  }
  return run;
}

// With no torque, no friction and no end stops the energy is conserved up to
// an integration error that stays bounded and shrinks with the substep.
TEST(Plant, EnergyErrorIsBoundedAndShrinksWithTheSubstep) {
  const core::RobotModel model = test::make_lwr4_like();
  JointVector q0(7);
  q0 << 0.3, 0.9, -0.4, -1.1, 0.5, 0.8, 0.2;
  const EnergyRun r5 = max_energy_error(model, q0, 5);
  const EnergyRun r10 = max_energy_error(model, q0, 10);
  const double e5 = r5.max_error_J, e10 = r10.max_error_J, e40 = max_energy_error(model, q0, 40).max_error_J;
  // The arm falls from rest for 0.5 s, turning potential into kinetic energy;
  // first-order symplectic Euler keeps the error O(h): dividing h by 4 cuts it ~4x.
  EXPECT_LT(e10, 0.01 * r10.max_kinetic_J) << "energy error with 10 substeps of 0.1 ms: " << e10
                                            << " J of at most " << r10.max_kinetic_J << " J kinetic";
  EXPECT_LT(e10, e5);
  EXPECT_LT(e40, e10 / 2.5) << "e5=" << e5 << " e10=" << e10 << " e40=" << e40;
  RecordProperty("energy_error_J_5_10_40", std::to_string(e5) + " " + std::to_string(e10) + " " + std::to_string(e40));
}

// Gravity-compensating torques from core's gravity_torque hold the arm still.
TEST(Plant, GravityCompensationHoldsTheArmStill) {
  const core::RobotModel model = test::make_lwr4_like();
  JointVector q0(7);
  q0 << 0.1, 0.7, 0.2, -1.0, 0.3, 0.6, -0.2;
  core::Workspace ws(model);
  core::gravity_torque(model, q0, ws);
  for (int i = 0; i < 7; ++i) ASSERT_LT(std::abs(ws.g[i]), model.joints[static_cast<std::size_t>(i)].limits.torque_max_Nm);
  PlantOptions opts;  // friction on (zero in this model), end stops on
  Plant plant(model, opts);
  plant.reset(q0, JointVector::Zero(7));
  ConstantTorque hold(ws.g);
  for (int t = 0; t < 1000; ++t) plant.step(hold, 1e-3, 10);
  EXPECT_LT((plant.q() - q0).norm(), 1e-9);
  EXPECT_LT(plant.qd().norm(), 1e-9);
}

// A torque above the joint's limit is applied at the limit, and the first
// acceleration is M⁻¹(τ_lim − g) (solved here by full-pivot LU).
TEST(Plant, TorqueAboveTheLimitIsClipped) {
  const core::RobotModel model = test::make_lwr4_like();
  JointVector q0 = JointVector::Zero(7);
  q0[1] = 0.5;
  Plant plant(model, test::bare_plant());
  plant.reset(q0, JointVector::Zero(7));
  JointVector cmd = JointVector::Zero(7);
  cmd[0] = 1000.0;   // limit 176
  cmd[5] = -500.0;   // limit 38
  ConstantTorque src(cmd);
  plant.step(src, 1e-6, 1);
  EXPECT_EQ(plant.tau_applied()[0], 176.0);
  EXPECT_EQ(plant.tau_applied()[5], -38.0);
  EXPECT_EQ(plant.tau_commanded()[0], 1000.0);
  core::Workspace ws(model);
  core::mass_matrix(model, q0, ws);
  core::gravity_torque(model, q0, ws);
  JointVector tau = plant.tau_applied();
  const Eigen::MatrixXd M = ws.M;
  const Eigen::VectorXd expected = M.fullPivLu().solve(Eigen::VectorXd(tau - ws.g));
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(plant.qdd()[i], expected[i], 1e-9 * (1.0 + std::abs(expected[i])));
}

// Open loop against the model: small torque steps on top of gravity
// compensation give the accelerations M⁻¹ δτ predicts (random chains).
TEST(Plant, SmallTorqueStepsGiveTheAccelerationsMInversePredicts) {
  std::mt19937 rng(11);
  for (int dof : {2, 4, 7}) {
    const core::RobotModel model = test::make_random_chain(dof, 40u + static_cast<std::uint32_t>(dof),
                                                           core::TaskSpace::kPosition3D, false);
    const JointVector q0 = test::random_q(model, rng);
    core::Workspace ws(model);
    core::mass_matrix(model, q0, ws);
    core::gravity_torque(model, q0, ws);
    const Eigen::MatrixXd M = ws.M;
    for (int trial = 0; trial < 5; ++trial) {
      const JointVector dtau = test::random_joint_vector(dof, 0.2, rng);
      Plant plant(model, test::bare_plant());
      plant.reset(q0, JointVector::Zero(dof));
      ConstantTorque src(JointVector(ws.g + dtau));
      const double dt = 1e-5;
      plant.step(src, dt, 1);
      const Eigen::VectorXd predicted = M.fullPivLu().solve(Eigen::VectorXd(dtau));
      const Eigen::VectorXd measured = Eigen::VectorXd(plant.qd()) / dt;  // from rest
      EXPECT_LT((measured - predicted).norm(), 1e-8 * (1.0 + predicted.norm())) << "dof " << dof;
    }
  }
}

// Armature a adds to the diagonal of M: from rest, a small torque step δτ
// accelerates the arm by (M + diag(a))⁻¹ δτ (solved here with Eigen's LU),
// and a wrong-length or negative armature is refused at construction.
TEST(Plant, ArmatureAddsToTheDiagonalOfM) {
  std::mt19937 rng(17);
  const core::RobotModel model = test::make_random_chain(7, 71u, core::TaskSpace::kPose6D, false);
  const JointVector q0 = test::random_q(model, rng);
  core::Workspace ws(model);
  core::mass_matrix(model, q0, ws);
  core::gravity_torque(model, q0, ws);
  JointVector a(7);
  a << 0.2, 0.2, 0.1, 0.1, 0.05, 0.03, 0.03;
  PlantOptions opts = test::bare_plant();
  opts.actuator.armature_kgm2.assign(a.data(), a.data() + 7);
  const Eigen::MatrixXd M_arm = Eigen::MatrixXd(ws.M) + Eigen::MatrixXd(a.asDiagonal());
  for (int trial = 0; trial < 5; ++trial) {
    const JointVector dtau = test::random_joint_vector(7, 0.2, rng);
    Plant plant(model, opts);
    plant.reset(q0, JointVector::Zero(7));
    ConstantTorque src(JointVector(ws.g + dtau));
    const double dt = 1e-5;
    plant.step(src, dt, 1);
    const Eigen::VectorXd predicted = M_arm.fullPivLu().solve(Eigen::VectorXd(dtau));
    const Eigen::VectorXd without = Eigen::MatrixXd(ws.M).fullPivLu().solve(Eigen::VectorXd(dtau));
    const Eigen::VectorXd measured = Eigen::VectorXd(plant.qd()) / dt;
    EXPECT_LT((measured - predicted).norm(), 1e-8 * (1.0 + predicted.norm()));
    EXPECT_GT((measured - without).norm(), 1e-3 * without.norm());  // the armature did change the motion
  }
  PlantOptions short_list = opts;
  short_list.actuator.armature_kgm2.pop_back();
  EXPECT_THROW(Plant(model, short_list), std::invalid_argument);
  PlantOptions negative = opts;
  negative.actuator.armature_kgm2[3] = -0.1;
  EXPECT_THROW(Plant(model, negative), std::invalid_argument);
}

// The first-order actuator lag follows 1 − exp(−t/T) exactly.
TEST(Plant, ActuatorLagIsFirstOrder) {
  const core::RobotModel model = test::make_paper_4link();
  PlantOptions opts = test::bare_plant();
  opts.actuator.time_constant_s = 2e-3;
  Plant plant(model, opts);
  plant.reset(JointVector::Zero(4), JointVector::Zero(4));
  JointVector cmd = JointVector::Zero(4);
  cmd[0] = 1.0;
  ConstantTorque src(cmd);
  for (int t = 1; t <= 4; ++t) {
    plant.step(src, 1e-3, 10);
    EXPECT_NEAR(plant.tau_applied()[0], 1.0 - std::exp(-t * 1e-3 / 2e-3), 1e-12);
  }
}

// Viscous and Coulomb friction only dissipate: with no torque the energy of
// a horizontal arm never rises and the motion dies out.
TEST(Plant, FrictionDissipates) {
  core::RobotModel model = test::make_paper_4link();  // horizontal: g(q) = 0
  for (auto& j : model.joints) {
    j.viscous_friction = 0.1;
    j.coulomb_friction_Nm = 0.01;
  }
  PlantOptions opts;
  opts.end_stops.stiffness_Nm_per_rad = 0.0;
  Plant plant(model, opts);
  JointVector qd0(4);
  qd0 << 2.0, -1.0, 0.5, 1.5;
  plant.reset(JointVector::Zero(4), qd0);
  ConstantTorque none(JointVector::Zero(4));
  const double e0 = energy(model, plant.q(), plant.qd());
  double e_prev = e0;
  for (int t = 0; t < 3000; ++t) {
    plant.step(none, 1e-3, 10);
    const double e = energy(model, plant.q(), plant.qd());
    ASSERT_LE(e, e_prev + 1e-9) << "tick " << t;
    e_prev = e;
  }
  EXPECT_LT(e_prev, 0.5 * e0);
}

// A joint pushed past its position limit is pushed back by the end stop.
TEST(Plant, EndStopHoldsTheJointAtItsLimit) {
  const core::RobotModel model = test::make_paper_4link();  // limits ±π
  PlantOptions opts;
  opts.end_stops.stiffness_Nm_per_rad = 200.0;
  opts.end_stops.damping_Nm_s_per_rad = 1.0;
  Plant plant(model, opts);
  JointVector qd0 = JointVector::Zero(4);
  qd0[3] = 5.0;
  JointVector q0 = JointVector::Zero(4);
  q0[3] = 3.0;
  plant.reset(q0, qd0);
  ConstantTorque push(JointVector::Zero(4));
  push.torque()[3] = 1.0;  // keeps pressing into the stop
  for (int t = 0; t < 3000; ++t) plant.step(push, 1e-3, 10);
  // Equilibrium inside the stop: k·(q − q_max) = 1 N·m.
  EXPECT_NEAR(plant.q()[3], std::numbers::pi + 1.0 / 200.0, 1e-3);
}

// Displacement profile: the force is K (anchor0 + s(t) d − x) − D ẋ with
// anchor0 the tool position at reset and x from core's FK of the true q.
TEST(Plant, DisplacementProfileGivesTheSpringForce) {
  const core::RobotModel model = test::make_paper_4link();
  PlantOptions opts = test::bare_plant();
  opts.environment.kind = EnvironmentKind::kDisplacement;
  opts.environment.direction_W = Eigen::Vector3d(0, 2, 0);  // normalised by the plant
  opts.environment.profile = {ProfileShape::kRamp, 0.05, 0.1, 0.0, 0.0};
  opts.environment.stiffness_N_per_m = 1000.0;
  opts.environment.damping_N_s_per_m = 2.0;
  Plant plant(model, opts);
  JointVector q0(4);
  q0 << 0.0, 0.5, 0.5, 0.5;
  plant.reset(q0, JointVector::Zero(4));
  core::Workspace ws(model);
  core::forward_kinematics(model, q0, ws);
  const Eigen::Vector3d anchor0 = ws.X_W_tool.translation();
  EXPECT_LT((plant.anchor_W() - anchor0).norm(), 1e-15);
  EXPECT_LT(plant.f_ext_W().norm(), 1e-12);  // spring at rest
  ConstantTorque none(JointVector::Zero(4));
  double max_fy = 0.0;
  for (int t = 1; t <= 300; ++t) {
    plant.step(none, 1e-3, 10);
    const double time = t * 1e-3;
    const double s = std::min(0.1 * time, 0.05);
    core::forward_kinematics(model, plant.q(), ws);
    core::task_jacobian(model, ws);
    Eigen::Vector3d xd = Eigen::Vector3d::Zero();
    for (int j = 0; j < 4; ++j) xd += ws.Jv_W[static_cast<std::size_t>(j)] * plant.qd()[j];
    const Eigen::Vector3d expected =
        1000.0 * (anchor0 + s * Eigen::Vector3d::UnitY() - ws.X_W_tool.translation()) - 2.0 * xd;
    ASSERT_LT((plant.f_ext_W() - expected).norm(), 1e-9 * (1.0 + expected.norm())) << "tick " << t;
    // τ_ext = Jᵀ f with the planar task Jacobian (x, y rows).
    const Eigen::MatrixXd J = ws.J;
    const Eigen::VectorXd tau_expected = J.transpose() * Eigen::Vector2d(expected.x(), expected.y());
    const Eigen::VectorXd tau_plant = plant.tau_external();
    ASSERT_LT((tau_plant - tau_expected).norm(), 1e-9 * (1.0 + tau_expected.norm()));
    max_fy = std::max(max_fy, plant.f_ext_W().y());
  }
  EXPECT_GT(max_fy, 1.0);  // the moving anchor pulls the tool toward +y
}

// Force profile: f = amplitude sin(2π f t) d, whatever the arm does.
TEST(Plant, SineForceProfile) {
  const core::RobotModel model = test::make_paper_2link();
  PlantOptions opts = test::bare_plant();
  opts.environment.kind = EnvironmentKind::kForce;
  opts.environment.direction_W = Eigen::Vector3d::UnitX();
  opts.environment.profile = {ProfileShape::kSine, 3.0, 0.0, 5.0, 0.01};
  Plant plant(model, opts);
  plant.reset(JointVector::Constant(2, 0.4), JointVector::Zero(2));
  ConstantTorque none(JointVector::Zero(2));
  for (int t = 1; t <= 100; ++t) {
    plant.step(none, 1e-3, 4);
    const double time = t * 1e-3;
    const double expected = time < 0.01 ? 0.0 : 3.0 * std::sin(2.0 * std::numbers::pi * 5.0 * (time - 0.01));
    ASSERT_NEAR(plant.f_ext_W().x(), expected, 1e-9);
    ASSERT_EQ(plant.f_ext_W().y(), 0.0);
  }
}

TEST(Plant, ResetRejectsAWrongSize) {
  Plant plant(test::make_paper_2link(), test::bare_plant());
  EXPECT_THROW(plant.reset(JointVector::Zero(3), JointVector::Zero(3)), std::invalid_argument);
}

}  // namespace
}  // namespace stiffrt::sim_bus
