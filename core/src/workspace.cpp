#include "stiffrt/core/workspace.hpp"

namespace stiffrt::core {

Workspace::Workspace(const RobotModel& model) : n(model.dof()), m(model.task_dim()) {
  const int pos_dim = model.task == TaskSpace::kPlanarXY ? 2 : 3;
  for (auto& X : X_W_link) X.setIdentity();
  for (auto& a : axis_W) a.setZero();
  for (auto& p : p_W_joint) p.setZero();
  x = TaskVector::Zero(pos_dim);
  J = TaskJacobian::Zero(m, n);
  dJtf_dq = JointMatrix::Zero(n, n);
  M = JointMatrix::Zero(n, n);
  g = JointVector::Zero(n);
  c = JointVector::Zero(n);
  tau = JointVector::Zero(n);
  for (auto& v : scratch_v) v.setZero();
  for (auto& v : scratch_a) v.setZero();
  for (auto& v : scratch_f) v.setZero();
  for (auto& v : scratch_I) v.setZero();
  for (auto& v : scratch_S) v.setZero();
}

}  // namespace stiffrt::core
