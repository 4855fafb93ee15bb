#include "test_models.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

namespace stiffrt::test {

using core::Joint;
using core::JointType;
using core::LinkInertia;
using core::RobotModel;
using core::TaskSpace;

namespace {

// Inertia about the COM of a solid cylinder of mass m, radius r and length l
// along the local axis `along` (0 = x, 2 = z).
Eigen::Matrix3d cylinder_inertia(double m, double r, double l, int along) {
  const double axial = 0.5 * m * r * r;
  const double transverse = m * (3.0 * r * r + l * l) / 12.0;
  Eigen::Matrix3d I = Eigen::Matrix3d::Identity() * transverse;
  I(along, along) = axial;
  return I;
}

Joint make_joint(const std::string& name, const Eigen::Vector3d& origin, const Eigen::Vector3d& axis,
                 double torque_limit_Nm) {
  Joint j;
  j.name = name;
  j.type = JointType::kRevolute;
  j.X_parent_joint = Eigen::Isometry3d::Identity();
  j.X_parent_joint.translation() = origin;
  j.axis = axis.normalized();
  j.limits.position_min = -std::numbers::pi;
  j.limits.position_max = std::numbers::pi;
  j.limits.velocity_max = 2.0;
  j.limits.torque_max_Nm = torque_limit_Nm;
  return j;
}

LinkInertia make_link(const std::string& name, double mass_kg, const Eigen::Vector3d& com,
                      const Eigen::Matrix3d& inertia) {
  LinkInertia l;
  l.name = name;
  l.mass_kg = mass_kg;
  l.com_m = com;
  l.inertia_com_kgm2 = inertia;
  return l;
}

// A planar arm of rods along local x, joints about z.
RobotModel make_planar(const std::string& name, const std::vector<double>& lengths_m,
                       const std::vector<double>& torque_limits_Nm) {
  RobotModel model;
  model.name = name;
  model.source = "<test " + name + ">";
  model.task = TaskSpace::kPlanarXY;
  double prev_length = 0.0;
  for (std::size_t k = 0; k < lengths_m.size(); ++k) {
    const double L = lengths_m[k];
    const double mass = 0.5 * L / 0.1;  // 0.5 kg per 0.1 m of rod
    model.joints.push_back(make_joint("joint" + std::to_string(k + 1), Eigen::Vector3d(prev_length, 0, 0),
                                      Eigen::Vector3d::UnitZ(), torque_limits_Nm[k]));
    model.links.push_back(make_link("link" + std::to_string(k + 1), mass, Eigen::Vector3d(0.5 * L, 0, 0),
                                    cylinder_inertia(mass, 0.01, L, 0)));
    prev_length = L;
  }
  model.X_last_tool.translation() = Eigen::Vector3d(prev_length, 0, 0);
  return model;
}

Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Quaterniond qr(normal(rng), normal(rng), normal(rng), normal(rng));
  qr.normalize();
  return qr.toRotationMatrix();
}

Eigen::Vector3d random_unit(std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Vector3d v(normal(rng), normal(rng), normal(rng));
  return v.normalized();
}

Eigen::Vector3d random_in_box(std::mt19937& rng, double half_width) {
  std::uniform_real_distribution<double> u(-half_width, half_width);
  return {u(rng), u(rng), u(rng)};
}

Eigen::Isometry3d random_frame(std::mt19937& rng, double half_width) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = random_rotation(rng);
  X.translation() = random_in_box(rng, half_width);
  return X;
}

}  // namespace

RobotModel make_paper_2link() { return make_planar("paper_2link", {0.14, 0.12}, {3.0, 2.0}); }

RobotModel make_paper_4link() { return make_planar("paper_4link", {0.2, 0.2, 0.2, 0.2}, {5.0, 4.0, 3.0, 2.0}); }

RobotModel make_lwr4_like() {
  RobotModel model;
  model.name = "lwr4_like";
  model.source = "<test lwr4_like>";
  model.task = TaskSpace::kPose6D;
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY();
  // Joint origins in the parent link frame: shoulder (joints 1, 2) 0.31 m up,
  // elbow (joint 4) 0.40 m above the shoulder, wrist (joints 6, 7) 0.39 m
  // above the elbow, flange 0.078 m above the wrist.
  const Eigen::Vector3d origins[7] = {{0, 0, 0.31}, {0, 0, 0},    {0, 0, 0.20}, {0, 0, 0.20},
                                      {0, 0, 0.20}, {0, 0, 0.19}, {0, 0, 0}};
  const Eigen::Vector3d axes[7] = {z, y, z, -y, z, y, z};
  const double limits[7] = {176, 176, 100, 100, 100, 38, 38};
  // Each link's COM sits a little off its axis so no inertia term is trivially zero.
  const Eigen::Vector3d coms[7] = {{0, -0.01, 0.10}, {0, 0.02, 0.09},  {0.005, 0, 0.10}, {0, -0.02, 0.09},
                                   {0, 0.005, 0.10}, {0, 0.002, 0.01}, {0, 0, 0.04}};
  const double masses[7] = {2.0, 2.0, 2.0, 2.0, 2.0, 1.2, 0.3};
  const double lengths[7] = {0.2, 0.2, 0.2, 0.2, 0.19, 0.08, 0.078};
  for (int k = 0; k < 7; ++k) {
    model.joints.push_back(make_joint("lwr_joint_" + std::to_string(k + 1), origins[k], axes[k], limits[k]));
    model.joints.back().limits.position_min = -170.0 * std::numbers::pi / 180.0;
    model.joints.back().limits.position_max = 170.0 * std::numbers::pi / 180.0;
    model.links.push_back(make_link("lwr_link_" + std::to_string(k + 1), masses[k], coms[k],
                                    cylinder_inertia(masses[k], 0.06, lengths[k], 2)));
  }
  model.X_last_tool.translation() = Eigen::Vector3d(0, 0, 0.078);
  return model;
}

RobotModel make_random_chain(int dof, std::uint32_t seed, TaskSpace task, bool allow_prismatic) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  RobotModel model;
  model.name = "random_chain_" + std::to_string(dof) + "_" + std::to_string(seed);
  model.source = "<test " + model.name + ">";
  model.task = task;
  model.X_W_base = random_frame(rng, 0.2);
  model.gravity_W = Eigen::Vector3d(0, 0, -9.81) + random_in_box(rng, 1.0);
  for (int k = 0; k < dof; ++k) {
    Joint j;
    j.name = "rj" + std::to_string(k + 1);
    const bool prismatic = allow_prismatic && ((k == 1 && dof >= 3) || unit(rng) < 0.25);
    j.type = prismatic ? JointType::kPrismatic : JointType::kRevolute;
    j.X_parent_joint = random_frame(rng, 0.3);
    j.axis = random_unit(rng);
    j.limits.position_min = prismatic ? -0.5 : -4.0;
    j.limits.position_max = prismatic ? 0.5 : 4.0;
    j.limits.velocity_max = 1.0 + unit(rng);
    j.limits.torque_max_Nm = 10.0 + 50.0 * unit(rng);
    model.joints.push_back(j);

    // Second moments a, b, c > 0 of some mass distribution give principal
    // inertias b+c, a+c, a+b, which always satisfy the triangle inequality.
    const double mass = 0.3 + 2.7 * unit(rng);
    const Eigen::Vector3d second =
        mass * Eigen::Vector3d(0.001 + 0.01 * unit(rng), 0.001 + 0.01 * unit(rng), 0.001 + 0.01 * unit(rng));
    const Eigen::Vector3d principal(second.y() + second.z(), second.x() + second.z(), second.x() + second.y());
    const Eigen::Matrix3d R = random_rotation(rng);
    Eigen::Matrix3d I = R * principal.asDiagonal() * R.transpose();
    I = 0.5 * (I + I.transpose()).eval();
    model.links.push_back(make_link("rl" + std::to_string(k + 1), mass, random_in_box(rng, 0.1), I));
  }
  model.X_last_tool = random_frame(rng, 0.15);
  return model;
}

std::vector<RobotModel> models_of(ModelGroup group) {
  TaskSpace task = TaskSpace::kPose6D;
  switch (group) {
    case ModelGroup::kPaper2Link:
      return {make_paper_2link()};
    case ModelGroup::kPaper4Link:
      return {make_paper_4link()};
    case ModelGroup::kLwr4Like:
      return {make_lwr4_like()};
    case ModelGroup::kRandomPlanar:
      task = TaskSpace::kPlanarXY;
      break;
    case ModelGroup::kRandomPosition3D:
      task = TaskSpace::kPosition3D;
      break;
    case ModelGroup::kRandomPose6D:
      break;
  }
  std::vector<RobotModel> models;
  for (int dof = task == TaskSpace::kPlanarXY ? 2 : 1; dof <= core::kMaxDof; ++dof) {
    const auto seed = static_cast<std::uint32_t>(1000 * dof + 10 * static_cast<int>(task));
    models.push_back(make_random_chain(dof, seed, task, true));
    models.push_back(make_random_chain(dof, seed + 1, task, false));
  }
  return models;
}

const char* group_name(ModelGroup group) {
  switch (group) {
    case ModelGroup::kPaper2Link:
      return "Paper2Link";
    case ModelGroup::kPaper4Link:
      return "Paper4Link";
    case ModelGroup::kLwr4Like:
      return "Lwr4Like";
    case ModelGroup::kRandomPlanar:
      return "RandomPlanar";
    case ModelGroup::kRandomPosition3D:
      return "RandomPosition3D";
    case ModelGroup::kRandomPose6D:
      return "RandomPose6D";
  }
  return "?";
}

std::vector<RobotModel> all_test_models() {
  std::vector<RobotModel> all;
  for (int g = 0; g < kModelGroupCount; ++g) {
    for (RobotModel& m : models_of(static_cast<ModelGroup>(g))) all.push_back(std::move(m));
  }
  return all;
}

core::JointVector random_q(const RobotModel& model, std::mt19937& rng) {
  core::JointVector q(model.dof());
  for (int k = 0; k < model.dof(); ++k) {
    const core::Joint& j = model.joints[k];
    const double span = j.type == JointType::kRevolute ? std::numbers::pi : 0.3;
    const double lo = std::max(j.limits.position_min, -span);
    const double hi = std::min(j.limits.position_max, span);
    q[k] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

core::JointVector lwr4_like_bent_pose() {
  core::JointVector q(7);
  q << 0.2, 0.6, -0.3, -1.2, 0.4, 0.8, 0.1;
  return q;
}

core::TaskMatrix lwr4_like_kc6() {
  core::TaskMatrix K = core::TaskMatrix::Zero(6, 6);
  K.diagonal() << 3000, 3000, 3000, 300, 300, 300;
  return K;
}

core::JointVector random_joint_vector(int n, double scale, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-scale, scale);
  core::JointVector v(n);
  for (int k = 0; k < n; ++k) v[k] = u(rng);
  return v;
}

}  // namespace stiffrt::test
