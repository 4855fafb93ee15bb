// SFP extent and the predicted SFR margin (per-tick pieces).
#include <gtest/gtest.h>

#include <cmath>

#include "alloc_counter.hpp"
#include "feasibility_planar_arm.hpp"
#include "stiffrt/core/feasibility/sfe.hpp"
#include "stiffrt/core/feasibility/sfp.hpp"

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

// predicted_sfr_margin_for_motion (the SFR march's form, joint motion given
// as a vector): with the load term, the margin solves τ + s·rate = ±τlim for
// rate = Jᵀ Kc d + D dq computed here independently, on a 7-DOF 6-D case
// where the direction is not unit (normalised inside, dq given per unit
// displacement); without it, it equals predicted_sfr_margin; bad sizes and
// NaN in the motion are reported; no allocation.
TEST(Sfp, MarginForAGivenMotionSolvesTheLinearisedLimit) {
  std::srand(23u);
  const TaskJacobian J = TaskJacobian::Random(6, 7);
  TaskMatrix Kc = TaskMatrix::Random(6, 6);
  Kc = Kc * Kc.transpose() * 1000.0 + 500.0 * TaskMatrix::Identity(6, 6);
  const JointVector lim = (JointVector::Random(7).array() + 2.0).matrix() * 50.0;
  const JointMatrix D = JointMatrix::Random(7, 7) * 200.0;
  const JointTaskMatrix P = JointTaskMatrix::Random(7, 6);
  const JointVector tau = JointVector::Random(7) * 10.0;
  const TaskVector dir = TaskVector::Random(6) * 3.0;
  const TaskVector d = dir.normalized();
  const JointVector dq = P * d;
  SfrMargin mg, ref;
  {
    stiffrt::test::AllocationCounter counter;
    ASSERT_EQ(predicted_sfr_margin_for_motion(J, Kc, lim, tau, dir, &D, &dq, mg), FeasibilityStatus::kOk);
    EXPECT_EQ(counter.count(), 0u);
  }
  const Eigen::VectorXd rate = Eigen::MatrixXd(J).transpose() * (Eigen::MatrixXd(Kc) * Eigen::VectorXd(d)) +
                               Eigen::MatrixXd(D) * Eigen::VectorXd(dq);
  const Eigen::VectorXd at = Eigen::VectorXd(tau) + mg.margin_m * rate;
  ASSERT_GE(mg.joint, 0);
  EXPECT_NEAR(std::abs(at[mg.joint]), lim[mg.joint], 1e-9 * lim[mg.joint]);
  for (int i = 0; i < 7; ++i) EXPECT_LE(std::abs(at[i]), lim[i] * (1 + 1e-9)) << "joint " << i;
  ASSERT_EQ(predicted_sfr_margin(J, Kc, lim, tau, dir, &D, &P, ref), FeasibilityStatus::kOk);
  EXPECT_NEAR(mg.margin_m, ref.margin_m, 1e-12 * ref.margin_m);
  EXPECT_EQ(mg.joint, ref.joint);

  ASSERT_EQ(predicted_sfr_margin_for_motion(J, Kc, lim, tau, dir, nullptr, nullptr, mg), FeasibilityStatus::kOk);
  ASSERT_EQ(predicted_sfr_margin(J, Kc, lim, tau, dir, nullptr, nullptr, ref), FeasibilityStatus::kOk);
  EXPECT_EQ(mg.margin_m, ref.margin_m);
  EXPECT_EQ(mg.joint, ref.joint);

  const JointVector short_dq = JointVector::Zero(6);
  EXPECT_EQ(predicted_sfr_margin_for_motion(J, Kc, lim, tau, dir, &D, &short_dq, mg),
            FeasibilityStatus::kSizeMismatch);
  JointVector nan_dq = dq;
  nan_dq[3] = NAN;
  EXPECT_EQ(predicted_sfr_margin_for_motion(J, Kc, lim, tau, dir, &D, &nan_dq, mg), FeasibilityStatus::kNonFinite);
  EXPECT_EQ(predicted_sfr_margin_for_motion(J, Kc, lim, tau, TaskVector::Zero(6), &D, &dq, mg),
            FeasibilityStatus::kZeroDirection);
}

// The input guards call an entry non-finite only for ±inf or NaN, wherever
// it sits: huge finite entries (whose sum would overflow) pass; each kind of
// non-finite value in any position of J or ∂(Jᵀ f)/∂q is caught.
TEST(Sfp, NonFiniteMeansInfOrNaNOnly) {
  std::srand(29u);
  const TaskJacobian J = TaskJacobian::Random(6, 7);
  const TaskMatrix Kc = TaskMatrix::Identity(6, 6) * 3000.0;
  const JointVector lim = JointVector::Constant(7, 100.0);
  const JointMatrix D = JointMatrix::Random(7, 7);
  const JointVector dq = JointVector::Random(7);
  const JointVector tau = JointVector::Zero(7);
  const TaskVector d = TaskVector::Ones(6);
  SfrMargin mg;
  TaskJacobian huge = J;
  huge.setConstant(1e308);
  EXPECT_NE(predicted_sfr_margin_for_motion(huge, Kc, lim, tau, d, &D, &dq, mg), FeasibilityStatus::kNonFinite);
  for (const double bad : {INFINITY, -INFINITY, NAN}) {
    for (int k = 0; k < 42; ++k) {
      TaskJacobian Jb = J;
      Jb(k % 6, k / 6) = bad;
      EXPECT_EQ(predicted_sfr_margin_for_motion(Jb, Kc, lim, tau, d, &D, &dq, mg), FeasibilityStatus::kNonFinite)
          << "J entry " << k << " = " << bad;
    }
    for (int k = 0; k < 49; ++k) {
      JointMatrix Db = D;
      Db(k % 7, k / 7) = bad;
      EXPECT_EQ(predicted_sfr_margin_for_motion(J, Kc, lim, tau, d, &Db, &dq, mg), FeasibilityStatus::kNonFinite)
          << "D entry " << k << " = " << bad;
    }
  }
}
