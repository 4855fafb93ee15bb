// SFP extent and the predicted SFR margin (per-tick pieces).
#include <gtest/gtest.h>

#include <cmath>

#include "alloc_counter.hpp"
#include "feasibility_planar_arm.hpp"
#include "stiffrt/core/sfe.hpp"
#include "stiffrt/core/sfp.hpp"

using namespace stiffrt::core;
using stiffrt::test::deg;
using stiffrt::test::PlanarArm;

namespace {
JointVector qA() {
  JointVector q(2);
  q << deg(10), deg(110);
  return q;
}
}  // namespace

// At the SFP extent the limiting joint's scaled stiffness torque is exactly 1
// and every other joint's is ≤ 1 (closed form checked by brute force).
TEST(Sfp, ExtentPutsTheLimitingJointOnItsLimit) {
  const PlanarArm arm{{0.14, 0.12}};
  const TaskJacobian J = arm.jacobian(qA());
  const JointVector lim = stiffrt::test::paper_limits();
  const JointVector w = torque_scaling(lim);
  const TaskMatrix Kc = stiffrt::test::paper_kc();
  for (int k = 0; k < 36; ++k) {
    TaskVector d(2);
    d << std::cos(deg(10 * k)), std::sin(deg(10 * k));
    double e = 0.0;
    int j = -1;
    ASSERT_EQ(sfp_extent(J, Kc, w, d, e, j), FeasibilityStatus::kOk);
    const JointVector tau = J.transpose() * Kc * (e * d);
    EXPECT_NEAR(std::abs(tau[j]), lim[j], 1e-12);
    for (int i = 0; i < 2; ++i) EXPECT_LE(std::abs(tau[i]), lim[i] * (1 + 1e-12));
    // The SFE is inscribed: σ ≤ SFP extent in every direction.
    TaskMatrix A;
    sfe_matrix(J, Kc, w, A);
    double s = 0.0;
    sfe_sigma(A, d, s);
    EXPECT_LE(s, e * (1 + 1e-12));
  }
}

// With τ_now = Jᵀ Kc δx and no load term the margin is SFP extent − ‖δx‖;
// with the load term it is the first-order solution of τ + s·rate = ±τlim.
TEST(Sfp, PredictedMarginIsExtentMinusDisplacement) {
  const PlanarArm arm{{0.14, 0.12}};
  const TaskJacobian J = arm.jacobian(qA());
  const JointVector lim = stiffrt::test::paper_limits();
  const TaskMatrix Kc = stiffrt::test::paper_kc();
  TaskVector d(2);
  d << 0.3, -0.8;
  d.normalize();
  double e = 0.0;
  int j = -1;
  ASSERT_EQ(sfp_extent(J, Kc, torque_scaling(lim), d, e, j), FeasibilityStatus::kOk);
  const double pushed = 0.4 * e;
  const JointVector tau = J.transpose() * Kc * (pushed * d);
  SfrMargin mg;
  ASSERT_EQ(predicted_sfr_margin(J, Kc, lim, tau, d, nullptr, nullptr, mg), FeasibilityStatus::kOk);
  EXPECT_NEAR(mg.margin_m, e - pushed, 1e-12);
  EXPECT_EQ(mg.joint, j);

  // Load term: rate = Jᵀ Kc d + D J⁻¹ d.
  const TaskVector f = Kc * (pushed * d);
  const JointMatrix D = arm.dJtu_dq(qA(), f);
  const JointTaskMatrix Jinv = Eigen::MatrixXd(J).inverse();
  ASSERT_EQ(predicted_sfr_margin(J, Kc, lim, tau, d, &D, &Jinv, mg), FeasibilityStatus::kOk);
  const JointVector rate = J.transpose() * Kc * d + D * (Jinv * d);
  const JointVector at = tau + mg.margin_m * rate;
  EXPECT_NEAR(std::abs(at[mg.joint]), lim[mg.joint], 1e-9);
  for (int i = 0; i < 2; ++i) EXPECT_LE(std::abs(at[i]), lim[i] * (1 + 1e-9));

  // Already past a limit: margin 0 on that joint.
  JointVector over = tau;
  over[1] = -2.5;
  ASSERT_EQ(predicted_sfr_margin(J, Kc, lim, over, d, nullptr, nullptr, mg), FeasibilityStatus::kOk);
  EXPECT_EQ(mg.margin_m, 0.0);
  EXPECT_EQ(mg.joint, 1);
}

// Zero direction, NaN and a direction no joint resists give defined results.
TEST(Sfp, BadInputsAreReported) {
  const PlanarArm arm{{0.14, 0.12}};
  const JointVector lim = stiffrt::test::paper_limits();
  const TaskMatrix Kc = TaskMatrix::Identity(2, 2) * 1000.0;
  double e = 1.0;
  int j = 5;
  EXPECT_EQ(sfp_extent(arm.jacobian(qA()), Kc, torque_scaling(lim), TaskVector::Zero(2), e, j),
            FeasibilityStatus::kZeroDirection);
  EXPECT_EQ(e, 0.0);
  EXPECT_EQ(j, -1);
  JointVector q(2);
  q << deg(30), 0.0;  // stretched: pushing along the arm loads no joint
  TaskVector radial(2);
  radial << std::cos(deg(30)), std::sin(deg(30));
  EXPECT_EQ(sfp_extent(arm.jacobian(q), Kc, torque_scaling(lim), radial, e, j), FeasibilityStatus::kUnbounded);
  EXPECT_TRUE(std::isinf(e));
  SfrMargin mg;
  EXPECT_EQ(predicted_sfr_margin(arm.jacobian(q), Kc, lim, JointVector::Zero(2), radial, nullptr, nullptr, mg),
            FeasibilityStatus::kUnbounded);
  EXPECT_TRUE(std::isinf(mg.margin_m));
  JointVector nan_tau(2);
  nan_tau << NAN, 0.0;
  EXPECT_EQ(predicted_sfr_margin(arm.jacobian(qA()), Kc, lim, nan_tau, radial, nullptr, nullptr, mg),
            FeasibilityStatus::kNonFinite);
  EXPECT_EQ(predicted_sfr_margin(arm.jacobian(qA()), Kc, lim, JointVector::Zero(3), radial, nullptr, nullptr, mg),
            FeasibilityStatus::kSizeMismatch);
}

// sfp_extent and predicted_sfr_margin make no heap allocation (7-DOF, 6-D).
TEST(Sfp, PerTickFunctionsDoNotAllocate) {
  std::srand(11u);
  const TaskJacobian J = TaskJacobian::Random(6, 7);
  const TaskMatrix Kc = TaskMatrix::Identity(6, 6) * 3000.0;
  const JointVector lim = JointVector::Constant(7, 100.0);
  const JointVector w = torque_scaling(lim);
  const JointMatrix D = JointMatrix::Random(7, 7);
  const JointTaskMatrix P = JointTaskMatrix::Random(7, 6);
  const JointVector tau = JointVector::Zero(7);
  const TaskVector d = TaskVector::Ones(6);
  double e = 0.0;
  int j = 0;
  SfrMargin mg;
  stiffrt::test::AllocationCounter counter;
  EXPECT_EQ(sfp_extent(J, Kc, w, d, e, j), FeasibilityStatus::kOk);
  EXPECT_EQ(predicted_sfr_margin(J, Kc, lim, tau, d, &D, &P, mg), FeasibilityStatus::kOk);
  EXPECT_EQ(counter.count(), 0u);
}
