// FK, Jacobian, M, g, Coriolis and inverse dynamics equal orocos-KDL's for a
// KDL::Chain built from the same RobotModel (KDL is the independent reference).
#include <gtest/gtest.h>

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <random>

#include "stiffrt/core/model/dynamics.hpp"
#include "stiffrt/core/model/kinematics.hpp"
#include "test_models.hpp"

namespace stiffrt::test {
namespace {

using core::JointType;
using core::JointVector;
using core::RobotModel;
using core::Workspace;

constexpr double kTol = 1e-9;

KDL::Vector to_kdl(const Eigen::Vector3d& v) { return KDL::Vector(v.x(), v.y(), v.z()); }

KDL::Frame to_kdl(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d R = X.linear();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)),
                    to_kdl(X.translation()));
}

// One segment per joint: the joint sits at the joint-frame origin with its
// axis in parent coordinates (what kdl_parser does for URDF), and the segment
// tip is the joint frame, i.e. our child link frame. A fixed segment in front
// carries X_W_base and one at the end the tool frame.
KDL::Chain to_kdl_chain(const RobotModel& model) {
  KDL::Chain chain;
  chain.addSegment(KDL::Segment("base", KDL::Joint(KDL::Joint::Fixed), to_kdl(model.X_W_base)));
  for (int k = 0; k < model.dof(); ++k) {
    const core::Joint& j = model.joints[static_cast<std::size_t>(k)];
    const core::LinkInertia& l = model.links[static_cast<std::size_t>(k)];
    const Eigen::Vector3d axis_parent = j.X_parent_joint.linear() * j.axis;
    const KDL::Joint::JointType type = j.type == JointType::kRevolute ? KDL::Joint::RotAxis : KDL::Joint::TransAxis;
    const KDL::Joint joint(j.name, to_kdl(j.X_parent_joint.translation()), to_kdl(axis_parent), type);
    const Eigen::Matrix3d& I = l.inertia_com_kgm2;
    const KDL::RigidBodyInertia inertia(l.mass_kg, to_kdl(l.com_m),
                                        KDL::RotationalInertia(I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)));
    chain.addSegment(KDL::Segment(l.name, joint, to_kdl(j.X_parent_joint), inertia));
  }
  chain.addSegment(KDL::Segment("tool", KDL::Joint(KDL::Joint::Fixed), to_kdl(model.X_last_tool)));
  return chain;
}

KDL::JntArray to_kdl(const JointVector& q) {
  KDL::JntArray a(static_cast<unsigned>(q.size()));
  for (int i = 0; i < q.size(); ++i) a(static_cast<unsigned>(i)) = q[i];
  return a;
}

double scale(const Eigen::MatrixXd& A) { return 1.0 + A.cwiseAbs().maxCoeff(); }

void expect_equal_to_kdl(const RobotModel& model, std::uint32_t seed, int poses) {
  const KDL::Chain chain = to_kdl_chain(model);
  ASSERT_EQ(static_cast<int>(chain.getNrOfJoints()), model.dof());
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac(chain);
  KDL::ChainDynParam dyn(chain, to_kdl(model.gravity_W));
  KDL::ChainIdSolver_RNE id(chain, to_kdl(model.gravity_W));
  const unsigned n = chain.getNrOfJoints();
  Workspace ws(model);
  std::mt19937 rng(seed);
  for (int pose = 0; pose < poses; ++pose) {
    const JointVector q = random_q(model, rng);
    const JointVector qd = random_joint_vector(model.dof(), 2.0, rng);
    const JointVector qdd = random_joint_vector(model.dof(), 3.0, rng);
    const KDL::JntArray kq = to_kdl(q);

    KDL::Frame X;
    ASSERT_GE(fk.JntToCart(kq, X), 0);
    core::forward_kinematics(model, q, ws);
    Eigen::Matrix4d X_kdl = Eigen::Matrix4d::Identity();
    for (int r = 0; r < 3; ++r) {
      X_kdl(r, 3) = X.p(r);
      for (int c = 0; c < 3; ++c) X_kdl(r, c) = X.M(r, c);
    }
    EXPECT_LT((ws.X_W_tool.matrix() - X_kdl).cwiseAbs().maxCoeff(), kTol) << model.name << " FK";

    KDL::Jacobian J(n);
    ASSERT_GE(jac.JntToJac(kq, J), 0);
    Eigen::MatrixXd J6(6, model.dof());
    for (int k = 0; k < model.dof(); ++k)
      J6.col(k) << ws.Jv_W[static_cast<std::size_t>(k)], ws.Jw_W[static_cast<std::size_t>(k)];
    EXPECT_LT((J6 - J.data).cwiseAbs().maxCoeff(), kTol * scale(J.data)) << model.name << " J";
    core::task_jacobian(model, ws);
    EXPECT_LT((ws.J - J.data.topRows(model.task_dim())).cwiseAbs().maxCoeff(), kTol * scale(J.data))
        << model.name << " task J";

    KDL::JntSpaceInertiaMatrix M(n);
    ASSERT_GE(dyn.JntToMass(kq, M), 0);
    core::mass_matrix(model, q, ws);
    EXPECT_LT((ws.M - M.data).cwiseAbs().maxCoeff(), kTol * scale(M.data)) << model.name << " M";

    KDL::JntArray g(n);
    ASSERT_GE(dyn.JntToGravity(kq, g), 0);
    core::gravity_torque(model, q, ws);
    EXPECT_LT((ws.g - g.data).cwiseAbs().maxCoeff(), kTol * scale(g.data)) << model.name << " g";

    KDL::JntArray c(n);
    ASSERT_GE(dyn.JntToCoriolis(kq, to_kdl(qd), c), 0);
    core::coriolis_torque(model, q, qd, ws);
    EXPECT_LT((ws.c - c.data).cwiseAbs().maxCoeff(), kTol * scale(c.data)) << model.name << " C q̇";

    KDL::JntArray tau(n);
    KDL::Wrenches no_external(chain.getNrOfSegments(), KDL::Wrench::Zero());
    ASSERT_GE(id.CartToJnt(kq, to_kdl(qd), to_kdl(qdd), no_external, tau), 0);
    core::inverse_dynamics(model, q, qd, qdd, ws);
    EXPECT_LT((ws.tau - tau.data).cwiseAbs().maxCoeff(), kTol * scale(tau.data)) << model.name << " τ";
  }
}

TEST(KdlCompare, Lwr4LikeArmEqualsKdl) { expect_equal_to_kdl(make_lwr4_like(), 1, 50); }

TEST(KdlCompare, PaperArmsEqualKdl) {
  expect_equal_to_kdl(make_paper_2link(), 2, 20);
  expect_equal_to_kdl(make_paper_4link(), 3, 20);
}

TEST(KdlCompare, RandomRevoluteChainsEqualKdl) {
  for (int dof = 1; dof <= core::kMaxDof; ++dof) {
    for (std::uint32_t seed = 0; seed < 4; ++seed) {
      expect_equal_to_kdl(make_random_chain(dof, 500 + seed, core::TaskSpace::kPose6D, false), seed, 10);
    }
  }
}

TEST(KdlCompare, RandomChainsWithPrismaticJointsEqualKdl) {
  for (int dof = 3; dof <= core::kMaxDof; ++dof) {
    for (std::uint32_t seed = 0; seed < 4; ++seed) {
      expect_equal_to_kdl(make_random_chain(dof, 700 + seed, core::TaskSpace::kPose6D, true), seed, 10);
    }
  }
}

}  // namespace
}  // namespace stiffrt::test
