// Capability maps (core/maps): the IK reaches what forward kinematics says is
// reachable and marks what is not, within the joint limits; a point's row is
// the SFE σ, SFR march and nullspace optimisation run independently at the
// reached posture; thread count and chunking change no bit; bad settings are
// one-line errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/maps/capability_map.hpp"
#include "stiffrt/core/maps/capability_table.hpp"
#include "stiffrt/core/feasibility/sfe.hpp"
#include "stiffrt/core/model/workspace.hpp"
#include "feasibility_planar_arm.hpp"
#include "test_models.hpp"

using namespace stiffrt::core;

namespace {

using stiffrt::test::paper_kc;

CapabilitySettings four_link_settings(const RobotModel& model) {
  CapabilitySettings s;
  s.Kc = paper_kc();
  s.push = TaskVector::Zero(2);
  s.push << 1.0, 0.0;
  s.seeds = spread_seeds(model, 6);
  check_capability_settings(model, s);
  return s;
}

TaskTarget at(double x, double y, double z = 0.0) {
  TaskTarget t;
  t.position_m << x, y, z;
  return t;
}

TEST(InverseKinematics, ReachesForwardKinematicsOfAPostureWithinLimits) {
  const RobotModel model = stiffrt::test::make_lwr4_like();
  JointVector q(7);
  q << 0.3, 0.7, -0.4, -1.1, 0.5, 0.9, -0.2;
  Workspace ws(model);
  forward_kinematics(model, q, ws);
  TaskTarget target;
  target.position_m = ws.X_W_tool.translation();
  target.rotation = ws.X_W_tool.linear();
  const InverseKinematicsResult r = inverse_kinematics(model, target, spread_seeds(model, 8));
  ASSERT_TRUE(r.converged);
  EXPECT_LT(task_pose_error(model, r.q, target).norm(), 1e-9);
  EXPECT_GE(joint_limit_margin(model, r.q), 0.0);
}

TEST(InverseKinematics, BeyondReachIsAnAnswerNotAnError) {
  const RobotModel model = stiffrt::test::make_paper_4link();  // 4 x 0.2 m links: reach 0.8 m
  const InverseKinematicsResult r = inverse_kinematics(model, at(0.9, 0.1), spread_seeds(model, 4));
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.seed, -1);
  EXPECT_GT(r.error, 0.05);
  EXPECT_GE(joint_limit_margin(model, r.q), 0.0);  // still within the limits
}

// The row of one point against σ (eq. 8), the SFR march and the nullspace
// optimiser called directly at the posture the IK reached.
TEST(CapabilityMap, PointEqualsTheIndependentPieces) {
  const RobotModel model = stiffrt::test::make_paper_4link();
  const CapabilitySettings s = four_link_settings(model);
  const CapabilityResult r = capability_at(model, s, at(0.35, 0.25));
  ASSERT_EQ(r.status, CapabilityStatus::kOk);
  EXPECT_LT(task_pose_error(model, r.q_initial, at(0.35, 0.25)).norm(), 1e-9);

  Workspace ws(model);
  forward_kinematics(model, r.q_initial, ws);
  task_jacobian(model, ws);
  TaskMatrix A;
  sfe_matrix(ws.J, s.Kc, torque_scaling(model.torque_limits()), A);
  double sigma = 0.0;
  sfe_sigma(A, s.push, sigma);
  EXPECT_EQ(r.sigma_initial_m, sigma);
  const SfrRay before = sfr_march(model, r.q_initial, s.Kc, s.push, s.sfr);
  EXPECT_EQ(r.sfr_extent_initial_m, before.extent_m);
  EXPECT_DOUBLE_EQ(r.force_max_initial_N, before.extent_m * 1000.0);  // pᵀ Kc p = Kc(0, 0) for p = x

  SigmaCost cost;
  cost.count = 1;
  cost.directions[0] = s.push;
  cost.weights[0] = 1.0;
  const NullspaceOptimizerResult opt = optimize_nullspace(model, r.q_initial, s.Kc, cost, s.optimizer);
  EXPECT_EQ(r.q_final, opt.q_final);
  EXPECT_EQ(r.sigma_final_m, opt.sigma_final_m);
  EXPECT_GT(r.sigma_final_m, r.sigma_initial_m);
  EXPECT_EQ(r.sfr_extent_final_m, sfr_march(model, opt.q_final, s.Kc, s.push, s.sfr).extent_m);
  EXPECT_GE(r.joint_margin_final, 0.0);
}

TEST(CapabilityMap, UnreachablePointIsMarked) {
  const RobotModel model = stiffrt::test::make_paper_4link();
  const CapabilitySettings s = four_link_settings(model);
  const CapabilityResult r = capability_at(model, s, at(1.5, 0.0));
  EXPECT_EQ(r.status, CapabilityStatus::kUnreachable);
  EXPECT_STREQ(to_string(r.status), "unreachable");
  EXPECT_EQ(r.sfr_extent_initial_m, 0.0);
}

std::vector<TaskTarget> grid() {
  std::vector<TaskTarget> pts;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 5; ++j) pts.push_back(at(-0.2 + 0.2 * i, -0.3 + 0.25 * j));
  return pts;
}

bool same_bits(const CapabilityResult& a, const CapabilityResult& b) {
  auto eq = [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  auto eqv = [&](const JointVector& x, const JointVector& y) {
    if (x.size() != y.size()) return false;
    for (int i = 0; i < x.size(); ++i)
      if (!eq(x[i], y[i])) return false;
    return true;
  };
  return a.status == b.status && a.seed == b.seed && eq(a.ik_error, b.ik_error) && eqv(a.q_initial, b.q_initial) &&
         eqv(a.q_final, b.q_final) && eq(a.sigma_initial_m, b.sigma_initial_m) && eq(a.sigma_final_m, b.sigma_final_m) &&
         eq(a.sfr_extent_initial_m, b.sfr_extent_initial_m) && eq(a.sfr_extent_final_m, b.sfr_extent_final_m) &&
         eq(a.force_max_initial_N, b.force_max_initial_N) && eq(a.force_max_final_N, b.force_max_final_N) &&
         eq(a.joint_margin_initial, b.joint_margin_initial) && eq(a.joint_margin_final, b.joint_margin_final);
}

TEST(CapabilityMap, ThreadsAndChunksChangeNoBit) {
  const RobotModel model = stiffrt::test::make_paper_4link();
  const CapabilitySettings s = four_link_settings(model);
  const std::vector<TaskTarget> pts = grid();
  std::vector<CapabilityResult> one, three;
  ASSERT_EQ(capability_map(model, s, pts, one), pts.size());
  CapabilityRun run;
  run.threads = 3;
  ASSERT_EQ(capability_map(model, s, pts, three, run), pts.size());
  // Chunks of 7 in reverse order, each a separate call.
  std::vector<CapabilityResult> chunked(pts.size());
  for (int start = static_cast<int>(pts.size()) / 7 * 7; start >= 0; start -= 7) {
    const std::vector<TaskTarget> part(pts.begin() + start, pts.begin() + std::min<int>(start + 7, static_cast<int>(pts.size())));
    std::vector<CapabilityResult> out;
    capability_map(model, s, part, out);
    for (std::size_t k = 0; k < out.size(); ++k) chunked[start + k] = out[k];
  }
  int reachable = 0, unreachable = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_TRUE(same_bits(one[i], three[i])) << "point " << i;
    EXPECT_TRUE(same_bits(one[i], chunked[i])) << "point " << i;
    reachable += one[i].status == CapabilityStatus::kOk;
    unreachable += one[i].status == CapabilityStatus::kUnreachable;
  }
  EXPECT_GT(reachable, 10);
  EXPECT_GT(unreachable, 0);  // (0.8, ·) lies beyond the 0.8 m reach
}

TEST(CapabilityMap, StopKeepsAFinishedPrefix) {
  const RobotModel model = stiffrt::test::make_paper_4link();
  const CapabilitySettings s = four_link_settings(model);
  const std::vector<TaskTarget> pts = grid();
  std::atomic<bool> stop{false};
  CapabilityRun run;
  run.threads = 2;
  run.stop = &stop;
  run.progress = [&](std::size_t done) {
    if (done >= 5) stop = true;
  };
  std::vector<CapabilityResult> out, full;
  const std::size_t done = capability_map(model, s, pts, out, run);
  EXPECT_GE(done, 5u);
  EXPECT_LT(done, pts.size());
  capability_map(model, s, pts, full);
  for (std::size_t i = 0; i < done; ++i) EXPECT_TRUE(same_bits(out[i], full[i])) << "point " << i;
}

TEST(CapabilityMap, BadSettingsAreOneLineErrors) {
  const RobotModel model = stiffrt::test::make_paper_4link();
  auto message = [&](CapabilitySettings s) {
    try {
      check_capability_settings(model, s);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  CapabilitySettings s;
  s.Kc = paper_kc();
  s.push = TaskVector::Zero(2);
  s.seeds = spread_seeds(model, 2);
  EXPECT_NE(message(s).find("push has zero length"), std::string::npos) << message(s);
  s.push << 1.0, 0.0;
  s.Kc(0, 1) = s.Kc(1, 0) = 5000.0;
  EXPECT_NE(message(s).find("symmetric positive definite"), std::string::npos) << message(s);
  s.Kc = paper_kc();
  s.seeds.clear();
  EXPECT_NE(message(s).find("no seed posture"), std::string::npos) << message(s);
}

}  // namespace

// The table every map writer uses: one value per column, in order; an
// unreachable point keeps its coordinates and NaN where nothing was computed.
TEST(CapabilityTable, RowMatchesColumnsAndResult) {
  const RobotModel model = stiffrt::test::make_paper_4link();
  const CapabilitySettings s = four_link_settings(model);
  const std::vector<std::string> names = capability_columns(model);
  ASSERT_EQ(names.size(), 3u + 16u + 2u * 4u);
  EXPECT_EQ(names[static_cast<std::size_t>(capability_status_column(model))], "status");
  const auto column = [&](const std::string& n) {
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == n) return i;
    }
    ADD_FAILURE() << "no column " << n;
    return std::size_t{0};
  };
  const TaskTarget reached = at(0.4, 0.3);
  const CapabilityResult r = capability_at(model, s, reached);
  ASSERT_EQ(r.status, CapabilityStatus::kOk);
  std::vector<double> row;
  capability_row(model, reached, 0, r, row);
  ASSERT_EQ(row.size(), names.size());
  EXPECT_EQ(row[column("x_m")], 0.4);
  EXPECT_EQ(row[column("z_m")], 0.0);
  EXPECT_EQ(row[column("reachable")], 1.0);
  EXPECT_EQ(row[column("status")], 0.0);
  EXPECT_EQ(row[column("seed")], r.seed + 1);
  EXPECT_EQ(row[column("force_max_final_N")], r.force_max_final_N);
  EXPECT_DOUBLE_EQ(row[column("force_gain")], r.force_max_final_N / r.force_max_initial_N);
  EXPECT_EQ(row[column("saturating_joint_initial")], r.saturating_joint_initial + 1);
  EXPECT_EQ(row[column("q_final_4")], r.q_final[3]);

  const TaskTarget far = at(0.9, 0.1);
  const CapabilityResult u = capability_at(model, s, far);
  ASSERT_EQ(u.status, CapabilityStatus::kUnreachable);
  capability_row(model, far, 0, u, row);
  EXPECT_EQ(row[column("x_m")], 0.9);
  EXPECT_EQ(row[column("reachable")], 0.0);
  EXPECT_EQ(row[column("status")], 1.0);
  EXPECT_EQ(row[column("seed")], 0.0);
  EXPECT_TRUE(std::isnan(row[column("sigma_initial_m")]));
  EXPECT_TRUE(std::isnan(row[column("force_gain")]));
  EXPECT_TRUE(std::isnan(row[column("q_initial_1")]));
}
