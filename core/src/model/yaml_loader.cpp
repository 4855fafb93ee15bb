// YAML → RobotModel: compact planar and standard-DH chains, and a YAML that
// names a URDF and chooses the chain and task. Strict: every key is known,
// every value is checked; the schema is in docs/configuration.md (## Robot model files).
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "model/model_loader_detail.hpp"
#include "stiffrt/common/bounded_file.hpp"
#include "stiffrt/common/strict_yaml.hpp"
#include "stiffrt/core/model/model_loader.hpp"

namespace stiffrt::core {

using detail::model_fail;
using detail::num;

namespace {

// A YAML node with its dotted key path, so that every error can say where.
struct Node {
  const std::string& source;
  YAML::Node node;
  std::string key;  // e.g. "joints[2].link.mass_kg"

  std::string where() const {
    const YAML::Mark m = node.Mark();
    return key.empty() ? std::string("document") : key + (m.line >= 0 ? " (line " + std::to_string(m.line + 1) + ")" : "");
  }
  [[noreturn]] void fail(const std::string& what) const { model_fail(source, where(), what); }

  bool has(const char* k) const { return node[k].IsDefined(); }
  Node child(const std::string& k) const {
    Node c{source, node[k], key.empty() ? k : key + "." + k};
    if (!c.node.IsDefined()) fail("missing required key '" + k + "'");
    return c;
  }
  Node at(std::size_t i) const { return Node{source, node[i], key + "[" + std::to_string(i + 1) + "]"}; }

  void expect_map(const std::set<std::string>& allowed) const {
    if (!node.IsMap()) fail("expected a mapping of keys");
    for (const auto& kv : node) {
      const std::string k = kv.first.as<std::string>();
      if (!allowed.count(k)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        model_fail(source, (key.empty() ? k : key + "." + k) + " (line " + std::to_string(kv.first.Mark().line + 1) + ")",
                   "unknown key; expected one of: " + list);
      }
    }
  }
  std::string str() const {
    if (!node.IsScalar()) fail("expected a string");
    return node.as<std::string>();
  }
  double number() const {
    if (!node.IsScalar()) fail("expected a number");
    if (common::is_quoted(node)) fail("value \"" + node.Scalar() + "\" is quoted (a string); expected a number");
    const std::optional<double> v = common::yaml_number(node);
    if (!v) fail("value '" + node.Scalar() + "' is not a finite number");
    return *v;
  }
  double positive() const {
    const double v = number();
    if (!(v > 0.0)) fail("value " + num(v) + " must be > 0");
    return v;
  }
  double non_negative() const {
    const double v = number();
    if (v < 0.0) fail("value " + num(v) + " must be >= 0");
    return v;
  }
  std::vector<double> numbers(std::size_t expected_size = 0) const {
    if (!node.IsSequence()) fail("expected a list of numbers");
    if (expected_size != 0 && node.size() != expected_size) {
      fail("has " + std::to_string(node.size()) + " values; expected " + std::to_string(expected_size));
    }
    std::vector<double> out;
    for (std::size_t i = 0; i < node.size(); ++i) out.push_back(at(i).number());
    return out;
  }
  Eigen::Vector3d vec3() const {
    const std::vector<double> v = numbers(3);
    return {v[0], v[1], v[2]};
  }
};

TaskSpace parse_task(const Node& n) {
  const std::string t = n.str();
  if (t == "planar_xy") return TaskSpace::kPlanarXY;
  if (t == "position_3d") return TaskSpace::kPosition3D;
  if (t == "pose_6d") return TaskSpace::kPose6D;
  n.fail("value '" + t + "' is not a task space; expected planar_xy, position_3d or pose_6d");
}

// {xyz_m: [x, y, z], rpy_rad: [r, p, y]}, both optional.
Eigen::Isometry3d parse_frame(const Node& n) {
  n.expect_map({"xyz_m", "rpy_rad"});
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (n.has("xyz_m")) X.translation() = n.child("xyz_m").vec3();
  if (n.has("rpy_rad")) {
    const Eigen::Vector3d rpy = n.child("rpy_rad").vec3();
    X.linear() = detail::rotation_from_rpy(rpy[0], rpy[1], rpy[2]);
  }
  return X;
}

// link: {mass_kg, com_m, inertia_kgm2: [ixx, iyy, izz, ixy, ixz, iyz]} (about the COM).
LinkInertia parse_link(const Node& n, const std::string& name) {
  n.expect_map({"mass_kg", "com_m", "inertia_kgm2"});
  LinkInertia l;
  l.name = name;
  l.mass_kg = n.child("mass_kg").positive();
  l.com_m = n.child("com_m").vec3();
  const std::vector<double> i = n.child("inertia_kgm2").numbers(6);
  l.inertia_com_kgm2 << i[0], i[3], i[4], i[3], i[1], i[5], i[4], i[5], i[2];
  return l;
}

Eigen::Isometry3d rot_z(double a) { return Eigen::Isometry3d(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ())); }
Eigen::Isometry3d rot_x(double a) { return Eigen::Isometry3d(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX())); }
Eigen::Isometry3d trans(double x, double y, double z) {
  return Eigen::Isometry3d(Eigen::Translation3d(x, y, z));
}

// One chain joint. `before` is where the joint frame sits relative to the
// end of the previous link; `after` is the end of this link (the next joint's
// `before` reference, or the tool) in this joint's moving link frame.
struct ChainJoint {
  Joint joint;
  LinkInertia link;
  Eigen::Isometry3d before = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d after = Eigen::Isometry3d::Identity();
};

ChainJoint parse_chain_joint(const Node& n, bool dh) {
  std::set<std::string> keys{"name", "type", "torque_limit_Nm", "link", "coulomb_friction_Nm"};
  const bool prismatic = n.node.IsMap() && n.has("type") && n.node["type"].IsScalar() && n.node["type"].Scalar() == "prismatic";
  if (dh) {
    keys.insert({"a_m", "alpha_rad", "d_m", "theta_rad"});
  } else {
    keys.insert("length_m");
  }
  if (prismatic) {
    keys.insert({"velocity_limit_mps", "position_limits_m", "viscous_friction_Nspm"});
  } else {
    keys.insert({"velocity_limit_radps", "position_limits_rad", "viscous_friction_Nmsprad"});
  }
  n.expect_map(keys);

  ChainJoint cj;
  Joint& j = cj.joint;
  j.name = n.child("name").str();
  if (n.has("type")) {
    const Node t = n.child("type");
    const std::string type = t.str();
    if (type != "revolute" && type != "prismatic") t.fail("value '" + type + "' is not a joint type; expected revolute or prismatic");
    if (type == "prismatic" && !dh) t.fail("planar chains have revolute joints only; use kinematics: dh for prismatic joints");
  }
  j.type = prismatic ? JointType::kPrismatic : JointType::kRevolute;
  j.axis = Eigen::Vector3d::UnitZ();
  j.limits.torque_max_Nm = n.child("torque_limit_Nm").positive();
  const char* vel_key = prismatic ? "velocity_limit_mps" : "velocity_limit_radps";
  if (n.has(vel_key)) j.limits.velocity_max = n.child(vel_key).positive();
  const char* pos_key = prismatic ? "position_limits_m" : "position_limits_rad";
  if (n.has(pos_key)) {
    const Node p = n.child(pos_key);
    const std::vector<double> lim = p.numbers(2);
    if (!(lim[0] < lim[1])) p.fail("[" + num(lim[0]) + ", " + num(lim[1]) + "] is empty; expected [min, max] with min < max");
    j.limits.position_min = lim[0];
    j.limits.position_max = lim[1];
  }
  const char* visc_key = prismatic ? "viscous_friction_Nspm" : "viscous_friction_Nmsprad";
  if (n.has(visc_key)) j.viscous_friction = n.child(visc_key).non_negative();
  if (n.has("coulomb_friction_Nm")) j.coulomb_friction_Nm = n.child("coulomb_friction_Nm").non_negative();

  if (dh) {
    // Standard DH: frame i = frame i-1 · Rz(θ) · Tz(d) · Tx(a) · Rx(α), with
    // q added to θ (revolute) or d (prismatic). The joint's moving frame is
    // frame i-1 turned/moved by the joint; the link inertia is given in
    // frame i, so it is carried back through `after`.
    const double a = n.has("a_m") ? n.child("a_m").number() : 0.0;
    const double alpha = n.has("alpha_rad") ? n.child("alpha_rad").number() : 0.0;
    const double d = n.has("d_m") ? n.child("d_m").number() : 0.0;
    const double theta = n.has("theta_rad") ? n.child("theta_rad").number() : 0.0;
    if (prismatic) {
      cj.before = rot_z(theta) * trans(0, 0, d);
      cj.after = trans(a, 0, 0) * rot_x(alpha);
    } else {
      cj.before = rot_z(theta);
      cj.after = trans(0, 0, d) * trans(a, 0, 0) * rot_x(alpha);
    }
    LinkInertia in_frame_i = parse_link(n.child("link"), j.name);
    LinkInertia moved;
    moved.name = j.name;
    detail::lump_inertia(moved, in_frame_i, cj.after);
    cj.link = moved;
  } else {
    // Planar: every joint turns about z; the link runs length_m along its x
    // axis to the next joint (or the tool point); inertia in that link frame.
    cj.after = trans(n.child("length_m").positive(), 0, 0);
    cj.link = parse_link(n.child("link"), j.name);
  }
  return cj;
}

RobotModel parse_chain_yaml(const Node& root, bool dh) {
  root.expect_map({"name", "kinematics", "task", "gravity_mps2", "base", "tool", "joints"});
  RobotModel model;
  model.source = root.source;
  if (root.has("name")) model.name = root.child("name").str();
  model.task = parse_task(root.child("task"));
  model.gravity_W = root.child("gravity_mps2").vec3();
  if (root.has("base")) model.X_W_base = parse_frame(root.child("base"));
  const Node joints = root.child("joints");
  if (!joints.node.IsSequence() || joints.node.size() == 0) joints.fail("expected a non-empty list of joints");
  if (joints.node.size() > static_cast<std::size_t>(kMaxDof)) {
    joints.fail("has " + std::to_string(joints.node.size()) + " joints; at most " + std::to_string(kMaxDof) + " are supported");
  }
  Eigen::Isometry3d end_of_previous = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < joints.node.size(); ++i) {
    ChainJoint cj = parse_chain_joint(joints.at(i), dh);
    cj.joint.X_parent_joint = end_of_previous * cj.before;
    end_of_previous = cj.after;
    model.joints.push_back(cj.joint);
    model.links.push_back(cj.link);
  }
  model.X_last_tool = end_of_previous;
  if (root.has("tool")) model.X_last_tool = model.X_last_tool * parse_frame(root.child("tool"));
  model.validate();
  return model;
}

RobotModel parse_urdf_reference(const Node& root, const std::string& base_dir, const ChainChoice& choice) {
  root.expect_map({"name", "urdf", "base_link", "tip_link", "task", "gravity_mps2", "base", "tool", "overrides"});
  UrdfChainOptions opt;
  const Node urdf = root.child("urdf");
  std::filesystem::path path(urdf.str());
  if (path.is_relative()) path = std::filesystem::path(base_dir) / path;
  if (root.has("base_link")) opt.base_link = root.child("base_link").str();
  if (root.has("tip_link")) opt.tip_link = root.child("tip_link").str();
  // A choice from outside (runtime config, command line) wins over the file's.
  if (!choice.base_link.empty()) opt.base_link = choice.base_link;
  if (!choice.tip_link.empty()) opt.tip_link = choice.tip_link;
  opt.task = parse_task(root.child("task"));
  opt.gravity_W = root.child("gravity_mps2").vec3();
  if (root.has("base")) opt.X_W_base = parse_frame(root.child("base"));
  if (root.has("tool")) opt.X_tip_tool = parse_frame(root.child("tool"));
  if (root.has("overrides")) {
    const Node o = root.child("overrides");
    o.expect_map({"torque_limits_Nm", "velocity_limits"});
    if (o.has("torque_limits_Nm")) opt.torque_limits_Nm = o.child("torque_limits_Nm").numbers();
    if (o.has("velocity_limits")) opt.velocity_limits = o.child("velocity_limits").numbers();
  }
  std::string xml;
  try {
    xml = detail::read_text_file(path.string());
  } catch (const ModelError&) {
    // The real problem (a directory, a FIFO, too large), not only "cannot".
    const std::string problem = common::regular_file_problem(path.string());
    urdf.fail("URDF file '" + path.string() + "' cannot be opened for reading: " +
              (problem.empty() ? std::string("larger than the model cap or unreadable") : problem));
  }
  // Errors inside the URDF name both files.
  RobotModel model = parse_urdf_model(xml, root.source + " (urdf " + path.string() + ")", opt);
  model.source = root.source;  // later messages (validate) point at the YAML the user gave
  if (root.has("name")) model.name = root.child("name").str();
  return model;
}

}  // namespace

RobotModel parse_yaml_model(const std::string& yaml, const std::string& source, const std::string& base_dir,
                            const ChainChoice& choice) {
  YAML::Node doc;
  try {
    doc = common::load_strict_yaml(yaml, source);
  } catch (const common::StrictYamlError& e) {
    throw ModelError(e.what());
  }
  const Node root{source, doc, ""};
  if (!doc.IsMap()) root.fail("expected a YAML mapping (a robot model) at the top level");
  try {
    if (root.has("urdf")) return parse_urdf_reference(root, base_dir, choice);
    const Node kin = root.child("kinematics");
    if (!choice.empty()) {
      const bool base = !choice.base_link.empty();
      model_fail(source, base ? choice.base_origin : choice.tip_origin,
                 "value '" + (base ? choice.base_link : choice.tip_link) +
                     "': this model is a " + kin.str() + " chain YAML without links to choose; "
                     "base and tip links apply to URDF models (a .urdf, or a YAML with urdf:)");
    }
    const std::string k = kin.str();
    if (k != "planar" && k != "dh") kin.fail("value '" + k + "' is not a chain kind; expected planar or dh (or a urdf: key)");
    return parse_chain_yaml(root, k == "dh");
  } catch (const YAML::Exception& e) {
    // Shape mismatches yaml-cpp reports itself (e.g. indexing a scalar).
    model_fail(source, "line " + std::to_string(e.mark.line + 1), e.msg);
  }
}

}  // namespace stiffrt::core
