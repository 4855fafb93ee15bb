// Model loading: the shipped configs load with the numbers their sources give,
// the YAML and URDF paths agree with each other, and every malformed file
// gives a ModelError naming the file, the element and the value.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <random>

#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/model/model_loader.hpp"

namespace {

using stiffrt::core::JointType;
using stiffrt::core::load_robot_model;
using stiffrt::core::ModelError;
using stiffrt::core::parse_yaml_model;
using stiffrt::core::RobotModel;
using stiffrt::core::TaskSpace;

const std::string kConfig = STIFFRT_CONFIG_DIR "/robots/";
const std::string kData = STIFFRT_TEST_DATA_DIR "/";

// Property: the paper's Fig. 1 arm has two revolute z joints 0.14 m apart, the tool
// 0.12 m past joint 2, |τ| ≤ (3, 2) N·m and a planar x-y task with horizontal gravity.
TEST(ModelLoader, Paper2LinkMatchesFig1) {
  const RobotModel m = load_robot_model(kConfig + "paper_2link.yaml");
  ASSERT_EQ(m.dof(), 2);
  EXPECT_EQ(m.task, TaskSpace::kPlanarXY);
  EXPECT_EQ(m.task_dim(), 2);
  EXPECT_DOUBLE_EQ(m.torque_limits()[0], 3.0);
  EXPECT_DOUBLE_EQ(m.torque_limits()[1], 2.0);
  EXPECT_TRUE(m.joints[0].X_parent_joint.isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_TRUE(m.joints[1].X_parent_joint.translation().isApprox(Eigen::Vector3d(0.14, 0, 0)));
  EXPECT_TRUE(m.X_last_tool.translation().isApprox(Eigen::Vector3d(0.12, 0, 0)));
  for (const auto& j : m.joints) {
    EXPECT_EQ(j.type, JointType::kRevolute);
    EXPECT_TRUE(j.axis.isApprox(Eigen::Vector3d::UnitZ()));
  }
  // Gravity parallel to every joint axis: a horizontal arm.
  EXPECT_NEAR(m.gravity_W.cross(Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-15);
  EXPECT_EQ(m.source, kConfig + "paper_2link.yaml");
}

// Property: the Sec. V-A arm: four 0.2 m links, |τ| ≤ (5, 4, 3, 2) N·m, planar x-y.
TEST(ModelLoader, Paper4LinkMatchesSecVA) {
  const RobotModel m = load_robot_model(kConfig + "paper_4link.yaml");
  ASSERT_EQ(m.dof(), 4);
  EXPECT_EQ(m.task, TaskSpace::kPlanarXY);
  const double tau[] = {5, 4, 3, 2};
  for (int i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(m.joints[i].limits.torque_max_Nm, tau[i]);
    if (i > 0) {
      EXPECT_TRUE(m.joints[i].X_parent_joint.translation().isApprox(Eigen::Vector3d(0.2, 0, 0)));
    }
  }
  EXPECT_TRUE(m.X_last_tool.translation().isApprox(Eigen::Vector3d(0.2, 0, 0)));
}

// Property: the LWR 4 URDF: 7 revolute joints (the fixed flange joint merged),
// data-sheet torque limits, 0.31/0.40/0.39/0.078 m segments, 6-D task.
TEST(ModelLoader, KukaLwr4UrdfMatchesDataSheet) {
  const RobotModel m = load_robot_model(kConfig + "kuka_lwr4.urdf");
  ASSERT_EQ(m.dof(), 7);
  EXPECT_EQ(m.task, TaskSpace::kPose6D);
  EXPECT_EQ(m.name, "kuka_lwr4");
  const double tau[] = {176, 176, 100, 100, 100, 38, 38};
  for (int i = 0; i < 7; ++i) EXPECT_DOUBLE_EQ(m.joints[i].limits.torque_max_Nm, tau[i]) << "joint " << i + 1;
  const double z = [&] {
    double s = 0;
    for (int i = 0; i < 2; ++i) s += m.joints[i].X_parent_joint.translation().z();
    return s;
  }();
  EXPECT_NEAR(z, 0.31, 1e-12);
  EXPECT_NEAR(m.joints[2].X_parent_joint.translation().z() + m.joints[3].X_parent_joint.translation().z(), 0.40, 1e-12);
  EXPECT_NEAR(m.joints[4].X_parent_joint.translation().z() + m.joints[5].X_parent_joint.translation().z(), 0.39, 1e-12);
  EXPECT_TRUE(m.X_last_tool.translation().isApprox(Eigen::Vector3d(0, 0, 0.078)));
  EXPECT_NEAR(m.joints[1].limits.velocity_max, 110.0 * M_PI / 180.0, 1e-4);
  EXPECT_NEAR(m.joints[1].limits.position_max, 120.0 * M_PI / 180.0, 1e-4);
  EXPECT_TRUE(m.joints[3].axis.isApprox(-Eigen::Vector3d::UnitY()));
}

// Property: the fixed flange is lumped into link 7 by the parallel-axis theorem:
// link 7 (0.3 kg, COM z = 0.03) + flange (0.1 kg at z = 0.078 + 0.005).
TEST(ModelLoader, FixedJointInertiaIsLumpedWithParallelAxisTheorem) {
  const RobotModel m = load_robot_model(kConfig + "kuka_lwr4.urdf");
  const auto& l7 = m.links[6];
  const double m7 = 0.3, mf = 0.1, z7 = 0.03, zf = 0.083;
  const double zc = (m7 * z7 + mf * zf) / (m7 + mf);
  EXPECT_NEAR(l7.mass_kg, 0.4, 1e-15);
  EXPECT_TRUE(l7.com_m.isApprox(Eigen::Vector3d(0, 0, zc)));
  // Cylinder of link 7: ixx = m(3r² + L²)/12 with r = 0.04, L = 0.06 (as written in the file, 6 digits).
  const double ixx7 = 0.00021, izz7 = 0.00024;
  const double ixx = ixx7 + m7 * (z7 - zc) * (z7 - zc) + 5e-5 + mf * (zf - zc) * (zf - zc);
  EXPECT_NEAR(l7.inertia_com_kgm2(0, 0), ixx, 1e-12);
  EXPECT_NEAR(l7.inertia_com_kgm2(1, 1), ixx, 1e-12);
  EXPECT_NEAR(l7.inertia_com_kgm2(2, 2), izz7 + 8e-5, 1e-12);  // offsets along z add nothing about z
  EXPECT_NEAR(l7.inertia_com_kgm2(0, 1), 0.0, 1e-15);
}

// Property: the YAML that names the URDF gives the same chain as the bare URDF.
TEST(ModelLoader, YamlNamingTheUrdfEqualsTheUrdf) {
  const RobotModel a = load_robot_model(kConfig + "kuka_lwr4.urdf");
  const RobotModel b = load_robot_model(kConfig + "kuka_lwr4.yaml");
  ASSERT_EQ(a.dof(), b.dof());
  EXPECT_EQ(b.task, TaskSpace::kPose6D);
  for (int i = 0; i < a.dof(); ++i) {
    EXPECT_TRUE(a.joints[i].X_parent_joint.isApprox(b.joints[i].X_parent_joint));
    EXPECT_EQ(a.links[i].mass_kg, b.links[i].mass_kg);
  }
  EXPECT_TRUE(a.X_last_tool.isApprox(b.X_last_tool));
}

// Property: a branching URDF loads when the YAML names the tip; overrides replace limits.
TEST(ModelLoader, ExplicitTipSelectsOneBranch) {
  const RobotModel m = load_robot_model(kData + "branch_tip_ok.yaml");
  ASSERT_EQ(m.dof(), 2);
  EXPECT_EQ(m.joints[0].name, "j_left");
  EXPECT_EQ(m.joints[1].name, "j_left_2");
  EXPECT_EQ(m.task, TaskSpace::kPosition3D);
}

// Property: a camera hung off link 4 by a fixed joint (not on the chain to the
// tip) adds its mass to link 4 by the parallel-axis theorem; nothing else changes.
TEST(ModelLoader, OffChainFixedLinkIsLumpedIntoItsMovingLink) {
  const RobotModel a = load_robot_model(kData + "fixed_mid_chain.urdf");
  const RobotModel b = load_robot_model(kData + "fixed_branch_camera.yaml");
  ASSERT_EQ(a.dof(), 5);
  ASSERT_EQ(b.dof(), 5);
  const double mc = 0.1;
  const Eigen::Vector3d pc(0, 0.05, 0);
  const auto& la = a.links[3];
  const double m = la.mass_kg + mc;
  const Eigen::Vector3d c = (la.mass_kg * la.com_m + mc * pc) / m;
  auto shift = [](double mass, const Eigen::Vector3d& d) {
    return Eigen::Matrix3d(mass * (d.dot(d) * Eigen::Matrix3d::Identity() - d * d.transpose()));
  };
  const Eigen::Matrix3d I = la.inertia_com_kgm2 + shift(la.mass_kg, la.com_m - c) + 1e-4 * Eigen::Matrix3d::Identity() +
                            shift(mc, pc - c);
  EXPECT_NEAR(b.links[3].mass_kg, m, 1e-15);
  EXPECT_TRUE(b.links[3].com_m.isApprox(c, 1e-12));
  EXPECT_TRUE(b.links[3].inertia_com_kgm2.isApprox(I, 1e-12));
  for (int k : {0, 1, 2, 4}) EXPECT_EQ(a.links[k].mass_kg, b.links[k].mass_kg) << k;
  EXPECT_TRUE(a.X_last_tool.isApprox(b.X_last_tool));
}

// Property: the planar configs' FK is the closed form x = Σ L_k cos(q_1 + … + q_k),
// y = Σ L_k sin(…), and the tool frame's x axis points along the last link.
TEST(ModelLoader, PlanarConfigsFollowClosedFormFk) {
  struct Arm {
    const char* file;
    std::vector<double> lengths;
  };
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  for (const Arm& arm : {Arm{"paper_2link.yaml", {0.14, 0.12}}, Arm{"paper_4link.yaml", {0.2, 0.2, 0.2, 0.2}}}) {
    const RobotModel m = load_robot_model(kConfig + arm.file);
    stiffrt::core::Workspace ws(m);
    for (int pose = 0; pose < 50; ++pose) {
      stiffrt::core::JointVector q(m.dof());
      for (int i = 0; i < m.dof(); ++i) q[i] = u(rng);
      stiffrt::core::forward_kinematics(m, q, ws);
      double x = 0, y = 0, phi = 0;
      for (int i = 0; i < m.dof(); ++i) {
        phi += q[i];
        x += arm.lengths[i] * std::cos(phi);
        y += arm.lengths[i] * std::sin(phi);
      }
      ASSERT_EQ(ws.x.size(), 2);
      EXPECT_NEAR(ws.x[0], x, 1e-12) << arm.file;
      EXPECT_NEAR(ws.x[1], y, 1e-12) << arm.file;
      EXPECT_NEAR(ws.X_W_tool.translation().z(), 0.0, 1e-12);
      EXPECT_TRUE((ws.X_W_tool.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d(std::cos(phi), std::sin(phi), 0)));
    }
  }
}

// Property: a DH chain with a twist matches the DH product of its own table:
// frame n = Π Rz(θ_i + q_i) Tz(d_i) Tx(a_i) Rx(α_i), computed here by hand.
TEST(ModelLoader, DhChainFkEqualsDhProduct) {
  const std::string dh = R"(kinematics: dh
task: pose_6d
gravity_mps2: [0, 0, -9.81]
joints:
  - {name: j1, d_m: 0.3, alpha_rad: 1.5707963267948966, theta_rad: 0.1, torque_limit_Nm: 1, link: {mass_kg: 1, com_m: [0, 0, 0], inertia_kgm2: [1e-2, 1e-2, 1e-2, 0, 0, 0]}}
  - {name: j2, a_m: 0.4, alpha_rad: -0.7, d_m: 0.05, torque_limit_Nm: 1, link: {mass_kg: 1, com_m: [0, 0, 0], inertia_kgm2: [1e-2, 1e-2, 1e-2, 0, 0, 0]}}
  - {name: j3, type: prismatic, a_m: 0.1, theta_rad: 0.4, d_m: 0.2, alpha_rad: 0.3, torque_limit_Nm: 1, link: {mass_kg: 1, com_m: [0, 0, 0], inertia_kgm2: [1e-2, 1e-2, 1e-2, 0, 0, 0]}}
)";
  const RobotModel m = parse_yaml_model(dh, "dh.yaml");
  struct Row {
    double a, alpha, d, theta;
    bool prismatic;
  };
  const Row rows[] = {{0, M_PI / 2, 0.3, 0.1, false}, {0.4, -0.7, 0.05, 0, false}, {0.1, 0.3, 0.2, 0.4, true}};
  stiffrt::core::Workspace ws(m);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int pose = 0; pose < 20; ++pose) {
    stiffrt::core::JointVector q(3);
    for (int i = 0; i < 3; ++i) q[i] = u(rng);
    stiffrt::core::forward_kinematics(m, q, ws);
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    for (int i = 0; i < 3; ++i) {
      const Row& r = rows[i];
      const double theta = r.theta + (r.prismatic ? 0.0 : q[i]);
      const double d = r.d + (r.prismatic ? q[i] : 0.0);
      X = X * Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()) * Eigen::Translation3d(0, 0, d) *
          Eigen::Translation3d(r.a, 0, 0) * Eigen::AngleAxisd(r.alpha, Eigen::Vector3d::UnitX());
    }
    EXPECT_TRUE(ws.X_W_tool.isApprox(X, 1e-12)) << ws.X_W_tool.matrix() << "\n" << X.matrix();
  }
}

constexpr const char* kPlanarHead = R"(kinematics: planar
task: planar_xy
gravity_mps2: [0, 0, 0]
joints:
)";

// Property: a standard-DH chain with α = d = θ = 0 is the planar chain with
// length a, and an inertia given in DH frame i (at the distal end) arrives in
// the joint's link frame shifted by a along x.
TEST(ModelLoader, DhChainEqualsPlanarChain) {
  const std::string dh = R"(kinematics: dh
task: planar_xy
gravity_mps2: [0, 0, 0]
joints:
  - {name: j1, a_m: 0.3, torque_limit_Nm: 1, link: {mass_kg: 1, com_m: [-0.15, 0, 0], inertia_kgm2: [1e-4, 1e-2, 1e-2, 0, 0, 0]}}
  - {name: j2, a_m: 0.2, alpha_rad: 0, torque_limit_Nm: 1, link: {mass_kg: 1, com_m: [-0.1, 0, 0], inertia_kgm2: [1e-4, 1e-2, 1e-2, 0, 0, 0]}}
)";
  const std::string planar = std::string(kPlanarHead) + R"(
  - {name: j1, length_m: 0.3, torque_limit_Nm: 1, link: {mass_kg: 1, com_m: [0.15, 0, 0], inertia_kgm2: [1e-4, 1e-2, 1e-2, 0, 0, 0]}}
  - {name: j2, length_m: 0.2, torque_limit_Nm: 1, link: {mass_kg: 1, com_m: [0.1, 0, 0], inertia_kgm2: [1e-4, 1e-2, 1e-2, 0, 0, 0]}}
)";
  const RobotModel a = parse_yaml_model(dh, "dh.yaml");
  const RobotModel b = parse_yaml_model(planar, "planar.yaml");
  ASSERT_EQ(a.dof(), 2);
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(a.joints[i].X_parent_joint.isApprox(b.joints[i].X_parent_joint)) << i;
    EXPECT_TRUE(a.links[i].com_m.isApprox(b.links[i].com_m)) << i;
    EXPECT_TRUE(a.links[i].inertia_com_kgm2.isApprox(b.links[i].inertia_com_kgm2)) << i;
  }
  EXPECT_TRUE(a.X_last_tool.isApprox(b.X_last_tool));
}

// Property: DH α turns the next joint's axis: α = π/2 makes joint 2 turn about
// the (negative) y axis of link 1's frame, and d lifts the next joint along z.
TEST(ModelLoader, DhTwistAndOffsetPlaceTheNextJoint) {
  const std::string dh = R"(kinematics: dh
task: position_3d
gravity_mps2: [0, 0, -9.81]
joints:
  - {name: j1, d_m: 0.3, alpha_rad: 1.5707963267948966, torque_limit_Nm: 1, link: {mass_kg: 1, com_m: [0, 0, 0], inertia_kgm2: [1e-2, 1e-2, 1e-2, 0, 0, 0]}}
  - {name: j2, type: prismatic, theta_rad: 0.5, torque_limit_Nm: 1, link: {mass_kg: 1, com_m: [0, 0, 0], inertia_kgm2: [1e-2, 1e-2, 1e-2, 0, 0, 0]}}
)";
  const RobotModel m = parse_yaml_model(dh, "dh.yaml");
  const Eigen::Isometry3d& X = m.joints[1].X_parent_joint;
  EXPECT_TRUE(X.translation().isApprox(Eigen::Vector3d(0, 0, 0.3)));
  EXPECT_TRUE((X.linear() * Eigen::Vector3d::UnitZ()).isApprox(-Eigen::Vector3d::UnitY()));
  EXPECT_EQ(m.joints[1].type, JointType::kPrismatic);
}

// Property: from-string loaders name the source they were given.
TEST(ModelLoader, ErrorsNameTheGivenSource) {
  try {
    parse_yaml_model("kinematics: planar\n", "inline.yaml");
    FAIL() << "no error";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("inline.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'task'"), std::string::npos) << e.what();
  }
}

struct BadFile {
  const char* file;
  std::vector<std::string> expected;  // substrings of the message: element, value, what was expected
};

void PrintTo(const BadFile& bad, std::ostream* os) { *os << bad.file; }

class BadModelFile : public ::testing::TestWithParam<BadFile> {};

// Property: each malformed file throws ModelError whose text names the file,
// the element and the value.
TEST_P(BadModelFile, GivesAnErrorNamingFileElementAndValue) {
  const BadFile& bad = GetParam();
  const std::string path = kData + bad.file;
  try {
    (void)load_robot_model(path);
    FAIL() << path << " loaded without error";
  } catch (const ModelError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(bad.file), std::string::npos) << msg;
    for (const std::string& s : bad.expected) EXPECT_NE(msg.find(s), std::string::npos) << "want '" << s << "' in: " << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Files, BadModelFile,
    ::testing::Values(
        BadFile{"branch_no_tip.urdf", {"link 'base'", "branches", "'left'", "'right'", "tip"}},
        BadFile{"loop.urdf", {"link 'link_a'", "joint 'j1'", "joint 'j3'", "loop"}},
        BadFile{"loop_no_root.urdf", {"No root link", "loop"}},
        BadFile{"floating_joint.urdf", {"joint 'j_float'", "'floating'", "expected revolute"}},
        BadFile{"unknown_joint_type.urdf", {"j_ball", "ball", "not a valid URDF"}},
        BadFile{"planar_joint.urdf", {"joint 'j_planar'", "'planar'", "expected revolute"}},
        BadFile{"tip_missing.yaml", {"link 'hand'", "does not exist"}},
        BadFile{"missing_inertia.urdf", {"link 'link_2'", "joint 'j2'", "no <inertial>"}},
        BadFile{"negative_mass.urdf", {"link 'link_1'", "-1.5", "must be >= 0"}},
        BadFile{"zero_mass_fixed.urdf", {"link 'sensor'", "value=\"0\"", "zero inertia"}},
        BadFile{"zero_torque_limit.urdf", {"joint 'j2'", "effort=\"0\"", "must be > 0"}},
        BadFile{"negative_torque_limit.urdf", {"joint 'j1'", "effort=\"-5\"", "must be > 0"}},
        BadFile{"continuous_no_limit.urdf", {"joint 'j_cont'", "no <limit", "torque_limits_Nm"}},
        BadFile{"urdf_missing.yaml", {"urdf (line 2)", "no_such_robot.urdf", "cannot be opened"}},
        BadFile{"override_count.yaml", {"torque_limits_Nm", "3 values", "2 joints"}},
        BadFile{"unknown_key.yaml", {"joints[1].lenght_m (line 7)", "unknown key", "length_m"}},
        BadFile{"negative_torque.yaml", {"joints[2].torque_limit_Nm (line 12)", "-2", "must be > 0"}},
        BadFile{"zero_mass.yaml", {"joints[1].link.mass_kg", "value 0", "must be > 0"}},
        BadFile{"missing_link.yaml", {"joints[1]", "missing required key 'link'"}},
        BadFile{"not_a_number.yaml", {"joints[1].length_m (line 7)", "'long'", "not a finite number"}},
        BadFile{"bad_task.yaml", {"task (line 3)", "'planar_xz'", "planar_xy, position_3d or pose_6d"}},
        BadFile{"syntax_error.yaml", {"line", "not valid YAML"}},
        BadFile{"does_not_exist.yaml", {"cannot open", "file not found"}}),
    [](const ::testing::TestParamInfo<BadFile>& info) {
      std::string n = info.param.file;
      for (char& c : n) {
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      }
      return n;
    });

}  // namespace
