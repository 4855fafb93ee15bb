// SFE of eq. (4)–(5), (8): axes, semi-axes, σ, bad inputs, no allocation.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>

#include "alloc_counter.hpp"
#include "feasibility_planar_arm.hpp"
#include "stiffrt/core/feasibility/sfe.hpp"

using namespace stiffrt::core;
using stiffrt::test::deg;
using stiffrt::test::PlanarArm;
using stiffrt::test::q2;

namespace {

TaskJacobian random_jacobian(int m, int n, unsigned seed) {
  std::srand(seed);
  return TaskJacobian::Random(m, n);
}

}  // namespace

// The semi-axes equal the reciprocals of the singular values of Kc J Wτ
// (independent SVD), and the axes its left singular vectors (up to sign).
TEST(Sfe, SemiAxesMatchAnIndependentSvd) {
  for (int n : {2, 4, 7}) {
    for (int m : {2, 3}) {
      if (m > n) continue;
      const TaskJacobian J = random_jacobian(m, n, 10u * n + m);
      TaskMatrix Kc = TaskMatrix::Random(m, m);
      Kc = Kc * Kc.transpose() + 2.0 * TaskMatrix::Identity(m, m);
      JointVector lim = (JointVector::Random(n).array() + 2.0).matrix();
      const JointVector w = torque_scaling(lim);
      SfeWorkspace ws(n, m);
      SfeAxes ax;
      ASSERT_EQ(sfe_axes(J, Kc, w, ws, ax), FeasibilityStatus::kOk);
      const Eigen::MatrixXd B = Eigen::MatrixXd(Kc) * Eigen::MatrixXd(J) * Eigen::VectorXd(w).asDiagonal();
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(B, Eigen::ComputeFullU);
      for (int i = 0; i < m; ++i) {  // singular values descending → semi-axis i is 1/σ_{m-1-i}
        const double expected = 1.0 / svd.singularValues()[m - 1 - i];
        EXPECT_NEAR(ax.semi_axes_m[i] / expected, 1.0, 1e-10) << "n=" << n << " m=" << m << " i=" << i;
        const double c = std::abs(ax.axes.col(i).dot(svd.matrixU().col(m - 1 - i)));
        EXPECT_NEAR(c, 1.0, 1e-8);
      }
    }
  }
}

// σ of eq. (8) along each principal axis equals that semi-axis, and the
// boundary point σ d satisfies eq. (7) with equality.
TEST(Sfe, SigmaAlongTheAxesIsTheSemiAxis) {
  const PlanarArm arm{{0.14, 0.12}};
  const TaskJacobian J = arm.jacobian(q2(10, 110));
  const JointVector w = torque_scaling(stiffrt::test::paper_limits());
  SfeWorkspace ws(2, 2);
  SfeAxes ax;
  ASSERT_EQ(sfe_axes(J, stiffrt::test::paper_kc(), w, ws, ax), FeasibilityStatus::kOk);
  EXPECT_GE(ax.semi_axes_m[0], ax.semi_axes_m[1]);
  for (int i = 0; i < 2; ++i) {
    double s = 0.0;
    ASSERT_EQ(sfe_sigma(ws.A, TaskVector(3.0 * ax.axes.col(i)), s), FeasibilityStatus::kOk);
    EXPECT_NEAR(s, ax.semi_axes_m[i], 1e-12);
  }
  for (int k = 0; k < 12; ++k) {
    TaskVector d(2);
    d << std::cos(0.5 * k), std::sin(0.5 * k);
    double s = 0.0;
    ASSERT_EQ(sfe_sigma(ws.A, d, s), FeasibilityStatus::kOk);
    const TaskVector dx = s * d;
    // eq. (7): |Wτ Jᵀ Kc δx|₂ = 1 on the boundary.
    const JointVector tau_hat = (J.transpose() * stiffrt::test::paper_kc() * dx).cwiseProduct(w);
    EXPECT_NEAR(tau_hat.norm(), 1.0, 1e-12);
  }
}

// sfe_matrix gives the same A as the workspace form.
TEST(Sfe, MatrixEqualsEquationFive) {
  const PlanarArm arm{{0.2, 0.2, 0.2, 0.2}};
  JointVector q(4);
  q << 0.3, 0.5, -0.4, 0.9;
  const TaskJacobian J = arm.jacobian(q);
  JointVector lim(4);
  lim << 5, 4, 3, 2;
  const JointVector w = torque_scaling(lim);
  TaskMatrix A;
  ASSERT_EQ(sfe_matrix(J, stiffrt::test::paper_kc(), w, A), FeasibilityStatus::kOk);
  const Eigen::MatrixXd W2 = Eigen::VectorXd(w.cwiseProduct(w)).asDiagonal();
  const Eigen::MatrixXd K = stiffrt::test::paper_kc();
  const Eigen::MatrixXd ref = K * Eigen::MatrixXd(J) * W2 * Eigen::MatrixXd(J).transpose() * K;
  EXPECT_LT((Eigen::MatrixXd(A) - ref).norm(), 1e-9 * ref.norm());
}

// A singular J (stretched 2-link arm) gives an unbounded axis, not a crash,
// and σ along it is +inf with kUnbounded.
TEST(Sfe, SingularJacobianGivesAnUnboundedAxis) {
  const PlanarArm arm{{0.14, 0.12}};
  const TaskJacobian J = arm.jacobian(q2(30, 0));
  const JointVector w = torque_scaling(stiffrt::test::paper_limits());
  TaskMatrix K = TaskMatrix::Identity(2, 2) * 1000.0;
  SfeWorkspace ws(2, 2);
  SfeAxes ax;
  ASSERT_EQ(sfe_axes(J, K, w, ws, ax), FeasibilityStatus::kOk);
  EXPECT_TRUE(std::isinf(ax.semi_axes_m[0]));
  EXPECT_TRUE(std::isfinite(ax.semi_axes_m[1]));
  TaskVector radial(2);  // along the stretched arm: Jᵀ d = 0
  radial << std::cos(deg(30)), std::sin(deg(30));
  double s = 0.0;
  EXPECT_EQ(sfe_sigma(ws.A, radial, s), FeasibilityStatus::kUnbounded);
  EXPECT_TRUE(std::isinf(s));
}

// Bad inputs give a status and a defined output.
TEST(Sfe, BadInputsAreReported) {
  const PlanarArm arm{{0.14, 0.12}};
  const TaskJacobian J = arm.jacobian(q2(10, 110));
  const JointVector w = torque_scaling(stiffrt::test::paper_limits());
  TaskMatrix A;
  ASSERT_EQ(sfe_matrix(J, stiffrt::test::paper_kc(), w, A), FeasibilityStatus::kOk);
  double s = 1.0;
  EXPECT_EQ(sfe_sigma(A, TaskVector::Zero(2), s), FeasibilityStatus::kZeroDirection);
  EXPECT_EQ(s, 0.0);
  TaskVector nan_d(2);
  nan_d << NAN, 1.0;
  EXPECT_EQ(sfe_sigma(A, nan_d, s), FeasibilityStatus::kNonFinite);
  EXPECT_EQ(sfe_sigma(A, TaskVector::Ones(3), s), FeasibilityStatus::kSizeMismatch);
  JointVector bad_lim(2);
  bad_lim << 3.0, 0.0;
  EXPECT_EQ(sfe_matrix(J, stiffrt::test::paper_kc(), torque_scaling(bad_lim), A), FeasibilityStatus::kNonFinite);
  EXPECT_EQ(sfe_matrix(J, TaskMatrix::Identity(3, 3), w, A), FeasibilityStatus::kSizeMismatch);
  EXPECT_EQ(A.size(), 0);

  EXPECT_EQ(check_stiffness(stiffrt::test::paper_kc()), FeasibilityStatus::kOk);
  TaskMatrix indefinite(2, 2);
  indefinite << 1000.0, 2000.0, 2000.0, 1000.0;
  EXPECT_EQ(check_stiffness(indefinite), FeasibilityStatus::kNotPositiveDefinite);
  TaskMatrix asym(2, 2);
  asym << 1000.0, 200.0, 0.0, 2000.0;
  EXPECT_EQ(check_stiffness(asym), FeasibilityStatus::kNotPositiveDefinite);
  EXPECT_EQ(check_stiffness(TaskMatrix::Zero(2, 3)), FeasibilityStatus::kSizeMismatch);
  EXPECT_STREQ(to_string(FeasibilityStatus::kSingular), "singular configuration (Jacobian loses rank)");
}

// The per-tick SFE functions make no heap allocation (7-DOF, 6-D task).
TEST(Sfe, PerTickFunctionsDoNotAllocate) {
  const TaskJacobian J = random_jacobian(6, 7, 3u);
  const TaskMatrix Kc = TaskMatrix::Identity(6, 6) * 3000.0;
  JointVector lim = JointVector::Constant(7, 100.0);
  SfeWorkspace ws(7, 6);
  SfeAxes ax;
  ax.axes.resize(6, 6);
  ax.semi_axes_m.resize(6);
  ax.eigenvalues.resize(6);
  TaskMatrix A(6, 6);
  TaskVector d = TaskVector::Ones(6);
  double s = 0.0;
  stiffrt::test::AllocationCounter counter;
  const JointVector w = torque_scaling(lim);
  EXPECT_EQ(sfe_axes(J, Kc, w, ws, ax), FeasibilityStatus::kOk);
  EXPECT_EQ(sfe_matrix(J, Kc, w, A), FeasibilityStatus::kOk);
  EXPECT_EQ(sfe_sigma(A, d, s), FeasibilityStatus::kOk);
  EXPECT_EQ(check_stiffness(Kc), FeasibilityStatus::kOk);
  EXPECT_EQ(counter.count(), 0u);
}

// sfe_axes_tracking (the controller's per-tick form, Jacobi sweeps warm-
// started from the last call): along a slowly changing J, and after a jump
// to an unrelated J, it gives the eigenvalues and axes of an independent
// SVD of Kc J Wτ; each axis keeps its sign between calls (no flips while A
// changes little); repeated calls do not allocate.
TEST(Sfe, TrackingAxesMatchAnIndependentSvdAndKeepTheirSign) {
  for (int m : {2, 3, 6}) {
    const int n = 7;
    const TaskJacobian J0 = random_jacobian(m, n, 40u + m);
    const TaskJacobian dJ = random_jacobian(m, n, 50u + m);
    TaskMatrix Kc = TaskMatrix::Random(m, m);
    Kc = Kc * Kc.transpose() + 2.0 * TaskMatrix::Identity(m, m);
    const JointVector w = torque_scaling((JointVector::Random(n).array() + 2.0).matrix());
    SfeWorkspace ws(n, m);
    SfeAxes ax, prev;
    for (int k = 0; k < 60; ++k) {
      // A slow drift, then (k = 40) a jump to an unrelated Jacobian.
      const TaskJacobian J = k < 40 ? TaskJacobian(J0 + 1e-3 * k * dJ) : TaskJacobian(dJ + 1e-3 * k * J0);
      ASSERT_EQ(sfe_axes_tracking(J, Kc, w, ws, ax), FeasibilityStatus::kOk);
      const Eigen::MatrixXd B = Eigen::MatrixXd(Kc) * Eigen::MatrixXd(J) * Eigen::VectorXd(w).asDiagonal();
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(B, Eigen::ComputeFullU);
      for (int i = 0; i < m; ++i) {
        const double sv = svd.singularValues()[m - 1 - i];
        EXPECT_NEAR(ax.eigenvalues[i] / (sv * sv), 1.0, 1e-10) << "m=" << m << " k=" << k << " i=" << i;
        EXPECT_NEAR(ax.semi_axes_m[i] * sv, 1.0, 1e-10);
        EXPECT_NEAR(std::abs(ax.axes.col(i).dot(svd.matrixU().col(m - 1 - i))), 1.0, 1e-8);
        if (k > 0 && k != 40) {
          EXPECT_GT(ax.axes.col(i).dot(prev.axes.col(i)), 0.99) << "sign flip m=" << m << " k=" << k;
        }
      }
      EXPECT_LT((ax.axes.transpose() * ax.axes - TaskMatrix::Identity(m, m)).cwiseAbs().maxCoeff(), 1e-12);
      prev = ax;
    }
    stiffrt::test::AllocationCounter counter;
    for (int k = 0; k < 10; ++k) sfe_axes_tracking(TaskJacobian(J0 + 1e-4 * k * dJ), Kc, w, ws, ax);
    EXPECT_EQ(counter.count(), 0u);
    EXPECT_GE(ws.warm_calls, 10) << "the warm-started sweeps ran (no fallback to the full solver)";
  }
}

// The accuracy sfe_axes_tracking keeps (jacobi_eigen.cpp's stopping rule):
// eigenvalues to rounding and each axis within 1e-9 sqrt(m − 1) rad of the
// exact one, checked against Eigen's SelfAdjointEigenSolver on an
// independently formed A, along slow (1e-5 per call, the controller's
// benchmark push) and fast (1e-3 per call) drifts of J, with the warm start
// in use throughout.
TEST(Sfe, TrackingAxesKeepTheStatedAccuracy) {
  for (int m : {2, 3, 6}) {
    for (double rate : {1e-5, 1e-3}) {
      const int n = 7;
      const TaskJacobian J0 = random_jacobian(m, n, 70u + m);
      const TaskJacobian dJ = random_jacobian(m, n, 80u + m);
      TaskMatrix Kc = TaskMatrix::Random(m, m);
      Kc = Kc * Kc.transpose() + 2.0 * TaskMatrix::Identity(m, m);
      const JointVector w = torque_scaling((JointVector::Random(n).array() + 2.0).matrix());
      SfeWorkspace ws(n, m);
      SfeAxes ax;
      const double axis_bound = 1e-9 * std::sqrt(m - 1.0) + 1e-12;
      double worst_axis = 0.0;
      for (int k = 0; k < 200; ++k) {
        const TaskJacobian J = J0 + rate * k * dJ;
        ASSERT_EQ(sfe_axes_tracking(J, Kc, w, ws, ax), FeasibilityStatus::kOk);
        const Eigen::MatrixXd B = Eigen::MatrixXd(Kc) * Eigen::MatrixXd(J) * Eigen::VectorXd(w).asDiagonal();
        const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ref(B * B.transpose());
        const double lambda_max = ref.eigenvalues()[m - 1];
        for (int i = 0; i < m; ++i) {
          EXPECT_NEAR(ax.eigenvalues[i], ref.eigenvalues()[i], 1e-13 * lambda_max) << "m=" << m << " k=" << k;
          Eigen::VectorXd u = ref.eigenvectors().col(i);
          const Eigen::VectorXd a = Eigen::VectorXd(ax.axes.col(i));
          if (a.dot(u) < 0.0) u = -u;
          // The reference's own error is eps ‖A‖ / gap, far below the bound here.
          worst_axis = std::max(worst_axis, (a - u).norm());
        }
      }
      EXPECT_LE(worst_axis, axis_bound) << "m=" << m << " rate=" << rate;
      EXPECT_GE(ws.warm_calls, 190) << "the warm-started sweeps ran (no fallback to the full solver)";
    }
  }
}
