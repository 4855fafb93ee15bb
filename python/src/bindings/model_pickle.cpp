// stiffrt.Model pickled (model_object.hpp): the state is every number of the
// robot model and of the analysis config's defaults, as Python floats (each
// a C++ double, so nothing is rounded), not the path it was loaded from: a
// Dask worker on another machine has neither the file nor the URDF it names.
// A state that does not rebuild a valid model raises ValueError.
#include <map>
#include <string>
#include <vector>

#include "bindings/model_object.hpp"

namespace stiffrt::python {
namespace {

namespace cli = core::cli;

// Bumped when the state's layout changes: an old pickle is refused by name.
constexpr int kStateVersion = 1;

py::list numbers(const double* data, int count) {
  py::list out;
  for (int i = 0; i < count; ++i) out.append(data[i]);
  return out;
}

std::vector<double> numbers_from(const py::handle& obj, std::size_t count, const std::string& what) {
  const auto values = obj.cast<std::vector<double>>();
  if (values.size() != count) {
    throw std::invalid_argument("Model state: " + what + " has " + std::to_string(values.size()) +
                                " numbers, expected " + std::to_string(count));
  }
  return values;
}

py::list frame(const Eigen::Isometry3d& X) {
  const Eigen::Matrix<double, 4, 4, Eigen::RowMajor> M = X.matrix();
  return numbers(M.data(), 16);
}

Eigen::Isometry3d frame_from(const py::handle& obj, const std::string& what) {
  const std::vector<double> v = numbers_from(obj, 16, what);
  Eigen::Isometry3d X;
  X.matrix() = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(v.data());
  return X;
}

py::tuple joint_state(const core::Joint& j) {
  const core::JointLimits& l = j.limits;
  const double limits[4] = {l.position_min, l.position_max, l.velocity_max, l.torque_max_Nm};
  return py::make_tuple(j.name, static_cast<int>(j.type), frame(j.X_parent_joint), numbers(j.axis.data(), 3),
                        numbers(limits, 4), j.viscous_friction, j.coulomb_friction_Nm);
}

core::Joint joint_from(const py::tuple& t) {
  core::Joint j;
  j.name = t[0].cast<std::string>();
  j.type = t[1].cast<int>() == 1 ? core::JointType::kPrismatic : core::JointType::kRevolute;
  j.X_parent_joint = frame_from(t[2], "joint frame");
  const std::vector<double> axis = numbers_from(t[3], 3, "joint axis");
  j.axis = Eigen::Vector3d(axis[0], axis[1], axis[2]);
  const std::vector<double> l = numbers_from(t[4], 4, "joint limits");
  j.limits = {l[0], l[1], l[2], l[3]};
  j.viscous_friction = t[5].cast<double>();
  j.coulomb_friction_Nm = t[6].cast<double>();
  return j;
}

py::tuple link_state(const core::LinkInertia& k) {
  return py::make_tuple(k.name, k.mass_kg, numbers(k.com_m.data(), 3), numbers(k.inertia_com_kgm2.data(), 9));
}

core::LinkInertia link_from(const py::tuple& t) {
  core::LinkInertia k;
  k.name = t[0].cast<std::string>();
  k.mass_kg = t[1].cast<double>();
  k.com_m = Eigen::Map<const Eigen::Vector3d>(numbers_from(t[2], 3, "centre of mass").data());
  k.inertia_com_kgm2 = Eigen::Map<const Eigen::Matrix3d>(numbers_from(t[3], 9, "inertia").data());
  return k;
}

py::tuple robot_state(const core::RobotModel& r) {
  py::list joints, links;
  for (const core::Joint& j : r.joints) joints.append(joint_state(j));
  for (const core::LinkInertia& k : r.links) links.append(link_state(k));
  return py::make_tuple(r.name, r.source, joints, links, frame(r.X_W_base), frame(r.X_last_tool),
                        numbers(r.gravity_W.data(), 3), static_cast<int>(r.task));
}

core::RobotModel robot_from(const py::tuple& t) {
  core::RobotModel r;
  r.name = t[0].cast<std::string>();
  r.source = t[1].cast<std::string>();
  for (const py::handle j : t[2].cast<py::list>()) r.joints.push_back(joint_from(j.cast<py::tuple>()));
  for (const py::handle k : t[3].cast<py::list>()) r.links.push_back(link_from(k.cast<py::tuple>()));
  r.X_W_base = frame_from(t[4], "base frame");
  r.X_last_tool = frame_from(t[5], "tool frame");
  const std::vector<double> g = numbers_from(t[6], 3, "gravity");
  r.gravity_W = Eigen::Vector3d(g[0], g[1], g[2]);
  const int task = t[7].cast<int>();
  if (task < 0 || task > 2) throw std::invalid_argument("Model state: task " + std::to_string(task) + " is not 0, 1 or 2");
  r.task = static_cast<core::TaskSpace>(task);
  r.validate();  // ModelError (ValueError) for a state that is not a valid arm
  return r;
}

}  // namespace

py::tuple model_state(const Model& s) {
  const cli::AnalysisConfig& c = s.config;
  const py::object Kc = c.Kc ? py::object(numbers(core::TaskMatrix(*c.Kc).data(), static_cast<int>(c.Kc->size())))
                             : py::none();
  const py::object direction = c.direction ? py::object(py::cast(*c.direction)) : py::none();
  const py::object resolution = c.resolution ? py::object(py::int_(static_cast<int>(*c.resolution))) : py::none();
  return py::make_tuple(kStateVersion, robot_state(s.robot), s.source, s.analysis, c.source, c.robot_path, Kc,
                        direction, resolution, py::cast(c.configurations_deg));
}

Model model_from_state(const py::tuple& t) {
  if (t.size() != 10 || t[0].cast<int>() != kStateVersion) {
    throw std::invalid_argument("Model state: not a stiffrt.Model state of version " + std::to_string(kStateVersion) +
                                " (pickled by another stiffrt version?)");
  }
  Model s;
  s.robot = robot_from(t[1].cast<py::tuple>());
  s.source = t[2].cast<std::string>();
  s.analysis = t[3];
  cli::AnalysisConfig& c = s.config;
  c.model = s.robot;
  c.source = t[4].cast<std::string>();
  c.robot_path = t[5].cast<std::string>();
  const int m = s.robot.task_dim();
  if (!t[6].is_none()) {
    const std::vector<double> K = numbers_from(t[6], static_cast<std::size_t>(m * m), "stiffness");
    c.Kc = core::TaskMatrix(Eigen::Map<const Eigen::MatrixXd>(K.data(), m, m));
  }
  if (!t[7].is_none()) c.direction = t[7].cast<std::vector<double>>();
  if (!t[8].is_none()) c.resolution = static_cast<core::RedundancyResolution>(t[8].cast<int>() == 1 ? 1 : 0);
  c.configurations_deg = t[9].cast<std::map<std::string, std::vector<double>>>();
  return s;
}

}  // namespace stiffrt::python
