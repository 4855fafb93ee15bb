// Our URDF loader + kinematics/dynamics against orocos-KDL reading the same
// file through kdl_parser: FK, J, M, g (and C q̇) agree to 1e-9 at many seeded
// random poses. KDL's Jacobian (ChainJntToJacSolver) is referred to the tip
// frame's origin and expressed in the base frame, rows [v; ω] — our 6-D task
// Jacobian in the world frame at the tool point, since X_W_base = identity.
#include <gtest/gtest.h>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <random>
#include <string>

#include "stiffrt/core/model/dynamics.hpp"
#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/model/model_loader.hpp"

namespace {

using namespace stiffrt::core;

constexpr double kTol = 1e-9;
constexpr int kPoses = 200;

struct KdlReference {
  KDL::Chain chain;
  explicit KdlReference(const std::string& urdf, const std::string& base, const std::string& tip) {
    KDL::Tree tree;
    if (!kdl_parser::treeFromFile(urdf, tree)) throw std::runtime_error("kdl_parser failed on " + urdf);
    if (!tree.getChain(base, tip, chain)) throw std::runtime_error("KDL getChain failed");
  }
};

// `model_file` is the URDF itself or a model YAML naming it; `choice` is
// handed to our loader (the --base/--tip path), KDL always gets base/tip.
void compare_with_kdl(const std::string& model_file, const std::string& urdf, const std::string& base,
                      const std::string& tip, unsigned seed, const ChainChoice& choice = {}) {
  const RobotModel model = load_robot_model(model_file, choice);
  ASSERT_NE(model.task, TaskSpace::kPlanarXY);
  const int m = model.task_dim();  // 6, or 3: the translational rows of KDL's Jacobian
  ASSERT_TRUE(model.X_W_base.isApprox(Eigen::Isometry3d::Identity()));
  const KdlReference ref(urdf, base, tip);
  const int n = model.dof();
  ASSERT_EQ(static_cast<int>(ref.chain.getNrOfJoints()), n);

  KDL::ChainFkSolverPos_recursive fk(ref.chain);
  KDL::ChainJntToJacSolver jac(ref.chain);
  KDL::ChainDynParam dyn(ref.chain, KDL::Vector(model.gravity_W.x(), model.gravity_W.y(), model.gravity_W.z()));
  Workspace ws(model);

  std::mt19937 rng(seed);
  for (int pose = 0; pose < kPoses; ++pose) {
    JointVector q(n), qd(n);
    KDL::JntArray kq(n), kqd(n);
    for (int i = 0; i < n; ++i) {
      const JointLimits& lim = model.joints[i].limits;
      const double lo = std::max(lim.position_min, -M_PI), hi = std::min(lim.position_max, M_PI);
      q[i] = kq(i) = std::uniform_real_distribution<double>(lo, hi)(rng);
      qd[i] = kqd(i) = std::uniform_real_distribution<double>(-2.0, 2.0)(rng);
    }
    SCOPED_TRACE("pose " + std::to_string(pose));

    forward_kinematics(model, q, ws);
    task_jacobian(model, ws);
    mass_matrix(model, q, ws);
    gravity_torque(model, q, ws);
    coriolis_torque(model, q, qd, ws);

    KDL::Frame F;
    ASSERT_GE(fk.JntToCart(kq, F), 0);
    for (int r = 0; r < 3; ++r) {
      EXPECT_NEAR(ws.X_W_tool.translation()[r], F.p(r), kTol);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(ws.X_W_tool.linear()(r, c), F.M(r, c), kTol);
    }
    KDL::Jacobian kJ(n);
    ASSERT_GE(jac.JntToJac(kq, kJ), 0);
    KDL::JntSpaceInertiaMatrix kM(n);
    ASSERT_GE(dyn.JntToMass(kq, kM), 0);
    KDL::JntArray kg(n), kc(n);
    ASSERT_GE(dyn.JntToGravity(kq, kg), 0);
    ASSERT_GE(dyn.JntToCoriolis(kq, kqd, kc), 0);
    EXPECT_LE((ws.J - kJ.data.topRows(m)).cwiseAbs().maxCoeff(), kTol) << "ours\n" << ws.J << "\nKDL\n" << kJ.data;
    EXPECT_LE((ws.M - kM.data).cwiseAbs().maxCoeff(), kTol) << "ours\n" << ws.M << "\nKDL\n" << kM.data;
    EXPECT_LE((ws.g - kg.data).cwiseAbs().maxCoeff(), kTol) << "ours " << ws.g.transpose() << "\nKDL  " << kg.data.transpose();
    EXPECT_LE((ws.c - kc.data).cwiseAbs().maxCoeff(), kTol) << "ours " << ws.c.transpose() << "\nKDL  " << kc.data.transpose();
    if (::testing::Test::HasFailure()) return;  // one pose's report is enough
  }
}

// Property: the shipped LWR 4 model equals KDL's reading of the same URDF.
TEST(KdlUrdf, KukaLwr4MatchesKdl) {
  compare_with_kdl(STIFFRT_CONFIG_DIR "/robots/kuka_lwr4.urdf", STIFFRT_CONFIG_DIR "/robots/kuka_lwr4.urdf", "lwr_base",
                   "lwr_flange", 20261212u);
}

// Property: merging fixed joints (rotated origins mid-chain and at the tool),
// lumping their inertias, prismatic and continuous joints and tilted axes all
// reproduce KDL, which keeps the fixed segments as they are.
TEST(KdlUrdf, FixedJointsPrismaticAndTiltedAxesMatchKdl) {
  compare_with_kdl(STIFFRT_TEST_DATA_DIR "/fixed_mid_chain.urdf", STIFFRT_TEST_DATA_DIR "/fixed_mid_chain.urdf", "base",
                   "tool", 7u);
}

struct ShippedArm {
  const char* name;  // config/robots/<name>.yaml and .urdf
  const char* base;
  const char* tip;
  int dof;
};

void PrintTo(const ShippedArm& a, std::ostream* os) { *os << a.name; }

class ShippedArmVsKdl : public ::testing::TestWithParam<ShippedArm> {};

// Property: each ready arm model (its YAML, which picks the chain of a
// branching URDF with zero-mass frames, a lumped gripper body and ignored
// fingers) gives KDL's FK, J, M, g and C q̇ along the same base → tip chain.
TEST_P(ShippedArmVsKdl, ModelYamlMatchesKdl) {
  const ShippedArm& a = GetParam();
  const std::string dir = STIFFRT_CONFIG_DIR "/robots/";
  EXPECT_EQ(load_robot_model(dir + a.name + ".yaml").dof(), a.dof);
  compare_with_kdl(dir + a.name + ".yaml", dir + a.name + ".urdf", a.base, a.tip, 11u);
}

// Property: the bare URDF with the chain given from outside (what --base/--tip
// and robot.base_link/tip_link hand the loader) matches KDL too.
TEST_P(ShippedArmVsKdl, BareUrdfWithBaseAndTipMatchesKdl) {
  const ShippedArm& a = GetParam();
  const std::string urdf = STIFFRT_CONFIG_DIR "/robots/" + std::string(a.name) + ".urdf";
  ChainChoice c;
  c.base_link = a.base;
  c.tip_link = a.tip;
  compare_with_kdl(urdf, urdf, a.base, a.tip, 12u, c);
}

INSTANTIATE_TEST_SUITE_P(Arms, ShippedArmVsKdl,
                         ::testing::Values(ShippedArm{"franka_panda", "panda_link0", "panda_hand_tcp", 7},
                                           ShippedArm{"kuka_iiwa14", "iiwa_link_0", "iiwa_tcp", 7},
                                           ShippedArm{"kinova_gen3", "base_link", "gen3_tcp", 7},
                                           ShippedArm{"ur5e", "base_link", "ur5e_tcp", 6}),
                         [](const ::testing::TestParamInfo<ShippedArm>& info) { return std::string(info.param.name); });

}  // namespace
