// The paper's planar arms (Sec. V) made in code, so that the simulator runs
// without a model file: rods along x, joints about z, moving in a horizontal
// plane (gravity along −z, parallel to every joint axis, so g(q) = 0).
// Masses and inertias are our choice (the paper gives none); they match
// config/robots/paper_4link.yaml of branch core-io.
#include <string>
#include <vector>

#include "stiffrt/core/model/robot_model.hpp"

namespace stiffrt::sim_bus {
namespace {

core::RobotModel planar(const std::string& name, const std::vector<double>& lengths_m,
                        const std::vector<double>& masses_kg, const std::vector<double>& torque_limits_Nm) {
  core::RobotModel m;
  m.name = name;
  m.source = "builtin:" + name;
  m.task = core::TaskSpace::kPlanarXY;
  const double r = 0.015;  // rod radius, m
  double prev = 0.0;
  for (std::size_t k = 0; k < lengths_m.size(); ++k) {
    const double L = lengths_m[k], mass = masses_kg[k];
    core::Joint j;
    j.name = "joint" + std::to_string(k + 1);
    j.X_parent_joint.translation() = Eigen::Vector3d(prev, 0, 0);
    j.axis = Eigen::Vector3d::UnitZ();
    j.limits.position_min = -2.967;
    j.limits.position_max = 2.967;
    j.limits.velocity_max = 6.0;
    j.limits.torque_max_Nm = torque_limits_Nm[k];
    m.joints.push_back(j);
    core::LinkInertia l;
    l.name = "link" + std::to_string(k + 1);
    l.mass_kg = mass;
    l.com_m = Eigen::Vector3d(0.5 * L, 0, 0);
    const double transverse = mass * L * L / 12.0 + mass * r * r / 4.0;
    l.inertia_com_kgm2 = Eigen::Vector3d(0.5 * mass * r * r, transverse, transverse).asDiagonal();
    m.links.push_back(l);
    prev = L;
  }
  m.X_last_tool.translation() = Eigen::Vector3d(prev, 0, 0);
  return m;
}

}  // namespace

// Empty model for an unknown name (the caller reports it).
core::RobotModel builtin_model(const std::string& name) {
  if (name == "paper_4link") return planar(name, {0.2, 0.2, 0.2, 0.2}, {0.5, 0.4, 0.3, 0.2}, {5.0, 4.0, 3.0, 2.0});
  if (name == "paper_2link") return planar(name, {0.14, 0.12}, {0.3, 0.2}, {3.0, 2.0});
  return {};
}

}  // namespace stiffrt::sim_bus
