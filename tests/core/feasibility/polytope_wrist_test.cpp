// The force polytope, the SFP and the full SFP vertex enumeration on the
// shipped 7-DOF arms' own Jacobians, where the last joint's axis passes
// through the tool point: its column of J[0:3] is ~1e-17 (or exactly zero).
// A joint that cannot push the tool is a normal case. The references are
// written here: a brute-force enumeration over joint subsets and signs, the
// relation SFP = Kc⁻¹ · force polytope (diagonal Kc), and every limit checked
// at every returned vertex. The wrist column is also set to zero and nudged
// to 1e-12, 1e-9, 1e-6 (a single tolerance from the farthest facet once let
// vertices break joint 3's limit there).
#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/LU>

#include "stiffrt/core/feasibility/force_polytope.hpp"
#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/model/model_loader.hpp"
#include "stiffrt/core/feasibility/polytope_projection.hpp"
#include "stiffrt/core/model/workspace.hpp"

namespace stiffrt::core {
namespace {

const char* const kArms[] = {"kuka_lwr4", "kuka_iiwa14", "franka_panda", "kinova_gen3"};
const double kPosesDeg[][7] = {{0, 30, 0, -60, 0, 45, 0}, {10, -40, 20, -90, 30, 60, -20}, {-35, 50, -15, -45, 80, -30, 70}};
const std::optional<double> kNudges[] = {std::nullopt, 0.0, 1e-12, 1e-9, 1e-6};

struct ArmAtPose {
  TaskJacobian J6;  // 6 x 7, [v; ω]
  JointVector limits;
};

ArmAtPose arm_at(const std::string& arm, const double (&q_deg)[7]) {
  const RobotModel model = load_robot_model(std::string(STIFFRT_CONFIG_DIR) + "/robots/" + arm + ".yaml");
  Workspace ws(model);
  JointVector q(7);
  for (int i = 0; i < 7; ++i) q[i] = q_deg[i] * M_PI / 180.0;
  forward_kinematics(model, q, ws);
  task_jacobian(model, ws);
  return {ws.J, model.torque_limits()};
}

std::string label(const char* arm, std::optional<double> nudge) {
  std::ostringstream os;
  os << arm;
  if (nudge) {
    os << ", wrist column (" << *nudge << ", 0, 0)";
  } else {
    os << ", wrist column as modelled";
  }
  return os.str();
}

// Joint 7's translational column replaced by (nudge, 0, 0); nullopt: as the model gives it.
TaskJacobian nudged_translation(const TaskJacobian& J6, std::optional<double> nudge) {
  TaskJacobian J = J6.topRows(3);
  if (nudge) {
    J.col(6).setZero();
    J(0, 6) = *nudge;
  }
  return J;
}

// Brute force: every k joints with independent rows of B (n x k) at ±1 each,
// kept if |B y|∞ ≤ 1 (+1e-9); distinct within 1e-9 relative.
std::vector<Eigen::VectorXd> brute_force(const Eigen::MatrixXd& B) {
  const int n = static_cast<int>(B.rows()), k = static_cast<int>(B.cols());
  std::vector<Eigen::VectorXd> out;
  std::vector<bool> pick(static_cast<std::size_t>(n), false);
  std::fill(pick.end() - k, pick.end(), true);
  do {
    Eigen::MatrixXd S(k, k);
    for (int i = 0, r = 0; i < n; ++i)
      if (pick[static_cast<std::size_t>(i)]) S.row(r++) = B.row(i);
    Eigen::FullPivLU<Eigen::MatrixXd> lu(S);
    lu.setThreshold(1e-12);
    if (lu.rank() < k) continue;
    for (int signs = 0; signs < (1 << k); ++signs) {
      Eigen::VectorXd s(k);
      for (int r = 0; r < k; ++r) s[r] = (signs >> r & 1) ? -1.0 : 1.0;
      const Eigen::VectorXd y = lu.solve(s);
      if ((B * y).cwiseAbs().maxCoeff() > 1.0 + 1e-9) continue;
      const bool seen = std::any_of(out.begin(), out.end(), [&](const Eigen::VectorXd& v) {
        return (v - y).norm() <= 1e-9 * std::max(1.0, y.norm());
      });
      if (!seen) out.push_back(y);
    }
  } while (std::next_permutation(pick.begin(), pick.end()));
  return out;
}

// Both lists hold the same points, within rel of the larger polytope's size.
template <class A, class B>
::testing::AssertionResult same_points(const std::vector<A>& a, const std::vector<B>& b, int dim, double rel) {
  if (a.size() != b.size()) {
    return ::testing::AssertionFailure() << a.size() << " vertices vs " << b.size() << " from the reference";
  }
  double size = 0.0;
  for (const auto& v : b) size = std::max(size, v.head(dim).norm());
  for (const auto& v : a) {
    double best = 1e300;
    for (const auto& w : b) best = std::min(best, (v.head(dim) - w.head(dim)).norm());
    if (best > rel * size) return ::testing::AssertionFailure() << "a vertex is " << best << " from every reference vertex";
  }
  return ::testing::AssertionSuccess();
}

Eigen::MatrixXd scaled_transpose(const TaskJacobian& J, const JointVector& limits) {
  Eigen::MatrixXd B = Eigen::MatrixXd(J).transpose();
  for (int i = 0; i < B.rows(); ++i) B.row(i) /= limits[i];
  return B;  // Wτ Jᵀ
}

// Every joint inside its limit at every vertex: |(Wτ Jᵀ Kc y)_i| ≤ 1 + 1e-9.
template <class V>
::testing::AssertionResult keeps_limits(const Eigen::MatrixXd& B, const std::vector<V>& vertices) {
  for (const auto& v : vertices) {
    const Eigen::VectorXd y = v.head(B.cols());
    const Eigen::VectorXd t = B * y;
    Eigen::Index joint = 0;
    const double worst = t.cwiseAbs().maxCoeff(&joint);
    if (worst > 1.0 + 1e-9) {
      return ::testing::AssertionFailure() << "joint " << joint + 1 << " at " << worst << " of its limit";
    }
  }
  return ::testing::AssertionSuccess();
}

// Calls check(a, J) for every arm, pose and nudge: J the translational rows
// of the arm's Jacobian with the wrist nudged.
template <class Check>
void for_each_arm_pose_and_nudge(Check&& check) {
  for (const char* arm : kArms)
    for (const auto& q : kPosesDeg)
      for (const auto& nudge : kNudges) {
        SCOPED_TRACE(label(arm, nudge));
        const ArmAtPose a = arm_at(arm, q);
        check(a, nudged_translation(a.J6, nudge));
      }
}

// Property: the force polytope of J[0:3] is the brute-force vertex set, inside every limit.
TEST(PolytopeWrist, ForcePolytopeOfTheArmsMatchesTheBruteForce) {
  for_each_arm_pose_and_nudge([](const ArmAtPose& a, const TaskJacobian& J) {
    const Polytope p = force_polytope(J, a.limits);
    const Eigen::MatrixXd B = scaled_transpose(J, a.limits);
    EXPECT_TRUE(keeps_limits(B, p.vertices));
    EXPECT_TRUE(same_points(p.vertices, brute_force(B), 3, 1e-9));
    EXPECT_GT(p.measure, 0.0);
  });
}

// Property: with a diagonal Kc the SFP is Kc⁻¹ times the force polytope, as
// box_preimage_polytope (the 3-D section of the region) and sfp_vertices (the
// full SFP of Fig. 11) give it.
TEST(PolytopeWrist, SfpIsTheScaledForcePolytope) {
  const double kc = 2500.0;
  for_each_arm_pose_and_nudge([&](const ArmAtPose& a, const TaskJacobian& J) {
    std::vector<Eigen::VectorXd> expected = brute_force(scaled_transpose(J, a.limits));
    for (auto& v : expected) v /= kc;
    const TaskMatrix Kc = kc * TaskMatrix::Identity(3, 3);
    const Eigen::MatrixXd BK = scaled_transpose(J, a.limits) * kc;
    const Polytope section = sfp_polytope(J, Kc, a.limits);
    EXPECT_TRUE(keeps_limits(BK, section.vertices));
    EXPECT_TRUE(same_points(section.vertices, expected, 3, 1e-9));
    const HPolytopeVertices full = sfp_vertices(J, Kc, a.limits);
    ASSERT_EQ(full.status, HPolytopeStatus::kOk);
    EXPECT_TRUE(keeps_limits(BK, full.vertices));
    EXPECT_TRUE(same_points(full.vertices, expected, 3, 1e-9));
    // The 6-D model's translational section ({0, 1, 2}) is the same set.
    TaskJacobian J6 = a.J6;
    J6.topRows(3) = J;
    TaskMatrix Kc6 = TaskMatrix::Identity(6, 6);
    Kc6.diagonal() << kc, kc, kc, 250.0, 250.0, 250.0;
    EXPECT_TRUE(same_points(sfp_polytope(J6, Kc6, a.limits, {0, 1, 2}).vertices, expected, 3, 1e-9));
  });
}

// Property: the full 6-D SFP of each arm (7 joints, 6 coordinates) is its
// brute-force vertex set, with the wrist's whole column nudged towards zero
// too (a joint that moves nothing in 6-D), and inside every limit.
TEST(PolytopeWrist, SixDimensionalSfpMatchesTheBruteForce) {
  for (const char* arm : kArms)
    for (const auto& nudge : {std::optional<double>{}, std::optional<double>{1e-9}}) {
      SCOPED_TRACE(arm);
      const ArmAtPose a = arm_at(arm, kPosesDeg[1]);
      TaskJacobian J = a.J6;
      if (nudge) J.col(6) *= *nudge;
      TaskMatrix Kc = TaskMatrix::Identity(6, 6);
      Kc.diagonal() << 2500, 2500, 2500, 250, 250, 250;
      const Eigen::MatrixXd BK = scaled_transpose(J, a.limits) * Eigen::MatrixXd(Kc);
      const HPolytopeVertices full = sfp_vertices(J, Kc, a.limits);
      ASSERT_EQ(full.status, HPolytopeStatus::kOk);
      EXPECT_TRUE(keeps_limits(BK, full.vertices));
      EXPECT_TRUE(same_points(full.vertices, brute_force(BK), 6, 1e-9));
    }
}

// Property: a far facet (1e11 away) does not lend its scale to the near ones:
// the box |x| <= 1, |y| <= 2, |z| <= 3 with its corner (1, 2, 3) cut by
// x + y + z <= 5.9 has 7 corners and the cut's 3 vertices, exactly.
TEST(PolytopeWrist, HPolytopeVerticesIgnoreAFarFacetsScale) {
  Eigen::MatrixXd A(9, 3);
  A << Eigen::Matrix3d::Identity(), -Eigen::Matrix3d::Identity(), Eigen::RowVector3d(1, 1, 1),
      Eigen::RowVector3d(0.6, 0.8, 0.0), -Eigen::RowVector3d(0.6, 0.8, 0.0);
  Eigen::VectorXd b(9);
  b << 1, 2, 3, 1, 2, 3, 5.9, 1e11, 1e11;
  const HPolytopeVertices out = h_polytope_vertices(A, b);
  ASSERT_EQ(out.status, HPolytopeStatus::kOk);
  std::vector<Eigen::Vector3d> expected;
  for (int sx : {-1, 1})
    for (int sy : {-1, 1})
      for (int sz : {-1, 1})
        if (sx + sy + sz < 3) expected.emplace_back(sx * 1.0, sy * 2.0, sz * 3.0);
  expected.emplace_back(0.9, 2.0, 3.0);
  expected.emplace_back(1.0, 1.9, 3.0);
  expected.emplace_back(1.0, 2.0, 2.9);
  EXPECT_TRUE(same_points(out.vertices, expected, 3, 1e-12));
}

}  // namespace
}  // namespace stiffrt::core
