// The default SFR march (bracketed) ray by ray against the fixed 1e-5 m
// reference march of eq. (3) on every shipped arm (sfr_shipped_arms.hpp: the
// 2-link, the 4-link and every 6/7-DOF arm under config/robots/, the
// OpenArm's two included): within 0.5 % on every ray, never longer than the
// reference by more (on a ray where the reference itself stops at a
// singularity, not longer than where it stopped). The reference is computed
// here, independently of the march under test (a different march: eq. (3)
// accumulated with a fixed step), on every 20th ray of the 1000-direction
// set (50 rays a 3-D arm, 200 a planar one; about 5 s in Release);
// tests/bench/sfr_march_accuracy runs all 1000 (docs/benchmarks.md). Also
// the near-singular passages the fixed step loses (the march must not claim
// range beyond them) and the work bounds of bug 6 (issue 21).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "sfr_shipped_arms.hpp"
#include "stiffrt/core/feasibility/polygon_geometry.hpp"
#include "stiffrt/core/feasibility/sfr.hpp"

using namespace stiffrt::core;
using stiffrt::test::ShippedSfrCase;

namespace {

constexpr int kDirections = 1000;
constexpr int kStride = 20;

std::vector<TaskVector> sampled_directions(const RobotModel& model) {
  std::vector<TaskVector> out;
  const int m = model.task_dim();
  if (m == 2) {
    const auto dirs = circle_directions(kDirections);
    for (int i = 0; i < kDirections; i += kStride / 4) {  // planar rays are cheap: 4x as many
      TaskVector d = TaskVector::Zero(2);
      d << dirs[i].x(), dirs[i].y();
      out.push_back(d);
    }
  } else {
    const auto dirs = fibonacci_sphere(kDirections);
    for (int i = 0; i < kDirections; i += kStride) {
      TaskVector d = TaskVector::Zero(m);
      d.head<3>() = dirs[i];
      out.push_back(d);
    }
  }
  return out;
}

class DefaultMarchVsReference : public ::testing::TestWithParam<ShippedSfrCase> {};

TEST_P(DefaultMarchVsReference, EveryRayWithinHalfAPercent) {
  const ShippedSfrCase& c = GetParam();
  const RobotModel model = stiffrt::test::load_case_model(c);
  SfrOptions ref_o = stiffrt::test::reference_options();
  ref_o.resolution = c.resolution;
  SfrOptions def_o;  // the default everywhere: bracketed
  def_o.resolution = c.resolution;
  ASSERT_EQ(def_o.mode, SfrMarchMode::kBracketed);
  int compared = 0;
  double q_end_deviation = 0.0;  // rad, the largest joint over the compared rays
  for (const TaskVector& d : sampled_directions(model)) {
    const SfrRay ref = sfr_march(model, stiffrt::test::case_q(c), stiffrt::test::case_kc(c), d, ref_o);
    const SfrRay got = sfr_march(model, stiffrt::test::case_q(c), stiffrt::test::case_kc(c), d, def_o);
    if (ref.status != FeasibilityStatus::kOk) {
      // The fixed step lost the ray at a singularity (its extent there
      // depends on the step): no claim of feasibility beyond it.
      EXPECT_LE(got.extent_m, ref.extent_m * (1 + 5e-3)) << c.name << " direction " << d.transpose();
      continue;
    }
    EXPECT_EQ(got.status, FeasibilityStatus::kOk) << c.name << " direction " << d.transpose();
    const double rel = (got.extent_m - ref.extent_m) / ref.extent_m;
    EXPECT_LE(std::abs(rel), 5e-3) << c.name << " direction " << d.transpose() << ": " << got.extent_m << " vs "
                                   << ref.extent_m;
    EXPECT_EQ(got.saturating_joint, ref.saturating_joint) << c.name << " direction " << d.transpose();
    q_end_deviation = std::max(q_end_deviation, (got.q_end - ref.q_end).cwiseAbs().maxCoeff());
    ++compared;
  }
  EXPECT_GT(compared, 10) << c.name;
  // A redundant arm's self-motion along the ray is followed, not only its
  // extents: the end configurations stay within 5e-3 rad of the reference's
  // (measured: 3.9e-3 on the LWR 4 paper pose, at most 1.3e-3 elsewhere;
  // without the trapezoidal correction of the path 1.4e-2, 5.9e-3 on the
  // Panda and 7.6e-3 on the OpenArm left arm, while the extents still passed).
  EXPECT_LE(q_end_deviation, 5e-3) << c.name;
}

INSTANTIATE_TEST_SUITE_P(ShippedArms, DefaultMarchVsReference, ::testing::ValuesIn(stiffrt::test::shipped_sfr_cases()),
                         [](const ::testing::TestParamInfo<ShippedSfrCase>& info) {
                           std::string name;
                           for (char ch : info.param.name) name += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
                           return name;
                         });

// The rays of the 1000-direction set where the fixed step loses the ray in
// a near-singular stretch (σmin(J) down to ~3e-4) and the march used to
// crawl through with steps down to 1e-9 m and report a torque limit beyond
// it (LWR 4 paper pose: 22 %, Panda: 3.3 % past where a 2e-6 m step stops):
// it must stop there too, as singular, not further than the reference.
TEST(SfrNearSingularPassage, DefaultMarchClaimsNoRangeBeyondTheReference) {
  struct Case {
    const char* name;
    int ray;
  };
  for (const Case& k : {Case{"kuka_lwr4 paper", 312}, Case{"franka_panda", 539}}) {
    ShippedSfrCase c;
    for (const ShippedSfrCase& s : stiffrt::test::shipped_sfr_cases()) {
      if (s.name == k.name) c = s;
    }
    ASSERT_EQ(c.name, k.name);
    const RobotModel model = stiffrt::test::load_case_model(c);
    TaskVector d = TaskVector::Zero(model.task_dim());
    d.head<3>() = fibonacci_sphere(kDirections)[static_cast<std::size_t>(k.ray)];
    const TaskMatrix Kc = stiffrt::test::case_kc(c);
    const SfrRay ref = sfr_march(model, stiffrt::test::case_q(c), Kc, d, stiffrt::test::reference_options());
    const SfrRay got = sfr_march(model, stiffrt::test::case_q(c), Kc, d);
    ASSERT_EQ(ref.status, FeasibilityStatus::kSingular) << k.name;
    EXPECT_EQ(got.status, FeasibilityStatus::kSingular) << k.name;
    EXPECT_LE(got.extent_m, ref.extent_m * (1 + 5e-3)) << k.name << ": " << got.extent_m << " vs " << ref.extent_m;
    EXPECT_GE(got.extent_m, ref.extent_m * (1 - 5e-3)) << k.name << ": " << got.extent_m << " vs " << ref.extent_m;
  }
}

// Bug 6 (issue 21): a fixed step so small that a ray would never end is
// refused up front, naming the step and the smallest one allowed; the
// other marches end a ray after max_steps with kStepLimit.
TEST(SfrWorkBound, TinyFixedStepIsRefusedWithTheSmallestAllowed) {
  const RobotModel model = stiffrt::test::load_case_model(stiffrt::test::shipped_sfr_cases()[0]);
  const JointVector q = stiffrt::test::case_q(stiffrt::test::shipped_sfr_cases()[0]);
  TaskVector d(2);
  d << 0.0, -1.0;
  for (double step : {1e-300, 1e-8}) {
    SfrOptions o;
    o.mode = SfrMarchMode::kFixedStep;
    o.step_m = step;
    try {
      sfr_march(model, q, stiffrt::test::case_kc(stiffrt::test::shipped_sfr_cases()[0]), d, o);
      ADD_FAILURE() << "step " << step << " accepted";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("use a step >= 2e-06 m"), std::string::npos) << what;
    }
  }
}

TEST(SfrWorkBound, StepBudgetEndsTheRay) {
  const ShippedSfrCase c = stiffrt::test::shipped_sfr_cases()[0];
  const RobotModel model = stiffrt::test::load_case_model(c);
  TaskVector d(2);
  d << 0.0, -1.0;
  for (SfrMarchMode mode : {SfrMarchMode::kBracketed, SfrMarchMode::kAdaptive}) {
    SfrOptions o;
    o.mode = mode;
    o.step_m = 1e-9;
    o.max_steps = 3;
    const SfrRay r = sfr_march(model, stiffrt::test::case_q(c), stiffrt::test::case_kc(c), d, o);
    EXPECT_EQ(r.status, FeasibilityStatus::kStepLimit) << to_string(mode);
    EXPECT_LE(r.steps, 3) << to_string(mode);
  }
}

}  // namespace
