// Model-level nullspace pieces: ∂V/∂q against finite differences on the
// library's kinematics (planar and 6-D), no allocation, and the quasi-static
// optimiser (raises σ, holds the end effector).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "alloc_counter.hpp"
#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/control/nullspace.hpp"
#include "stiffrt/core/control/nullspace_optimizer.hpp"
#include "stiffrt/core/feasibility/sfe.hpp"
#include "stiffrt/core/feasibility/sfr.hpp"
#include "stiffrt/core/model/workspace.hpp"
#include "feasibility_planar_arm.hpp"
#include "test_models.hpp"

using namespace stiffrt::core;

namespace {

double cost_at(const RobotModel& model, const JointVector& q, const TaskMatrix& Kc, const SigmaCost& cost) {
  Workspace ws(model);
  forward_kinematics(model, q, ws);
  task_jacobian(model, ws);
  TaskMatrix A;
  sfe_matrix(ws.J, Kc, torque_scaling(model.torque_limits()), A);
  double V = 0.0;
  for (int i = 0; i < cost.count; ++i) {
    double s = 0.0;
    sfe_sigma(A, cost.directions[i], s);
    V += cost.weights[i] * s * s;
  }
  return V;
}

TaskMatrix lwr_kc() {
  TaskMatrix K = TaskMatrix::Zero(6, 6);
  K.diagonal() << 3000, 3000, 3000, 300, 300, 300;
  return K;
}

}  // namespace

// ∂V/∂q (analytic, through ∂(Jᵀu)/∂q) equals central differences of V.
TEST(NullspaceCost, GradientMatchesFiniteDifferences) {
  struct Case {
    RobotModel model;
    TaskMatrix Kc;
    JointVector q;
  };
  std::vector<Case> cases;
  {
    JointVector q(4);
    q << 0.3, 0.6, 0.5, 0.7;
    cases.push_back({stiffrt::test::make_paper_4link(), stiffrt::test::paper_kc(), q});
  }
  {
    JointVector q(7);
    q << 0.2, 0.6, -0.3, -1.2, 0.4, 0.8, 0.1;
    cases.push_back({stiffrt::test::make_lwr4_like(), lwr_kc(), q});
  }
  for (const Case& c : cases) {
    const int m = c.model.task_dim();
    SigmaCost cost;
    cost.count = 2;
    cost.directions[0] = TaskVector::Zero(m);
    cost.directions[0][0] = 1.0;
    cost.directions[1] = TaskVector::Ones(m);
    cost.weights = {1.0, 0.5};
    Workspace ws(c.model);
    double V = 0.0;
    JointVector g;
    ASSERT_EQ(sigma_cost_gradient(c.model, c.q, c.Kc, torque_scaling(c.model.torque_limits()), cost, ws, V, g),
              FeasibilityStatus::kOk);
    EXPECT_NEAR(V, cost_at(c.model, c.q, c.Kc, cost), 1e-12 * V);
    const double h = 1e-6;
    for (int j = 0; j < c.model.dof(); ++j) {
      JointVector qp = c.q, qm = c.q;
      qp[j] += h;
      qm[j] -= h;
      const double fd = (cost_at(c.model, qp, c.Kc, cost) - cost_at(c.model, qm, c.Kc, cost)) / (2 * h);
      EXPECT_NEAR(g[j], fd, 1e-5 * (std::abs(fd) + V)) << c.model.name << " joint " << j + 1;
    }
  }
}

// sigma_cost_gradient is per-tick capable: no heap allocation (7-DOF, 6-D).
TEST(NullspaceCost, GradientDoesNotAllocate) {
  const RobotModel model = stiffrt::test::make_lwr4_like();
  JointVector q(7);
  q << 0.2, 0.6, -0.3, -1.2, 0.4, 0.8, 0.1;
  const TaskMatrix Kc = lwr_kc();
  const JointVector w = torque_scaling(model.torque_limits());
  SigmaCost cost;
  cost.count = 1;
  cost.directions[0] = TaskVector::Zero(6);
  cost.directions[0][1] = 1.0;
  cost.weights[0] = 1.0;
  Workspace ws(model);
  JointVector g(7);
  double V = 0.0;
  stiffrt::test::AllocationCounter counter;
  EXPECT_EQ(sigma_cost_gradient(model, q, Kc, w, cost, ws, V, g), FeasibilityStatus::kOk);
  EXPECT_EQ(counter.count(), 0u);
}

// The optimiser raises σ along the disturbance direction and keeps the end
// effector within 1e-6 m (4-link paper arm, disturbance along x, both metrics;
// LWR-like 6-D task, disturbance along y). The SFR along x grows as well.
TEST(NullspaceOptimizer, RaisesSigmaAndHoldsTheEndEffector) {
  const RobotModel model = stiffrt::test::make_paper_4link();
  JointVector q0(4);
  q0 << 0.3, 0.6, 0.5, 0.7;
  const TaskMatrix Kc = stiffrt::test::paper_kc();
  SigmaCost cost;
  cost.count = 1;
  cost.directions[0] = TaskVector::Zero(2);
  cost.directions[0][0] = 1.0;
  cost.weights[0] = 1.0;
  for (auto metric : {RedundancyResolution::kMoorePenrose, RedundancyResolution::kDynamicallyConsistent}) {
    NullspaceOptimizerOptions o;
    o.metric = metric;
    const NullspaceOptimizerResult r = optimize_nullspace(model, q0, Kc, cost, o);
    EXPECT_GT(r.sigma_final_m, 1.05 * r.sigma_initial_m) << to_string(metric);
    EXPECT_GT(r.V_final_m2, r.V_initial_m2);
    EXPECT_LT(r.ee_drift_m, 1e-6);
    EXPECT_NEAR(r.sigma_final_m * r.sigma_final_m, r.V_final_m2, 1e-12 * r.V_final_m2);
    SfrOptions so;
    so.step_m = 1e-4;
    so.mode = SfrMarchMode::kFixedStep;
    const double before = sfr_march(model, q0, Kc, cost.directions[0], so).extent_m;
    const double after = sfr_march(model, r.q_final, Kc, cost.directions[0], so).extent_m;
    EXPECT_GT(after, before) << to_string(metric);
  }
  const RobotModel lwr = stiffrt::test::make_lwr4_like();
  JointVector q7(7);
  q7 << 0.2, 0.6, -0.3, -1.2, 0.4, 0.8, 0.1;
  SigmaCost cy;
  cy.count = 1;
  cy.directions[0] = TaskVector::Zero(6);
  cy.directions[0][1] = 1.0;
  cy.weights[0] = 1.0;
  const NullspaceOptimizerResult r7 = optimize_nullspace(lwr, q7, lwr_kc(), cy);
  EXPECT_GT(r7.sigma_final_m, r7.sigma_initial_m);
  EXPECT_LT(r7.ee_drift_m, 1e-6);
}

// Bad input: clear exceptions.
TEST(NullspaceOptimizer, BadInputThrows) {
  const RobotModel two = stiffrt::test::make_paper_2link();
  JointVector q(2);
  q << 0.2, 1.9;
  SigmaCost cost;
  cost.count = 1;
  cost.directions[0] = TaskVector::Ones(2);
  cost.weights[0] = 1.0;
  EXPECT_THROW(optimize_nullspace(two, q, TaskMatrix::Identity(2, 2), cost), std::invalid_argument);  // no redundancy
  const RobotModel four = stiffrt::test::make_paper_4link();
  JointVector q4(4);
  q4 << 0.3, 0.6, 0.5, 0.7;
  SigmaCost zero = cost;
  zero.directions[0] = TaskVector::Zero(2);
  EXPECT_THROW(optimize_nullspace(four, q4, TaskMatrix::Identity(2, 2), zero), std::invalid_argument);
  EXPECT_THROW(optimize_nullspace(four, q4, -TaskMatrix::Identity(2, 2), cost), std::invalid_argument);
}
