// The URDF layouts published arm descriptions use, each in a small
// hand-written file: zero-mass frame links, branching trees with the chain
// chosen by base/tip, mimic joints, foreign elements, missing effort limits
// and bad inertias. Expected values are worked by hand from the files.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/model/model_loader.hpp"
#include "stiffrt/core/model/workspace.hpp"

namespace {

using namespace stiffrt::core;

const std::string kData = STIFFRT_TEST_DATA_DIR "/";

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ModelError& e) {
    return e.what();
  }
  return "(no error)";
}

void expect_contains(const std::string& msg, const std::vector<std::string>& parts) {
  for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "want '" << p << "' in: " << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
}

// Property: a flange with mass 0 and zero inertia and a TCP without
// <inertial> are frames: the chain has the two moving joints, link 2 keeps
// its 2 kg, and the tool frame is flange ∘ TCP: 0.25 m along x, then 0.1 m
// along z, turned +90° about y (its z axis along link 2's x).
TEST(UrdfLayouts, ZeroMassFrameLinksAreFrames) {
  const RobotModel m = load_robot_model(kData + "frame_links.urdf");
  ASSERT_EQ(m.dof(), 2);
  EXPECT_EQ(m.links[1].mass_kg, 2.0);
  EXPECT_TRUE(m.links[1].com_m.isApprox(Eigen::Vector3d(0.1, 0, 0)));
  EXPECT_TRUE(m.X_last_tool.translation().isApprox(Eigen::Vector3d(0.25, 0, 0.1)));
  EXPECT_TRUE((m.X_last_tool.linear() * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitX()));
  // At q = 0 the tool is at z = 0.3 + 0.2 (joints) + 0.1 and x = 0.25.
  Workspace ws(m);
  JointVector q = JointVector::Zero(2);
  forward_kinematics(m, q, ws);
  EXPECT_TRUE(ws.X_W_tool.translation().isApprox(Eigen::Vector3d(0.25, 0, 0.6), 1e-15));
}

// Property: the foreign dialects (drake: attributes and elements, <gazebo>,
// <transmission>, <ros2_control>, meshes, safety_controller) change nothing:
// the dressed file gives the plain file's model exactly.
TEST(UrdfLayouts, ForeignElementsAndMeshesAreIgnored) {
  const RobotModel a = load_robot_model(kData + "frame_links.urdf");
  const RobotModel b = load_robot_model(kData + "foreign_elements.urdf");
  ASSERT_EQ(a.dof(), b.dof());
  for (int i = 0; i < a.dof(); ++i) {
    EXPECT_TRUE(a.joints[i].X_parent_joint.isApprox(b.joints[i].X_parent_joint, 0.0));
    EXPECT_EQ(a.joints[i].axis, b.joints[i].axis);
    EXPECT_EQ(a.joints[i].limits.torque_max_Nm, b.joints[i].limits.torque_max_Nm);
    EXPECT_EQ(a.links[i].mass_kg, b.links[i].mass_kg);
    EXPECT_EQ(a.links[i].inertia_com_kgm2, b.links[i].inertia_com_kgm2);
  }
  EXPECT_TRUE(a.X_last_tool.isApprox(b.X_last_tool, 0.0));
}

// Property: a tree with three leaves below the base (two fingers, a TCP) and
// no tip: the error lists every candidate leaf and names the flag and keys
// that pick one.
TEST(UrdfLayouts, AmbiguousTipListsLeavesAndNamesTheFlag) {
  const std::string msg = error_of([] { (void)load_robot_model(kData + "gripper_tree.urdf"); });
  expect_contains(msg, {"gripper_tree.urdf", "link 'world'", "'finger_left'", "'finger_right'", "'tcp'", "--tip LINK",
                        "robot.tip_link", "tip_link:"});
}

// Property: --tip tcp picks the arm: two joints, the mimic finger and the
// other finger's prismatic joint off the chain are ignored (not lumped), the
// hand (fixed) is lumped into link 2: 1 + 0.5 kg, COM (1·0.1 + 0.5·0.32)/1.5.
TEST(UrdfLayouts, TipChoosesTheArmAndIgnoresFingersAndMimic) {
  ChainChoice c;
  c.tip_link = "tcp";
  const RobotModel m = load_robot_model(kData + "gripper_tree.urdf", c);
  ASSERT_EQ(m.dof(), 2);
  EXPECT_EQ(m.joints[0].name, "j1");
  EXPECT_EQ(m.joints[1].name, "j2");
  EXPECT_DOUBLE_EQ(m.links[1].mass_kg, 1.5);
  EXPECT_NEAR(m.links[1].com_m.z(), (0.1 + 0.5 * 0.32) / 1.5, 1e-15);
  EXPECT_TRUE(m.X_last_tool.translation().isApprox(Eigen::Vector3d(0, 0, 0.4)));
  EXPECT_EQ(m.joints[1].limits.torque_max_Nm, 8.0);
}

// Property: --tip finger_left makes the finger's prismatic joint the third
// chain joint; --base link_1 starts the chain below j1 (one revolute joint
// left plus the finger).
TEST(UrdfLayouts, BaseAndTipCutAnyChainOfTheTree) {
  ChainChoice c;
  c.tip_link = "finger_left";
  const RobotModel m = load_robot_model(kData + "gripper_tree.urdf", c);
  ASSERT_EQ(m.dof(), 3);
  EXPECT_EQ(m.joints[2].type, JointType::kPrismatic);
  EXPECT_EQ(m.joints[2].limits.torque_max_Nm, 20.0);
  c.base_link = "link_1";
  const RobotModel s = load_robot_model(kData + "gripper_tree.urdf", c);
  ASSERT_EQ(s.dof(), 2);
  EXPECT_EQ(s.joints[0].name, "j2");
  // An unknown tip names the leaves there are.
  c.tip_link = "thumb";
  expect_contains(error_of([&] { (void)load_robot_model(kData + "gripper_tree.urdf", c); }),
                  {"link 'thumb'", "does not exist", "'finger_left'", "'tcp'"});
  // A tip not below the base.
  c.base_link = "hand";
  c.tip_link = "link_1";
  expect_contains(error_of([&] { (void)load_robot_model(kData + "gripper_tree.urdf", c); }),
                  {"link 'link_1'", "not below base link 'hand'"});
}

// Property: a choice from outside wins over the model YAML's own tip_link,
// and a chain YAML (no links) refuses a choice, naming where it came from.
TEST(UrdfLayouts, OutsideChoiceOverridesYamlAndChainYamlRefusesIt) {
  ChainChoice c;
  c.tip_link = "tcp";
  c.tip_origin = "--tip";
  const RobotModel m = load_robot_model(kData + "mimic_in_chain.yaml", c);  // the YAML says finger_right
  EXPECT_EQ(m.dof(), 2);
  c.tip_link = "link_3";
  expect_contains(error_of([&] { (void)load_robot_model(STIFFRT_CONFIG_DIR "/robots/paper_2link.yaml", c); }),
                  {"paper_2link.yaml", "--tip", "'link_3'", "planar chain", "URDF"});
}

// Property: the chain through the mimic finger is refused, naming the mimic
// joint and the joint it follows.
TEST(UrdfLayouts, ChainThroughAMimicJointIsRefused) {
  expect_contains(error_of([] { (void)load_robot_model(kData + "mimic_in_chain.yaml"); }),
                  {"mimic_in_chain.yaml", "joint 'j_finger_right'", "<mimic>", "'j_finger_left'"});
}

// Property: a <limit> without effort names the joint and the YAML key that
// gives it; with that key the model loads with the YAML's limits.
TEST(UrdfLayouts, MissingEffortNamesJointAndTorqueLimitsKey) {
  expect_contains(error_of([] { (void)load_robot_model(kData + "missing_effort.urdf"); }),
                  {"missing_effort.urdf", "joint 'j2'", "no effort", "torque_limits_Nm"});
  const RobotModel m = load_robot_model(kData + "missing_effort_override.yaml");
  ASSERT_EQ(m.dof(), 2);
  EXPECT_EQ(m.joints[0].limits.torque_max_Nm, 12.0);
  EXPECT_EQ(m.joints[1].limits.torque_max_Nm, 7.0);
  EXPECT_EQ(m.joints[1].limits.position_max, 2.0);
  expect_contains(error_of([] { (void)load_robot_model(kData + "revolute_no_limit.urdf"); }),
                  {"revolute_no_limit.urdf", "joint 'j_rev'", "no <limit", "torque_limits_Nm"});
}

// Property: physically impossible inertias are refused with the file, the
// link and the values: mass < 0, zero mass with an inertia, a tensor with a
// negative principal moment, one that breaks the triangle inequality.
TEST(UrdfLayouts, BadInertiasNameFileLinkAndValue) {
  expect_contains(error_of([] { (void)load_robot_model(kData + "negative_mass.urdf"); }),
                  {"negative_mass.urdf", "link 'link_1'", "-1.5", "must be >= 0"});
  expect_contains(error_of([] { (void)load_robot_model(kData + "zero_mass_fixed.urdf"); }),
                  {"zero_mass_fixed.urdf", "link 'sensor'", "value=\"0\"", "zero inertia"});
  expect_contains(error_of([] { (void)load_robot_model(kData + "inertia_not_psd.urdf"); }),
                  {"inertia_not_psd.urdf", "link 'link_1'", "ixy=\"0.03\"", "not positive semi-definite", "-0.01"});
  expect_contains(error_of([] { (void)load_robot_model(kData + "inertia_triangle.urdf"); }),
                  {"inertia_triangle.urdf", "link 'link_1'", "izz=\"0.05\"", "triangle inequality"});
}

// Property: a model built in code with a non-symmetric inertia is refused by
// validate() naming the link (file formats store six values, so only code
// can make one).
TEST(UrdfLayouts, NonSymmetricInertiaIsRefused) {
  RobotModel m = load_robot_model(kData + "frame_links.urdf");
  m.links[0].inertia_com_kgm2(0, 1) = 0.001;
  expect_contains(error_of([&] { m.validate(); }), {"frame_links.urdf", "link 1 'link_1'", "symmetric"});
}

}  // namespace
