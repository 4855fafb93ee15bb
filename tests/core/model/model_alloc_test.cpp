// Every per-tick model function runs without touching the heap.
#include <gtest/gtest.h>

#include <random>

#include "alloc_counter.hpp"
#include "stiffrt/core/model/dynamics.hpp"
#include "stiffrt/core/model/kinematics.hpp"
#include "test_models.hpp"

namespace stiffrt::test {
namespace {

using core::JointVector;
using core::RobotModel;
using core::Workspace;

void expect_no_allocation(const RobotModel& model) {
  std::mt19937 rng(17);
  Workspace ws(model);
  const JointVector q = random_q(model, rng);
  const JointVector qd = random_joint_vector(model.dof(), 1.0, rng);
  const JointVector qdd = random_joint_vector(model.dof(), 1.0, rng);
  const core::TaskVector f = core::TaskVector::Constant(model.task_dim(), 2.0);

  {
    AllocationCounter counter;
    core::forward_kinematics(model, q, ws);
    EXPECT_EQ(counter.count(), 0u) << model.name << ": forward_kinematics";
  }
  {
    AllocationCounter counter;
    core::task_jacobian(model, ws);
    EXPECT_EQ(counter.count(), 0u) << model.name << ": task_jacobian";
  }
  {
    AllocationCounter counter;
    core::jacobian_transpose_force_derivative(model, f, ws);
    EXPECT_EQ(counter.count(), 0u) << model.name << ": jacobian_transpose_force_derivative";
  }
  {
    AllocationCounter counter;
    core::mass_matrix(model, q, ws);
    EXPECT_EQ(counter.count(), 0u) << model.name << ": mass_matrix";
  }
  {
    AllocationCounter counter;
    core::gravity_torque(model, q, ws);
    EXPECT_EQ(counter.count(), 0u) << model.name << ": gravity_torque";
  }
  {
    AllocationCounter counter;
    core::coriolis_torque(model, q, qd, ws);
    EXPECT_EQ(counter.count(), 0u) << model.name << ": coriolis_torque";
  }
  {
    AllocationCounter counter;
    core::inverse_dynamics(model, q, qd, qdd, ws);
    EXPECT_EQ(counter.count(), 0u) << model.name << ": inverse_dynamics";
  }
  {
    AllocationCounter counter;
    core::mass_matrix_and_gravity(model, ws);
    EXPECT_EQ(counter.count(), 0u) << model.name << ": mass_matrix_and_gravity";
  }
  {
    AllocationCounter counter;
    core::update_all(model, q, f, ws);
    EXPECT_EQ(counter.count(), 0u) << model.name << ": update_all";
  }
}

// The counter itself sees an Eigen heap allocation (so zero below means zero).
TEST(ModelAllocation, CounterSeesEigenHeapAllocation) {
  AllocationCounter counter;
  Eigen::MatrixXd big = Eigen::MatrixXd::Ones(20, 20);
  EXPECT_GT(counter.count(), 0u);
  EXPECT_EQ(big.sum(), 400.0);
}

TEST(ModelAllocation, PerTickFunctionsDoNotAllocateOnPaperArms) {
  expect_no_allocation(make_paper_2link());
  expect_no_allocation(make_paper_4link());
}

TEST(ModelAllocation, PerTickFunctionsDoNotAllocateOnLwr4) { expect_no_allocation(make_lwr4_like()); }

TEST(ModelAllocation, PerTickFunctionsDoNotAllocateOnRandomChainsWithPrismaticJoints) {
  expect_no_allocation(make_random_chain(core::kMaxDof, 99, core::TaskSpace::kPose6D));
  expect_no_allocation(make_random_chain(5, 98, core::TaskSpace::kPosition3D));
  expect_no_allocation(make_random_chain(3, 97, core::TaskSpace::kPlanarXY));
}

}  // namespace
}  // namespace stiffrt::test
