// Nullspace pieces of eq. (9)–(11): gradient of σ² vs finite differences, the
// dynamically consistent projector, bad inputs, no allocation.
#include <gtest/gtest.h>

#include <cmath>

#include "alloc_counter.hpp"
#include "feasibility_planar_arm.hpp"
#include "stiffrt/core/control/nullspace.hpp"
#include "stiffrt/core/feasibility/sfe.hpp"

using namespace stiffrt::core;
using stiffrt::test::PlanarArm;

namespace {

JointMatrix random_spd(int n, unsigned seed) {
  std::srand(seed);
  JointMatrix R = JointMatrix::Random(n, n);
  return R * R.transpose() + 0.5 * JointMatrix::Identity(n, n);
}

double sigma_sq_at(const PlanarArm& arm, const JointVector& q, const TaskMatrix& Kc, const JointVector& w,
                   const TaskVector& d) {
  TaskMatrix A;
  sfe_matrix(arm.jacobian(q), Kc, w, A);
  double s = 0.0;
  sfe_sigma(A, d, s);
  return s * s;
}

}  // namespace

// ∂σ²/∂q from the analytic formula equals central finite differences of σ²
// (closed-form 4-link planar arm, several directions).
TEST(Nullspace, SigmaSquaredGradientMatchesFiniteDifferences) {
  const PlanarArm arm{{0.2, 0.2, 0.2, 0.2}};
  JointVector q(4);
  q << 0.4, 0.7, -0.5, 1.1;
  JointVector lim(4);
  lim << 5, 4, 3, 2;
  const JointVector w = torque_scaling(lim);
  const TaskMatrix Kc = stiffrt::test::paper_kc();
  for (int k = 0; k < 6; ++k) {
    TaskVector d(2);
    d << std::cos(1.1 * k), std::sin(1.1 * k);
    d *= 2.5;  // not unit on purpose
    TaskVector u;
    ASSERT_EQ(sigma_gradient_force(Kc, d, u), FeasibilityStatus::kOk);
    double s2 = 0.0;
    JointVector g;
    ASSERT_EQ(sigma_squared_gradient(arm.jacobian(q), Kc, w, d, arm.dJtu_dq(q, u), s2, g), FeasibilityStatus::kOk);
    EXPECT_NEAR(s2, sigma_sq_at(arm, q, Kc, w, d), 1e-15);
    const double h = 1e-6;
    for (int j = 0; j < 4; ++j) {
      JointVector qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      const double fd = (sigma_sq_at(arm, qp, Kc, w, d) - sigma_sq_at(arm, qm, Kc, w, d)) / (2 * h);
      EXPECT_NEAR(g[j], fd, 1e-6 * (std::abs(fd) + 1e-6)) << "direction " << k << " joint " << j + 1;
    }
  }
}

// The projector of eq. (10) passes no torque that accelerates the end
// effector: J M⁻¹ N = 0 (N = I − Jᵀ J̃ᵀ applied to the gradient), and it is
// idempotent; J̃ is a generalised inverse: J J̃ = I.
TEST(Nullspace, ProjectedTorqueDoesNotAccelerateTheEndEffector) {
  for (int n : {3, 4, 7}) {
    for (int m : {2, 3, 6}) {
      if (m >= n) continue;
      std::srand(100u + n * 7 + m);
      const TaskJacobian J = TaskJacobian::Random(m, n);
      const JointMatrix M = random_spd(n, 7u * n + m);
      NullspaceWorkspace ws(n, m);
      JointMatrix N;
      ASSERT_EQ(nullspace_projector(J, M, ws, N), FeasibilityStatus::kOk);
      const Eigen::MatrixXd Minv = Eigen::MatrixXd(M).inverse();
      const Eigen::MatrixXd JMN = Eigen::MatrixXd(J) * Minv * Eigen::MatrixXd(N);
      EXPECT_LT(JMN.cwiseAbs().maxCoeff(), 1e-10) << "n=" << n << " m=" << m;
      EXPECT_LT((Eigen::MatrixXd(N * N) - Eigen::MatrixXd(N)).cwiseAbs().maxCoeff(), 1e-10);
      EXPECT_LT((Eigen::MatrixXd(J * ws.J_tilde) - Eigen::MatrixXd::Identity(m, m)).cwiseAbs().maxCoeff(), 1e-10);
      // Independent formula for J̃ (eq. 11) with explicit inverses.
      const Eigen::MatrixXd Jd = J;
      const Eigen::MatrixXd Jt_ref = Minv * Jd.transpose() * (Jd * Minv * Jd.transpose()).inverse();
      EXPECT_LT((Eigen::MatrixXd(ws.J_tilde) - Jt_ref).cwiseAbs().maxCoeff(), 1e-9);
    }
  }
}

// Singular J or a non-SPD M: a status and N = 0 (no nullspace torque).
TEST(Nullspace, BadInputsGiveZeroProjector) {
  const PlanarArm arm{{0.2, 0.2, 0.2}};
  JointVector q = JointVector::Zero(3);  // fully stretched: rank 1
  const TaskJacobian J = arm.jacobian(q);
  NullspaceWorkspace ws(3, 2);
  JointMatrix N;
  EXPECT_EQ(nullspace_projector(J, JointMatrix::Identity(3, 3), ws, N), FeasibilityStatus::kSingular);
  EXPECT_TRUE(N.isZero());
  JointMatrix M = -JointMatrix::Identity(3, 3);
  q << 0.3, 0.4, 0.5;
  EXPECT_EQ(nullspace_projector(arm.jacobian(q), M, ws, N), FeasibilityStatus::kNotPositiveDefinite);
  EXPECT_TRUE(N.isZero());
  EXPECT_EQ(nullspace_projector(arm.jacobian(q), JointMatrix::Identity(4, 4), ws, N),
            FeasibilityStatus::kSizeMismatch);
  double s2 = 1.0;
  JointVector g;
  const JointVector w = JointVector::Ones(3);
  EXPECT_EQ(sigma_squared_gradient(arm.jacobian(q), stiffrt::test::paper_kc(), w, TaskVector::Zero(2),
                                   JointMatrix::Zero(3, 3), s2, g),
            FeasibilityStatus::kZeroDirection);
  EXPECT_EQ(s2, 0.0);
  EXPECT_TRUE(g.isZero());
}

// The projector and the gradient make no heap allocation (7-DOF, 6-D task).
TEST(Nullspace, PerTickFunctionsDoNotAllocate) {
  std::srand(5u);
  const TaskJacobian J = TaskJacobian::Random(6, 7);
  const JointMatrix M = random_spd(7, 9u);
  const TaskMatrix Kc = TaskMatrix::Identity(6, 6) * 3000.0;
  const JointVector w = JointVector::Constant(7, 0.01);
  const JointMatrix D = JointMatrix::Random(7, 7);
  NullspaceWorkspace ws(7, 6);
  JointMatrix N(7, 7);
  JointVector g(7);
  TaskVector d = TaskVector::Ones(6), u(6);
  double s2 = 0.0;
  stiffrt::test::AllocationCounter counter;
  EXPECT_EQ(nullspace_projector(J, M, ws, N), FeasibilityStatus::kOk);
  EXPECT_EQ(sigma_gradient_force(Kc, d, u), FeasibilityStatus::kOk);
  EXPECT_EQ(sigma_squared_gradient(J, Kc, w, d, D, s2, g), FeasibilityStatus::kOk);
  EXPECT_EQ(counter.count(), 0u);
}
