#include "stiffrt/core/model/workspace.hpp"

#include <string>

namespace stiffrt::core {

Workspace::Workspace(const RobotModel& model) : n(model.dof()), m(model.task_dim()) {
  // Start-up code: a model too big for the fixed capacity must not reach the
  // per-tick functions, which index the inline arrays without checks.
  if (n < 0 || n > kMaxDof || static_cast<int>(model.links.size()) < n) {
    throw ModelError((model.source.empty() ? std::string("<model>") : model.source) + ": chain: has " +
                     std::to_string(n) + " joints and " + std::to_string(model.links.size()) +
                     " link inertias; a workspace needs at most " + std::to_string(kMaxDof) +
                     " joints with one inertia each");
  }
  const int pos_dim = model.task == TaskSpace::kPlanarXY ? 2 : 3;
  for (auto& X : X_W_link) X.setIdentity();
  for (auto& a : axis_W) a.setZero();
  for (auto& p : p_W_joint) p.setZero();
  for (auto& v : Jv_W) v.setZero();
  for (auto& v : Jw_W) v.setZero();
  x = TaskVector::Zero(pos_dim);
  J = TaskJacobian::Zero(m, n);
  dJtf_dq = JointMatrix::Zero(n, n);
  M = JointMatrix::Zero(n, n);
  g = JointVector::Zero(n);
  c = JointVector::Zero(n);
  tau = JointVector::Zero(n);
  for (auto& v : com_W) v.setZero();
  for (auto& I : inertia_W) I.setZero();
  composite_mass_kg.fill(0.0);
  for (auto& v : composite_com_W) v.setZero();
  for (auto& I : composite_inertia_W) I.setZero();
  for (auto& v : rnea_force_W) v.setZero();
  for (auto& v : rnea_moment_W) v.setZero();
}

}  // namespace stiffrt::core
