// Bad input to the model functions: a workspace refuses a model beyond its
// fixed capacity, and a non-finite joint state never throws but shows up as
// non-finite outputs, so that a caller's finiteness check catches it.
#include <gtest/gtest.h>

#include <limits>

#include "stiffrt/core/model/dynamics.hpp"
#include "stiffrt/core/model/kinematics.hpp"
#include "test_models.hpp"

namespace stiffrt::test {
namespace {

using core::JointVector;

TEST(ModelBadInput, WorkspaceRejectsModelBeyondCapacity) {
  core::RobotModel m = make_lwr4_like();
  m.joints.resize(core::kMaxDof + 1, m.joints[0]);
  m.links.resize(core::kMaxDof + 1, m.links[0]);
  try {
    core::Workspace ws(m);
    FAIL() << "accepted " << m.dof() << " joints";
  } catch (const core::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("<test lwr4_like>: chain: has 9 joints"), std::string::npos) << e.what();
  }
}

TEST(ModelBadInput, WorkspaceRejectsMissingLinkInertias) {
  core::RobotModel m = make_lwr4_like();
  m.links.pop_back();
  EXPECT_THROW(core::Workspace ws(m), core::ModelError);
}

// A NaN in any joint position makes x, J, ∂(Jᵀf)/∂q, M and g non-finite; a
// NaN velocity makes C q̇ non-finite; nothing throws.
TEST(ModelBadInput, NonFiniteJointStatePropagatesToOutputs) {
  const core::RobotModel model = make_lwr4_like();
  std::mt19937 rng(8);
  core::Workspace ws(model);
  const core::TaskVector f = core::TaskVector::Constant(6, 1.0);
  for (int k = 0; k < model.dof(); ++k) {
    JointVector q = random_q(model, rng);
    q[k] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_NO_THROW(core::update_all(model, q, f, ws));
    EXPECT_FALSE(ws.x.allFinite()) << "joint " << k + 1;
    EXPECT_FALSE(ws.J.allFinite()) << "joint " << k + 1;
    EXPECT_FALSE(ws.dJtf_dq.allFinite()) << "joint " << k + 1;
    EXPECT_FALSE(ws.M.allFinite()) << "joint " << k + 1;
    EXPECT_FALSE(ws.g.allFinite()) << "joint " << k + 1;

    JointVector qd = JointVector::Zero(model.dof());
    qd[k] = std::numeric_limits<double>::infinity();
    EXPECT_NO_THROW(core::coriolis_torque(model, random_q(model, rng), qd, ws));
    EXPECT_FALSE(ws.c.allFinite()) << "joint " << k + 1;
  }
}

}  // namespace
}  // namespace stiffrt::test
