// Controller::set_equilibrium and load_urdf_model, which had no test:
// set_equilibrium moves x0 without re-anchoring, so the next tick's
// incremental law eq. (3) takes the step in force Jᵀ Kc Δx0 (closed form
// from the model functions); load_urdf_model honours its chain options
// (tip link, tool offset, limit overrides) and names the file on errors.
#include <gtest/gtest.h>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <stdexcept>
#include <string>

#include "resting_inputs.hpp"
#include "stiffrt/core/control/controller.hpp"
#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/model/model_loader.hpp"
#include "test_models.hpp"

namespace stiffrt::core {
namespace {

const std::string kLwrUrdf = std::string(STIFFRT_CONFIG_DIR) + "/robots/kuka_lwr4.urdf";

ControllerConfig stiffness_only(const RobotModel& model) {
  ControllerConfig c = default_controller_config(model);
  c.damping_ratio = 0.0;
  c.nullspace_gain = 0.0;
  c.joint_limit_zone_rad = 0.0;
  c.gravity_compensation = false;
  return c;
}

ControllerInputs at(const JointVector& q) { return stiffrt::test_support::resting_inputs(q); }

// After set_equilibrium(x0 + Δ) at an unchanged pose, eq. (3)'s increment is
// J_prevᵀ (f_k − f_k−1) = Jᵀ Kc Δ (the J̇ term vanishes with q fixed): the
// stiffness torque steps by exactly that, equals the direct law, and no
// re-anchor is needed (the bound stays at its default 0.05 N·m).
TEST(ControllerSetEquilibrium, NextTickTakesTheStepInForceThroughTheIncrementalLaw) {
  const RobotModel model = test::make_paper_4link();
  Controller controller(model, stiffness_only(model));
  JointVector q(4);
  q << 0.3, 0.5, -0.4, 0.6;
  ASSERT_EQ(controller.capture_equilibrium(q), ControllerStatus::kOk);
  const ControllerOutput& first = controller.step(at(q));
  ASSERT_FALSE(is_fault(first.status));
  EXPECT_LT(first.tau_stiffness_Nm.cwiseAbs().maxCoeff(), 1e-12);  // at x0: no stiffness torque

  EquilibriumPose moved = controller.equilibrium();
  const Eigen::Vector3d delta(0.004, -0.003, 0.0);  // m, in the plane of the arm
  moved.position_m += delta;
  controller.set_equilibrium(moved);
  EXPECT_TRUE(controller.equilibrium().position_m.isApprox(moved.position_m));

  const ControllerOutput& out = controller.step(at(q));
  ASSERT_FALSE(is_fault(out.status));
  Workspace ws(model);
  forward_kinematics(model, q, ws);
  task_jacobian(model, ws);
  const TaskMatrix Kc = controller.config().stiffness;
  const JointVector expected = ws.J.transpose() * (Kc * delta.head(model.task_dim()));
  ASSERT_GT(expected.cwiseAbs().maxCoeff(), 1.0);  // a real step, not a rounding
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(out.tau_stiffness_Nm[i], expected[i], 1e-9) << "joint " << i + 1;
  EXPECT_FALSE(out.reanchored);
  EXPECT_LT(out.incremental_difference_Nm, 1e-9);
}

// set_equilibrium does not re-anchor: capture_equilibrium would zero τc at
// the new x0, set_equilibrium keeps the law's state and only moves x0.
TEST(ControllerSetEquilibrium, DiffersFromCaptureWhichReanchors) {
  const RobotModel model = test::make_paper_4link();
  Controller a(model, stiffness_only(model)), b(model, stiffness_only(model));
  JointVector q0(4), q1(4);
  q0 << 0.3, 0.5, -0.4, 0.6;
  q1 << 0.31, 0.49, -0.38, 0.6;
  a.capture_equilibrium(q0);
  b.capture_equilibrium(q0);
  a.step(at(q0));
  b.step(at(q0));
  const EquilibriumPose x0 = a.equilibrium();
  a.set_equilibrium(x0);   // same x0: nothing changes
  b.capture_equilibrium(q1);  // x0 := x(q1): the deviation is gone
  const ControllerOutput& out_a = a.step(at(q1));
  const double a_norm = out_a.tau_stiffness_Nm.norm();
  const ControllerOutput& out_b = b.step(at(q1));
  EXPECT_GT(a_norm, 0.1);                                   // pulled back toward x(q0)
  EXPECT_LT(out_b.tau_stiffness_Nm.norm(), 1e-12);          // at its x0
}

// load_urdf_model with defaults: the root-to-leaf chain of the file, 7 joints
// for the LWR, tool at the flange; forward kinematics agrees with KDL.
TEST(LoadUrdfModel, DefaultChainMatchesKdl) {
  const RobotModel model = load_urdf_model(kLwrUrdf);
  ASSERT_EQ(model.dof(), 7);
  EXPECT_EQ(model.task, TaskSpace::kPose6D);
  KDL::Tree tree;
  ASSERT_TRUE(kdl_parser::treeFromFile(kLwrUrdf, tree));
  KDL::Chain chain;
  ASSERT_TRUE(tree.getChain("lwr_base", "lwr_flange", chain));
  KDL::ChainFkSolverPos_recursive fk(chain);
  JointVector q(7);
  q << 0.2, -0.4, 0.6, 1.1, -0.3, 0.7, 0.1;
  KDL::JntArray qk(7);
  for (int i = 0; i < 7; ++i) qk(static_cast<unsigned>(i)) = q[i];
  KDL::Frame frame;
  ASSERT_GE(fk.JntToCart(qk, frame), 0);
  Workspace ws(model);
  forward_kinematics(model, q, ws);
  for (int r = 0; r < 3; ++r) EXPECT_NEAR(ws.X_W_tool.translation()[r], frame.p(static_cast<unsigned>(r)), 1e-9);
}

// tip_link cuts the chain; X_tip_tool moves the tool point by R_tip · offset.
TEST(LoadUrdfModel, TipLinkAndToolOffset) {
  UrdfChainOptions shorter;
  shorter.tip_link = "lwr_link_4";
  EXPECT_EQ(load_urdf_model(kLwrUrdf, shorter).dof(), 4);

  UrdfChainOptions tool;
  tool.X_tip_tool.translation() = Eigen::Vector3d(0.0, 0.0, 0.1);
  const RobotModel plain = load_urdf_model(kLwrUrdf);
  const RobotModel with_tool = load_urdf_model(kLwrUrdf, tool);
  JointVector q(7);
  q << 0.5, 0.3, -0.2, -1.0, 0.4, 0.9, -0.6;
  Workspace a(plain), b(with_tool);
  forward_kinematics(plain, q, a);
  forward_kinematics(with_tool, q, b);
  const Eigen::Vector3d expected = a.X_W_tool.translation() + a.X_W_tool.linear() * Eigen::Vector3d(0.0, 0.0, 0.1);
  EXPECT_TRUE(b.X_W_tool.translation().isApprox(expected, 1e-12));
}

// Limit overrides replace the URDF's <limit>; a wrong count is refused naming the file.
TEST(LoadUrdfModel, LimitOverridesAndTheirCount) {
  UrdfChainOptions o;
  o.torque_limits_Nm = std::vector<double>{90, 80, 70, 60, 50, 40, 30};
  const RobotModel model = load_urdf_model(kLwrUrdf, o);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(model.joints[static_cast<std::size_t>(i)].limits.torque_max_Nm, 90.0 - 10.0 * i);
  o.torque_limits_Nm = std::vector<double>{1, 2, 3};
  try {
    load_urdf_model(kLwrUrdf, o);
    FAIL() << "3 torque limits for 7 joints were accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("kuka_lwr4.urdf"), std::string::npos) << e.what();
  }
}

// A missing file and an unknown tip link are errors that name the file.
TEST(LoadUrdfModel, BadInputNamesTheFile) {
  try {
    load_urdf_model("/nonexistent/robot.urdf");
    FAIL() << "a missing file loaded";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.urdf"), std::string::npos) << e.what();
  }
  UrdfChainOptions o;
  o.tip_link = "no_such_link";
  try {
    load_urdf_model(kLwrUrdf, o);
    FAIL() << "an unknown tip link loaded";
  } catch (const std::exception& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("kuka_lwr4.urdf"), std::string::npos) << what;
    EXPECT_NE(what.find("no_such_link"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace stiffrt::core
