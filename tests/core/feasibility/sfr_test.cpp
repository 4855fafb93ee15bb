// SFR march of eq. (3): against the closed-form 2-link answer (inverse
// kinematics + Jᵀ(q) Kc δx, bisection), convergence order in the step, first-
// order agreement with the SFP for small extents, redundant resolutions,
// regions, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "feasibility_planar_arm.hpp"
#include "stiffrt/core/feasibility/force_polytope.hpp"
#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/feasibility/polygon_geometry.hpp"
#include "stiffrt/core/feasibility/sfe.hpp"
#include "stiffrt/core/feasibility/sfp.hpp"
#include "stiffrt/core/feasibility/sfr.hpp"
#include "stiffrt/core/model/workspace.hpp"
#include "test_models.hpp"

using namespace stiffrt::core;
using stiffrt::test::deg;
using stiffrt::test::PlanarArm;
using stiffrt::test::q2;

namespace {

struct ClosedForm {
  double extent = 0.0;
  int joint = -1;
  double reach_m = 1e9;  // where the ray leaves the annulus the arm can reach
};

// Closed form for the 2-link arm, independent of the library: the
// configuration at x0 + s d is the inverse kinematics on q0's elbow branch,
// the torque there is Jᵀ(q(s)) (f0 + Kc s d); bisect for the first s where
// a joint reaches its limit.
ClosedForm closed_form_extent(const PlanarArm& arm, const JointVector& q0, const TaskMatrix& Kc,
                              const JointVector& lim, const TaskVector& d, const TaskVector& f0) {
  const TaskVector x0 = arm.fk(q0);
  const double elbow = q0[1] >= 0 ? 1.0 : -1.0;
  auto load = [&](double s, int* joint) {
    // Past the reachable annulus the clamped IK stays stretched; the bisection
    // result is then unused (reach_m < extent).
    const JointVector q = arm.ik2(x0 + s * d, elbow);
    const JointVector tau = arm.jacobian(q).transpose() * (f0 + Kc * (s * d));
    Eigen::Index j = 0;
    const double r = tau.cwiseAbs().cwiseQuotient(lim).maxCoeff(&j);
    if (joint) *joint = static_cast<int>(j);
    return r;
  };
  double lo = 0.0, hi = 0.0;
  const double ds = 1e-5;
  while (load(hi, nullptr) < 1.0) {
    lo = hi;
    hi += ds;
  }
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (load(mid, nullptr) < 1.0 ? lo : hi) = mid;
  }
  ClosedForm c;
  c.extent = 0.5 * (lo + hi);
  load(hi, &c.joint);
  const double r_max = arm.L[0] + arm.L[1], r_min = std::abs(arm.L[0] - arm.L[1]);
  for (double s = 0.0; s < c.extent; s += 1e-6) {
    const double r = (x0 + s * d).norm();
    if (r >= r_max || r <= r_min) {
      c.reach_m = s;
      break;
    }
  }
  return c;
}

TaskVector unit2(double angle_deg) {
  TaskVector d(2);
  d << std::cos(deg(angle_deg)), std::sin(deg(angle_deg));
  return d;
}

}  // namespace

// The library model and the closed-form arm agree (so the comparison below is
// between two independent computations of the same arm).
TEST(Sfr, ModelMatchesTheClosedFormArm) {
  const RobotModel model = stiffrt::test::make_paper_2link();
  const PlanarArm arm{{0.14, 0.12}};
  Workspace ws(model);
  forward_kinematics(model, q2(10, 110), ws);
  EXPECT_LT((ws.x - arm.fk(q2(10, 110))).norm(), 1e-12);
}

// Incremental march = closed form within the step's error, for configuration
// A and B and several directions (zero and non-zero initial force), and the
// same saturating joint.
TEST(Sfr, TwoLinkMarchMatchesTheClosedForm) {
  const RobotModel model = stiffrt::test::make_paper_2link();
  const PlanarArm arm{{0.14, 0.12}};
  const TaskMatrix Kc = stiffrt::test::paper_kc();
  const JointVector lim = stiffrt::test::paper_limits();
  for (const JointVector& q0 : {q2(10, 110), q2(31, 59)}) {
    for (double a : {-90.0, 0.0, 45.0, 100.0, 200.0, 300.0}) {
      for (double f0y : {0.0, 3.0}) {
        TaskVector f0(2);
        f0 << 0.0, f0y;
        const TaskVector d = unit2(a);
        const ClosedForm ref = closed_form_extent(arm, q0, Kc, lim, d, f0);
        SfrOptions o;
        o.step_m = 2e-5;
        o.mode = SfrMarchMode::kFixedStep;
        o.f0 = f0;
        const SfrRay ray = sfr_march(model, q0, Kc, d, o);
        if (ref.reach_m < ref.extent) {  // the ray leaves the workspace before any joint saturates
          EXPECT_EQ(ray.status, FeasibilityStatus::kSingular) << "angle " << a;
          EXPECT_LE(ray.extent_m, ref.reach_m + 1e-4);
          EXPECT_GE(ray.extent_m, 0.9 * ref.reach_m);
          continue;
        }
        ASSERT_EQ(ray.status, FeasibilityStatus::kOk) << "angle " << a;
        EXPECT_NEAR(ray.extent_m, ref.extent, 0.01 * ref.extent + 2e-5) << "angle " << a << " f0y " << f0y;
        EXPECT_EQ(ray.saturating_joint, ref.joint) << "angle " << a;
        EXPECT_NEAR(std::abs(ray.tau_end_Nm[ray.saturating_joint]), lim[ray.saturating_joint], 1e-9);
        // The configuration at the extent sits on the ray.
        EXPECT_LT((arm.fk(ray.q_end) - (arm.fk(q0) + ray.extent_m * d)).norm(), 1e-6);
      }
    }
  }
}

// The error of the incremental march shrinks linearly with the step (first
// order): halving the step halves the error; the direct update is more
// accurate and converges at least as fast.
TEST(Sfr, StepErrorIsFirstOrder) {
  const RobotModel model = stiffrt::test::make_paper_2link();
  const PlanarArm arm{{0.14, 0.12}};
  const TaskMatrix Kc = stiffrt::test::paper_kc();
  const JointVector lim = stiffrt::test::paper_limits();
  const JointVector q0 = q2(10, 110);
  const TaskVector d = unit2(-90);  // the paper's Fig. 2 direction
  const double ref = closed_form_extent(arm, q0, Kc, lim, d, TaskVector::Zero(2)).extent;
  std::vector<double> err_inc, err_dir;
  for (double h : {8e-4, 4e-4, 2e-4, 1e-4}) {
    SfrOptions o;
    o.step_m = h;
    o.mode = SfrMarchMode::kFixedStep;
    err_inc.push_back(std::abs(sfr_march(model, q0, Kc, d, o).extent_m - ref));
    o.torque_update = SfrTorqueUpdate::kDirect;
    err_dir.push_back(std::abs(sfr_march(model, q0, Kc, d, o).extent_m - ref));
  }
  for (std::size_t k = 1; k < err_inc.size(); ++k) {
    const double order = std::log2(err_inc[k - 1] / err_inc[k]);
    EXPECT_GT(order, 0.8) << "step " << k;
    EXPECT_LT(order, 1.3) << "step " << k;
    EXPECT_LT(err_dir[k], err_inc[k]);
  }
  EXPECT_LT(err_inc.back(), 0.01 * ref);
  EXPECT_LT(err_dir.back(), 1e-5 * ref);
}

// Paper Fig. 2: pushing along −y, configuration B saturates later than A.
TEST(Sfr, ConfigurationBSaturatesLaterThanA) {
  const RobotModel model = stiffrt::test::make_paper_2link();
  SfrOptions o;
  o.step_m = 1e-5;
  o.mode = SfrMarchMode::kFixedStep;
  const TaskVector d = unit2(-90);
  const double yA = sfr_march(model, q2(10, 110), stiffrt::test::paper_kc(), d, o).extent_m;
  const double yB = sfr_march(model, q2(31, 59), stiffrt::test::paper_kc(), d, o).extent_m;
  EXPECT_GT(yB, yA);
}

// For small extents (stiff Kc) the SFR agrees with the SFP to first order:
// the relative gap shrinks in proportion to the extent.
TEST(Sfr, AgreesWithTheSfpToFirstOrder) {
  const RobotModel model = stiffrt::test::make_paper_4link();
  const PlanarArm arm{{0.2, 0.2, 0.2, 0.2}};
  JointVector q0(4);
  q0 << 0.3, 0.6, 0.5, 0.7;
  const JointVector lim = model.torque_limits();
  const JointVector w = torque_scaling(lim);
  double previous_gap = 0.0;
  for (double scale : {10.0, 100.0, 1000.0}) {
    const TaskMatrix Kc = scale * stiffrt::test::paper_kc();
    double worst = 0.0;
    for (double a = 0; a < 360; a += 30) {
      const TaskVector d = unit2(a);
      double e = 0.0;
      int j = -1;
      ASSERT_EQ(sfp_extent(arm.jacobian(q0), Kc, w, d, e, j), FeasibilityStatus::kOk);
      SfrOptions o;
      o.step_m = e / 2000;
      o.mode = SfrMarchMode::kFixedStep;
      o.max_extent_m = 10.0 * e;  // bounded work: the ray ends near e
      o.torque_update = SfrTorqueUpdate::kDirect;
      const SfrRay ray = sfr_march(model, q0, Kc, d, o);
      worst = std::max(worst, std::abs(ray.extent_m - e) / e);
    }
    if (previous_gap > 0) {
      EXPECT_NEAR(previous_gap / worst, 10.0, 3.0) << "scale " << scale;
    }
    previous_gap = worst;
  }
  EXPECT_LT(previous_gap, 1e-2);
}

// Redundant arm: both resolutions end on the ray with one joint on its limit;
// they move the arm differently (the result says which was used).
TEST(Sfr, RedundantResolutionsBothTrackTheRay) {
  const RobotModel model = stiffrt::test::make_paper_4link();
  const PlanarArm arm{{0.2, 0.2, 0.2, 0.2}};
  JointVector q0(4);
  q0 << 0.3, 0.6, 0.5, 0.7;
  const TaskVector d = unit2(20);
  SfrOptions o;
  o.step_m = 1e-4;
  o.mode = SfrMarchMode::kFixedStep;
  double extents[2];
  JointVector ends[2];
  int k = 0;
  for (auto res : {RedundancyResolution::kMoorePenrose, RedundancyResolution::kDynamicallyConsistent}) {
    o.resolution = res;
    const SfrRay ray = sfr_march(model, q0, stiffrt::test::paper_kc(), d, o);
    ASSERT_EQ(ray.status, FeasibilityStatus::kOk) << to_string(res);
    EXPECT_LT((arm.fk(ray.q_end) - (arm.fk(q0) + ray.extent_m * d)).norm(), 1e-6) << to_string(res);
    const int j = ray.saturating_joint;
    ASSERT_GE(j, 0);
    EXPECT_NEAR(std::abs(ray.tau_end_Nm[j]), model.torque_limits()[j], 1e-9);
    extents[k] = ray.extent_m;
    ends[k++] = ray.q_end;
  }
  EXPECT_GT((ends[0] - ends[1]).norm(), 1e-6);
  EXPECT_GT(extents[0], 0.0);
  EXPECT_GT(extents[1], 0.0);
  EXPECT_STREQ(to_string(RedundancyResolution::kDynamicallyConsistent), "dynamically-consistent");
}

// The trace starts at τ0 = Jᵀ f0 and ends on the limit; adaptive steps with
// the direct update reproduce the fine fixed-step answer.
TEST(Sfr, TraceAndAdaptiveSteps) {
  const RobotModel model = stiffrt::test::make_paper_2link();
  const PlanarArm arm{{0.14, 0.12}};
  const JointVector q0 = q2(31, 59);
  const TaskVector d = unit2(-90);
  const double ref =
      closed_form_extent(arm, q0, stiffrt::test::paper_kc(), stiffrt::test::paper_limits(), d, TaskVector::Zero(2))
          .extent;
  SfrOptions o;
  o.step_m = 1e-4;
  o.mode = SfrMarchMode::kFixedStep;
  o.record_trace = true;
  const SfrRay ray = sfr_march(model, q0, stiffrt::test::paper_kc(), d, o);
  ASSERT_GE(ray.trace.size(), 3u);
  EXPECT_EQ(ray.trace.front().s_m, 0.0);
  EXPECT_TRUE(ray.trace.front().tau_Nm.isZero());
  EXPECT_DOUBLE_EQ(ray.trace.back().s_m, ray.extent_m);
  SfrOptions a;
  a.mode = SfrMarchMode::kAdaptive;
  a.step_m = 1e-6;
  a.adaptive_fraction = 1.1;
  a.torque_update = SfrTorqueUpdate::kDirect;
  const SfrRay fast = sfr_march(model, q0, stiffrt::test::paper_kc(), d, a);
  EXPECT_NEAR(fast.extent_m, ref, 1e-6 * ref);
  EXPECT_LT(fast.steps, 20);
}

// 2-D region: the polygon area through the boundary points of a stiff
// (small-extent) region approaches the SFP area; min ≤ max extents.
TEST(Sfr, PlaneRegionAreaApproachesTheSfpArea) {
  const RobotModel model = stiffrt::test::make_paper_2link();
  const PlanarArm arm{{0.14, 0.12}};
  const JointVector q0 = q2(10, 110);
  const TaskMatrix Kc = 1000.0 * stiffrt::test::paper_kc();
  SfrOptions o;
  o.mode = SfrMarchMode::kAdaptive;
  o.step_m = 1e-9;
  o.max_step_m = 1e-5;
  o.torque_update = SfrTorqueUpdate::kDirect;
  const SfrRegion r = sfr_region_plane(model, q0, Kc, 720, {0, 1}, o);
  const Polytope p = sfp_polytope(arm.jacobian(q0), Kc, stiffrt::test::paper_limits());
  EXPECT_NEAR(r.measure, p.measure, 5e-3 * p.measure);
  EXPECT_LE(r.min_extent_m, r.max_extent_m);
  EXPECT_EQ(r.rays.size(), 720u);
  EXPECT_DOUBLE_EQ(r.rays[r.min_ray].extent_m, r.min_extent_m);
}

namespace {

// The LWR-like arm's bent pose and a stiff 6-D Kc (3e6 N/m, 3e5 N·m/rad) for
// which the SFR hugs the SFP (the march barely moves the arm).
JointVector lwr_pose() { return stiffrt::test::lwr4_like_bent_pose(); }
TaskMatrix stiff_6d_kc() { return stiffrt::test::lwr4_like_kc6() * 1000.0; }

}  // namespace

// 3-D translational section of the 7-DOF arm's 6-D task: each ray agrees with
// the SFP extent for a stiff Kc; the volume matches the SFP's radial
// quadrature over the same directions.
TEST(Sfr, SevenDofTranslationalRegionMatchesTheSfp) {
  const RobotModel model = stiffrt::test::make_lwr4_like();
  const JointVector q0 = lwr_pose();
  const TaskMatrix Kc = stiff_6d_kc();
  SfrOptions o;
  o.mode = SfrMarchMode::kAdaptive;
  o.step_m = 1e-10;
  o.max_step_m = 1e-4;
  o.torque_update = SfrTorqueUpdate::kDirect;
  const SfrRegion r = sfr_region_3d(model, q0, Kc, 200, {0, 1, 2}, o);
  Workspace ws(model);
  forward_kinematics(model, q0, ws);
  task_jacobian(model, ws);
  const JointVector w = torque_scaling(model.torque_limits());
  std::vector<double> radii;
  for (const SfrRay& ray : r.rays) {
    double e = 0.0;
    int j = -1;
    ASSERT_EQ(sfp_extent(ws.J, Kc, w, ray.direction, e, j), FeasibilityStatus::kOk);
    EXPECT_NEAR(ray.extent_m, e, 1e-3 * e);
    radii.push_back(e);
  }
  EXPECT_NEAR(r.measure, star_volume_from_radii(radii), 3e-3 * r.measure);
}

// Bad input gets a clear exception naming what is wrong.
TEST(Sfr, BadInputThrowsWithAMessage) {
  const RobotModel model = stiffrt::test::make_paper_2link();
  const TaskMatrix Kc = stiffrt::test::paper_kc();
  auto message = [&](auto&& fn) {
    try {
      fn();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message([&] { sfr_march(model, q2(10, 110), Kc, TaskVector::Zero(2)); }).find("zero length"),
            std::string::npos);
  TaskMatrix bad_k(2, 2);
  bad_k << 1000, 2000, 2000, 1000;
  EXPECT_NE(message([&] { sfr_march(model, q2(10, 110), bad_k, unit2(0)); }).find("positive definite"),
            std::string::npos);
  EXPECT_NE(message([&] { sfr_march(model, q2(10, 0), Kc, unit2(0)); }).find("singular"), std::string::npos);
  SfrOptions o;
  o.step_m = 0.0;
  EXPECT_NE(message([&] { sfr_march(model, q2(10, 110), Kc, unit2(0), o); }).find("step"), std::string::npos);
  EXPECT_NE(message([&] { sfr_march(model, JointVector::Zero(3), Kc, unit2(0)); }).find("3 joint angles"),
            std::string::npos);
  EXPECT_NE(message([&] { sfr_region_plane(model, q2(10, 110), Kc, 10, {0, 2}); }).find("task axis 2"),
            std::string::npos);
}

// 6-D task, section in the x–y plane of translation (Fig. 11 style): for a
// stiff Kc the SFR polygon area approaches the SFP section's area, and a
// rotational plane (ωx–ωy) works the same way.
TEST(Sfr, SixDimensionalPlaneSectionsMatchTheSfp) {
  const RobotModel model = stiffrt::test::make_lwr4_like();
  const JointVector q0 = lwr_pose();
  const TaskMatrix Kc = stiff_6d_kc();
  Workspace ws(model);
  forward_kinematics(model, q0, ws);
  task_jacobian(model, ws);
  SfrOptions o;
  o.mode = SfrMarchMode::kAdaptive;
  o.step_m = 1e-10;
  o.max_step_m = 1e-4;
  o.adaptive_fraction = 1.1;
  o.torque_update = SfrTorqueUpdate::kDirect;
  for (const std::vector<int>& axes : {std::vector<int>{0, 1}, std::vector<int>{3, 4}}) {
    const SfrRegion r = sfr_region_plane(model, q0, Kc, 360, axes, o);
    const Polytope p = sfp_polytope(ws.J, Kc, model.torque_limits(), axes);
    EXPECT_NEAR(r.measure, p.measure, 5e-3 * p.measure) << "axes " << axes[0] << "," << axes[1];
  }
}
