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

#include "stiffrt/core/dynamics.hpp"
#include "stiffrt/core/kinematics.hpp"
#include "stiffrt/core/model_loader.hpp"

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

void compare_with_kdl(const std::string& urdf, const std::string& base, const std::string& tip, unsigned seed) {
  const RobotModel model = load_robot_model(urdf);
  ASSERT_EQ(model.task, TaskSpace::kPose6D);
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
    EXPECT_LE((ws.J - kJ.data).cwiseAbs().maxCoeff(), kTol) << "ours\n" << ws.J << "\nKDL\n" << kJ.data;
    EXPECT_LE((ws.M - kM.data).cwiseAbs().maxCoeff(), kTol) << "ours\n" << ws.M << "\nKDL\n" << kM.data;
    EXPECT_LE((ws.g - kg.data).cwiseAbs().maxCoeff(), kTol) << "ours " << ws.g.transpose() << "\nKDL  " << kg.data.transpose();
    EXPECT_LE((ws.c - kc.data).cwiseAbs().maxCoeff(), kTol) << "ours " << ws.c.transpose() << "\nKDL  " << kc.data.transpose();
    if (::testing::Test::HasFailure()) return;  // one pose's report is enough
  }
}

// Property: the shipped LWR 4 model equals KDL's reading of the same URDF.
TEST(KdlUrdf, KukaLwr4MatchesKdl) {
  compare_with_kdl(STIFFRT_CONFIG_DIR "/robots/kuka_lwr4.urdf", "lwr_base", "lwr_flange", 20261212u);
}

// Property: merging fixed joints (rotated origins mid-chain and at the tool),
// lumping their inertias, prismatic and continuous joints and tilted axes all
// reproduce KDL, which keeps the fixed segments as they are.
TEST(KdlUrdf, FixedJointsPrismaticAndTiltedAxesMatchKdl) {
  compare_with_kdl(STIFFRT_TEST_DATA_DIR "/fixed_mid_chain.urdf", "base", "tool", 7u);
}

}  // namespace
