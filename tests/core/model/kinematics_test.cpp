// Kinematics checked against central finite differences of forward kinematics
// on every test model at many seeded random poses.
#include "stiffrt/core/model/kinematics.hpp"

#include <gtest/gtest.h>

#include <random>

#include "test_models.hpp"

namespace stiffrt::test {
namespace {

using core::JointVector;
using core::RobotModel;
using core::TaskSpace;
using core::Workspace;

constexpr int kPosesPerModel = 15;
constexpr double kStep = 1e-6;

// Rotation vector ω with exp([ω]×) = R (the log map).
Eigen::Vector3d log_map(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

// Column k of the 6-D Jacobian of the tool, by central differences of FK:
// position difference and log(R(q+h) R(q−h)ᵀ), both over 2h.
Eigen::Matrix<double, 6, 1> fd_jacobian_column(const RobotModel& model, const JointVector& q, int k) {
  Workspace ws(model);
  JointVector qp = q;
  JointVector qm = q;
  qp[k] += kStep;
  qm[k] -= kStep;
  core::forward_kinematics(model, qp, ws);
  const Eigen::Isometry3d Xp = ws.X_W_tool;
  core::forward_kinematics(model, qm, ws);
  const Eigen::Isometry3d Xm = ws.X_W_tool;
  Eigen::Matrix<double, 6, 1> col;
  col.head<3>() = (Xp.translation() - Xm.translation()) / (2 * kStep);
  col.tail<3>() = log_map(Xp.linear() * Xm.linear().transpose()) / (2 * kStep);
  return col;
}

core::TaskVector task_part(const RobotModel& model, const Eigen::Matrix<double, 6, 1>& col6) {
  switch (model.task) {
    case TaskSpace::kPlanarXY:
      return col6.head<2>();
    case TaskSpace::kPosition3D:
      return col6.head<3>();
    case TaskSpace::kPose6D:
      break;
  }
  return col6;
}

// J(q)ᵀ f at q.
JointVector jt_f(const RobotModel& model, const JointVector& q, const core::TaskVector& f) {
  Workspace ws(model);
  core::forward_kinematics(model, q, ws);
  core::task_jacobian(model, ws);
  return ws.J.transpose() * f;
}

class KinematicsAllModels : public ::testing::TestWithParam<int> {
 protected:
  std::vector<RobotModel> models() const { return models_of(static_cast<ModelGroup>(GetParam())); }
};

// The models themselves are valid (otherwise nothing below means much).
TEST_P(KinematicsAllModels, ModelValidates) {
  for (const RobotModel& mdl : models()) EXPECT_NO_THROW(mdl.validate()) << mdl.name;
}

// Every 6-D Jacobian column (and so the task Jacobian) equals the central
// finite difference of the tool pose, the angular part through the log map.
TEST_P(KinematicsAllModels, JacobianMatchesFiniteDifferencesOfFk) {
  int index = 0;
  for (const RobotModel& mdl : models()) {
    SCOPED_TRACE(mdl.name);
    ++index;
    std::mt19937 rng(7u + static_cast<unsigned>(100 * GetParam() + index));
    Workspace ws(mdl);
    for (int pose = 0; pose < kPosesPerModel; ++pose) {
      const JointVector q = random_q(mdl, rng);
      core::forward_kinematics(mdl, q, ws);
      core::task_jacobian(mdl, ws);
      ASSERT_EQ(ws.J.rows(), mdl.task_dim());
      ASSERT_EQ(ws.J.cols(), mdl.dof());
      for (int k = 0; k < mdl.dof(); ++k) {
        const Eigen::Matrix<double, 6, 1> fd = fd_jacobian_column(mdl, q, k);
        Eigen::Matrix<double, 6, 1> analytic;
        analytic << ws.Jv_W[k], ws.Jw_W[k];
        EXPECT_LT((analytic - fd).norm(), 1e-7) << mdl.name << " pose " << pose << " joint " << k + 1 << "\n"
                                                << analytic.transpose() << "\n"
                                                << fd.transpose();
        EXPECT_LT((ws.J.col(k) - task_part(mdl, fd)).norm(), 1e-7) << mdl.name << " joint " << k + 1;
      }
    }
  }
}

// ∂(Jᵀf)/∂q equals the central finite difference of J(q)ᵀ f for a fixed f.
TEST_P(KinematicsAllModels, JacobianTransposeForceDerivativeMatchesFiniteDifferences) {
  int index = 0;
  for (const RobotModel& mdl : models()) {
    SCOPED_TRACE(mdl.name);
    ++index;
    std::mt19937 rng(11u + static_cast<unsigned>(100 * GetParam() + index));
    std::uniform_real_distribution<double> u(-20.0, 20.0);
    Workspace ws(mdl);
    for (int pose = 0; pose < kPosesPerModel; ++pose) {
      const JointVector q = random_q(mdl, rng);
      core::TaskVector f(mdl.task_dim());
      for (int r = 0; r < f.size(); ++r) f[r] = u(rng);
      core::forward_kinematics(mdl, q, ws);
      core::jacobian_transpose_force_derivative(mdl, f, ws);
      ASSERT_EQ(ws.dJtf_dq.rows(), mdl.dof());
      ASSERT_EQ(ws.dJtf_dq.cols(), mdl.dof());
      for (int i = 0; i < mdl.dof(); ++i) {
        JointVector qp = q;
        JointVector qm = q;
        qp[i] += kStep;
        qm[i] -= kStep;
        const JointVector fd = (jt_f(mdl, qp, f) - jt_f(mdl, qm, f)) / (2 * kStep);
        EXPECT_LT((ws.dJtf_dq.col(i) - fd).norm(), 1e-6 * (1.0 + fd.norm()))
            << mdl.name << " pose " << pose << " column " << i + 1 << "\n"
            << ws.dJtf_dq.col(i).transpose() << "\n"
            << fd.transpose();
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllTestModels, KinematicsAllModels, ::testing::Range(0, kModelGroupCount),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::string(group_name(static_cast<ModelGroup>(info.param)));
                         });

}  // namespace
}  // namespace stiffrt::test
