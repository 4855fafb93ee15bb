// The hold law's inverse-inertia diagonal comes from the LDLᵀ factors
// without forming M⁻¹; checked against Eigen's full inverse of the same M,
// and the torque against the closed form g − rate q̇ / (M⁻¹)_ii.
#include "stiffrt/firmware_rt/safety/hold_torque.hpp"

#include <gtest/gtest.h>

#include <array>
#include <random>
#include <string>

#include <Eigen/LU>

#include "alloc_counter.hpp"
#include "stiffrt/core/model/dynamics.hpp"
#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/model/model_loader.hpp"
#include "stiffrt/firmware_rt/telemetry/telemetry_samples.hpp"

namespace stiffrt::firmware_rt {
namespace {

core::RobotModel robot(const std::string& name) {
  return core::load_robot_model(std::string(STIFFRT_CONFIG_DIR) + "/robots/" + name);
}

// M(q) and g(q) by core directly, independent of HoldTorque's workspace.
struct Reference {
  core::JointMatrix minv;
  core::JointVector g;
};
Reference reference(const core::RobotModel& model, const core::JointVector& q) {
  core::Workspace ws(model);
  core::forward_kinematics(model, q, ws);
  core::mass_matrix_and_gravity(model, ws);
  return {ws.M.inverse(), ws.g};
}

class HoldTorqueOnRobot : public ::testing::TestWithParam<std::string> {};

// (M⁻¹)_ii from the factors equals the diagonal of the full inverse, over random poses.
TEST_P(HoldTorqueOnRobot, InverseMassDiagonalMatchesTheFullInverse) {
  const core::RobotModel model = robot(GetParam());
  const int n = model.dof();
  HoldTorque hold(model, 20.0, true);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-2.0, 2.0);
  std::array<double, kMaxJoints> tau{};
  for (int trial = 0; trial < 50; ++trial) {
    core::JointVector q(n), qd = core::JointVector::Zero(n);
    for (int i = 0; i < n; ++i) q[i] = angle(rng);
    hold.compute(q, qd, std::span<double>(tau.data(), static_cast<std::size_t>(n)));
    const Reference ref = reference(model, q);
    for (int i = 0; i < n; ++i) {
      EXPECT_NEAR(hold.inverse_mass_diagonal()[i], ref.minv(i, i), 1e-10 * std::abs(ref.minv(i, i)))
          << GetParam() << " joint " << i + 1 << " trial " << trial;
    }
  }
}

// τ_i = g_i − rate q̇_i / (M⁻¹)_ii; without gravity compensation only the damping.
TEST_P(HoldTorqueOnRobot, TorqueIsGravityMinusInertiaScaledDamping) {
  const core::RobotModel model = robot(GetParam());
  const int n = model.dof();
  const double rate = 20.0;
  core::JointVector q(n), qd(n);
  for (int i = 0; i < n; ++i) {
    q[i] = 0.3 * (i + 1) - 0.9;
    qd[i] = 0.5 - 0.2 * i;
  }
  const Reference ref = reference(model, q);
  std::array<double, kMaxJoints> with{}, without{};
  HoldTorque(model, rate, true).compute(q, qd, std::span<double>(with.data(), static_cast<std::size_t>(n)));
  HoldTorque(model, rate, false).compute(q, qd, std::span<double>(without.data(), static_cast<std::size_t>(n)));
  for (int i = 0; i < n; ++i) {
    const double damping = rate * qd[i] / ref.minv(i, i);
    const auto k = static_cast<std::size_t>(i);
    EXPECT_NEAR(with[k], ref.g[i] - damping, 1e-9 * (1.0 + std::abs(ref.g[i]))) << "joint " << i + 1;
    EXPECT_NEAR(without[k], -damping, 1e-9 * (1.0 + std::abs(damping))) << "joint " << i + 1;
  }
}

// The drives' armature joins the inertia each joint sees: the damping is
// rate · q̇_i / ((M + diag(a))⁻¹)_ii, with the inverse taken here in full.
TEST_P(HoldTorqueOnRobot, ArmatureJoinsTheInertiaEachJointSees) {
  const core::RobotModel model = robot(GetParam());
  const int n = model.dof();
  const double rate = 50.0;
  core::JointVector q(n), qd(n), armature(n);
  for (int i = 0; i < n; ++i) {
    q[i] = 0.2 * (i + 1) - 0.5;
    qd[i] = 0.3 + 0.1 * i;
    armature[i] = 0.01 * (n - i);
  }
  core::Workspace ws(model);
  core::forward_kinematics(model, q, ws);
  core::mass_matrix_and_gravity(model, ws);
  core::JointMatrix M = ws.M;
  M.diagonal() += armature;
  const core::JointMatrix minv = M.inverse();
  std::array<double, kMaxJoints> tau{}, bare{};
  HoldTorque(model, rate, true, armature).compute(q, qd, std::span<double>(tau.data(), static_cast<std::size_t>(n)));
  HoldTorque(model, rate, true).compute(q, qd, std::span<double>(bare.data(), static_cast<std::size_t>(n)));
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double expected = ws.g[i] - rate * qd[i] / minv(i, i);
    EXPECT_NEAR(tau[k], expected, 1e-9 * (1.0 + std::abs(expected))) << "joint " << i + 1;
    EXPECT_LT(tau[k] - ws.g[i], bare[k] - ws.g[i]) << "joint " << i + 1 << ": armature adds damping";
  }
}

// compute() is on the 1 kHz path: no heap.
TEST_P(HoldTorqueOnRobot, ComputeNeverAllocates) {
  const core::RobotModel model = robot(GetParam());
  const int n = model.dof();
  HoldTorque hold(model, 20.0, true);
  const core::JointVector q = core::JointVector::Constant(n, 0.4), qd = core::JointVector::Constant(n, 0.1);
  std::array<double, kMaxJoints> tau{};
  const std::span<double> out(tau.data(), static_cast<std::size_t>(n));
  hold.compute(q, qd, out);
  stiffrt::test::AllocationCounter counter;
  for (int i = 0; i < 10; ++i) hold.compute(q, qd, out);
  EXPECT_EQ(counter.count(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Robots, HoldTorqueOnRobot,
                         ::testing::Values("paper_2link.yaml", "paper_4link.yaml", "kuka_lwr4.yaml"));

}  // namespace
}  // namespace stiffrt::firmware_rt
