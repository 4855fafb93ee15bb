// URDF → RobotModel: the serial chain from base_link to tip_link. Fixed joints
// are folded away (their origins into the next joint origin or the tool
// frame, their links' inertias into the moving parent link); revolute,
// continuous and prismatic joints become model joints.
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "model/model_loader_detail.hpp"
#include "model/urdf/urdf_prepass.hpp"
#include "model/urdf/urdf_tree.hpp"
#include "stiffrt/core/model/model_loader.hpp"

namespace stiffrt::core {

using detail::chain_joints;
using detail::join;
using detail::joint_name;
using detail::leaves_below;
using detail::link_name;
using detail::model_fail;
using detail::num;
using detail::reject_loops;

namespace {

// Collects urdfdom's console messages during one parse so that its reason
// for rejecting a file ends up in our error instead of on stderr.
class CapturedConsole : public console_bridge::OutputHandler {
 public:
  CapturedConsole() { console_bridge::useOutputHandler(this); }
  ~CapturedConsole() override { console_bridge::restorePreviousOutputHandler(); }
  CapturedConsole(const CapturedConsole&) = delete;
  CapturedConsole& operator=(const CapturedConsole&) = delete;
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors_ += (errors_.empty() ? "" : "; ") + text;
  }
  const std::string& errors() const { return errors_; }

 private:
  std::string errors_;
};

Eigen::Isometry3d to_isometry(const urdf::Pose& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  X.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  return X;
}

std::string inertia_text(const urdf::Inertial& in) {
  return "<inertia ixx=\"" + num(in.ixx) + "\" ixy=\"" + num(in.ixy) + "\" ixz=\"" + num(in.ixz) + "\" iyy=\"" +
         num(in.iyy) + "\" iyz=\"" + num(in.iyz) + "\" izz=\"" + num(in.izz) + "\"/>";
}

// An origin within kMaxOffset_m (robot_model.hpp), checked where the URDF
// names it: after fixed joints are folded, model.validate() could only name
// the next moving joint.
void check_origin(const std::string& source, const std::string& element, const urdf::Pose& p) {
  const Eigen::Vector3d xyz(p.position.x, p.position.y, p.position.z);
  if (!xyz.allFinite() || xyz.cwiseAbs().maxCoeff() > kMaxOffset_m) {
    model_fail(source, element, "<origin xyz=\"" + num(xyz.x()) + " " + num(xyz.y()) + " " + num(xyz.z()) +
                                    "\">: implausible offset; expected each coordinate within " +
                                    num(kMaxOffset_m) + " m");
  }
  const Eigen::Vector4d quat(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w);
  if (!quat.allFinite() || !(quat.norm() > 0.5)) {
    model_fail(source, element, "<origin rpy=...>: not a finite rotation; expected roll, pitch and yaw in radians");
  }
}

// The inertia of one URDF link in its own frame. Every link is checked, also
// those that are only lumped. A link with zero mass and zero inertia is a
// frame (a flange, a TCP, an end_effector_link): it adds nothing.
LinkInertia link_inertia(const std::string& source, const urdf::Link& link) {
  LinkInertia out;
  out.name = link.name;
  if (!link.inertial) return out;
  const urdf::Inertial& in = *link.inertial;
  const std::string el = link_name(link.name);
  check_origin(source, el + " <inertial>", in.origin);
  if (!(in.mass >= 0.0) || !std::isfinite(in.mass)) {
    model_fail(source, el, "<inertial><mass value=\"" + num(in.mass) + "\"/>: mass must be >= 0 kg (0 for a frame link)");
  }
  Eigen::Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!I.allFinite()) model_fail(source, el, inertia_text(in) + ": inertia must be finite");
  if (in.mass == 0.0) {
    if (I.cwiseAbs().maxCoeff() != 0.0) {
      model_fail(source, el, "<mass value=\"0\"/> with " + inertia_text(in) +
                                 ": a massless link must have zero inertia (a frame link) or a mass > 0");
    }
    return out;
  }
  // Principal moments: PSD and the triangle inequality (a physical rigid body).
  const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
  const double tol = 1e-12 * (1.0 + ev.cwiseAbs().maxCoeff());
  if (ev.minCoeff() < -tol) {
    model_fail(source, el, inertia_text(in) + ": not positive semi-definite (principal moments " + num(ev[0]) +
                               ", " + num(ev[1]) + ", " + num(ev[2]) + " kg·m²)");
  }
  if (ev[0] + ev[1] < ev[2] - tol) {
    model_fail(source, el, inertia_text(in) + ": principal moments " + num(ev[0]) + ", " + num(ev[1]) + ", " +
                               num(ev[2]) + " kg·m² violate the triangle inequality (I1 + I2 >= I3)");
  }
  const Eigen::Isometry3d X = to_isometry(in.origin);
  out.mass_kg = in.mass;
  out.com_m = X.translation();
  out.inertia_com_kgm2 = X.linear() * I * X.linear().transpose();
  return out;
}

JointLimits joint_limits(const std::string& source, const urdf::Joint& j, bool torque_override) {
  JointLimits lim;
  const std::string el = joint_name(j.name);
  if (!j.limits) {
    // urdfdom requires <limit> on revolute and prismatic joints; a continuous
    // joint may lack it and then has no torque limit unless the YAML gives one.
    if (torque_override) return lim;
    model_fail(source, el, "has no <limit effort=\"...\"/>; give the torque limit there or in a model YAML "
                           "that names this URDF: overrides: {torque_limits_Nm: [one value per chain joint]}");
  }
  const urdf::JointLimits& l = *j.limits;
  if (!torque_override && (!(l.effort > 0.0) || !std::isfinite(l.effort))) {
    model_fail(source, el, "<limit effort=\"" + num(l.effort) +
                               "\">: torque limit must be > 0 (or give overrides: {torque_limits_Nm: [...]} "
                               "in a model YAML that names this URDF)");
  }
  lim.torque_max_Nm = l.effort;
  if (l.velocity > 0.0) {
    lim.velocity_max = l.velocity;
  } else if (l.velocity < 0.0 || !std::isfinite(l.velocity)) {
    model_fail(source, el, "<limit velocity=\"" + num(l.velocity) + "\">: velocity limit must be > 0");
  }  // velocity="0" is urdfdom's "not given": keep the default (no limit)
  if (j.type != urdf::Joint::CONTINUOUS && (l.lower != 0.0 || l.upper != 0.0)) {
    if (!(l.lower < l.upper)) {
      model_fail(source, el, "<limit lower=\"" + num(l.lower) + "\" upper=\"" + num(l.upper) + "\">: expected lower < upper");
    }
    lim.position_min = l.lower;
    lim.position_max = l.upper;
  }
  return lim;
}

// Links hung off the chain by fixed joints only (a camera, a sensor plate)
// ride on the chain link they hang from: lump them into its moving link.
// Subtrees behind an off-chain moving joint are not part of this chain.
// An explicit stack, not recursion: the depth of a fixed subtree is the
// file's (20 000 fixed links in a row overflowed the stack).
void lump_fixed_subtree(const std::string& source, const urdf::ModelInterface& urdf, const urdf::Link& link,
                        const Eigen::Isometry3d& X_owner_link, const std::set<std::string>& chain_links,
                        LinkInertia& owner) {
  struct Pending {
    const urdf::Link* link;
    Eigen::Isometry3d X_owner_link;
  };
  std::vector<Pending> stack{{&link, X_owner_link}};
  while (!stack.empty()) {
    const Pending p = stack.back();
    stack.pop_back();
    for (const urdf::JointSharedPtr& cj : p.link->child_joints) {
      if (chain_links.count(cj->child_link_name) || cj->type != urdf::Joint::FIXED) continue;
      check_origin(source, joint_name(cj->name), cj->parent_to_joint_origin_transform);
      const urdf::Link& child = *urdf.getLink(cj->child_link_name);
      const Eigen::Isometry3d X_owner_child = p.X_owner_link * to_isometry(cj->parent_to_joint_origin_transform);
      detail::lump_inertia(owner, link_inertia(source, child), X_owner_child);
      stack.push_back({&child, X_owner_child});
    }
  }
}

void apply_override(const std::string& source, const char* key, const std::optional<std::vector<double>>& values,
                    RobotModel& model, double JointLimits::*field) {
  if (!values) return;
  if (static_cast<int>(values->size()) != model.dof()) {
    model_fail(source, key, "has " + std::to_string(values->size()) + " values; the chain has " +
                                std::to_string(model.dof()) + " joints");
  }
  for (int i = 0; i < model.dof(); ++i) {
    const double v = (*values)[i];
    if (!(v > 0.0) || !std::isfinite(v)) {
      model_fail(source, std::string(key) + "[" + std::to_string(i + 1) + "]", "value " + num(v) + " must be > 0");
    }
    model.joints[i].limits.*field = v;
  }
}

// The tip link: the one given, else the only leaf below the base.
std::string chosen_tip(const std::string& source, const urdf::ModelInterface& urdf, const urdf::Link& base_link,
                       const UrdfChainOptions& opt) {
  const std::string& base = base_link.name;
  if (opt.tip_link.empty()) {
    const std::vector<std::string> leaves = leaves_below(base_link);
    if (leaves.size() != 1) {
      model_fail(source, link_name(base),
                 "the tree branches below it into leaves " + join(leaves) +
                     "; choose the tip link: --tip LINK (stiffrt-analyze), load_model(path, tip=LINK) (Python), "
                     "robot.tip_link (runtime config) or tip_link: (a model YAML that names this URDF)");
    }
    return leaves.front();
  }
  if (!urdf.getLink(opt.tip_link)) {
    model_fail(source, link_name(opt.tip_link), "tip link does not exist in the URDF; leaves below '" + base +
                                                     "': " + join(leaves_below(base_link)));
  }
  return opt.tip_link;
}

// The model joint of a moving URDF joint uj (revolute, continuous or
// prismatic) whose origin, folded with the fixed joints before it, is X_acc.
Joint model_joint(const std::string& source, const urdf::Joint& uj, const urdf::Link& child,
                  const Eigen::Isometry3d& X_acc, const UrdfChainOptions& opt, const std::set<std::string>& no_effort) {
  Joint j;
  j.name = uj.name;
  j.type = uj.type == urdf::Joint::PRISMATIC ? JointType::kPrismatic : JointType::kRevolute;
  j.X_parent_joint = X_acc;
  // A direction: normalised on the scaled vector (stableNormalized), so
  // that "0 1e300 0" is the y axis, not 1e300 / inf = 0. urdfdom may have
  // normalised already; a zero, subnormal or non-finite axis is refused
  // with what it read.
  const Eigen::Vector3d axis(uj.axis.x, uj.axis.y, uj.axis.z);
  const double largest = axis.cwiseAbs().maxCoeff();
  if (!axis.allFinite() || !(largest >= std::numeric_limits<double>::min())) {
    model_fail(source, joint_name(uj.name), "<axis xyz=\"" + num(axis.x()) + " " + num(axis.y()) + " " +
                                                num(axis.z()) + "\">: expected a finite non-zero direction");
  }
  j.axis = axis.stableNormalized();
  if (uj.mimic) {
    model_fail(source, joint_name(uj.name), "is a <mimic> joint (it follows joint '" + uj.mimic->joint_name +
                                                "'); a controlled chain cannot pass through it: choose a tip "
                                                "link before it or on another branch");
  }
  if (no_effort.count(uj.name) && !opt.torque_limits_Nm) {
    model_fail(source, joint_name(uj.name), "<limit> has no effort (torque limit); add effort=\"N·m\" to it, or "
                                            "give every chain joint's limit in a model YAML that names this URDF: "
                                            "overrides: {torque_limits_Nm: [one value per moving joint of the chain]}");
  }
  j.limits = joint_limits(source, uj, opt.torque_limits_Nm.has_value());
  if (uj.dynamics) {
    j.viscous_friction = uj.dynamics->damping;
    j.coulomb_friction_Nm = uj.dynamics->friction;
  }
  if (!child.inertial) {
    model_fail(source, link_name(child.name), "moved by " + joint_name(uj.name) +
                                                  " but has no <inertial>; expected mass, origin and inertia");
  }
  return j;
}

// A chain link that rides on a moving link, with its pose in that link's frame.
struct Rider {
  const urdf::Link* link;
  int owner;
  Eigen::Isometry3d X_owner_link;
};

// Walks the chain from base to tip: moving joints become model joints and
// links, fixed joints fold into the next origin (their child rides on the
// last moving link). Returns the frame reached after the last moving link.
Eigen::Isometry3d add_chain_joints(const std::string& source, const urdf::ModelInterface& urdf,
                                   const std::vector<urdf::JointConstSharedPtr>& chain, const UrdfChainOptions& opt,
                                   const std::set<std::string>& no_effort, RobotModel& model,
                                   std::vector<Rider>& riders) {
  // X_acc: the frame reached so far, in the frame of the last moving link
  // (the base before the first moving joint).
  Eigen::Isometry3d X_acc = Eigen::Isometry3d::Identity();
  for (const urdf::JointConstSharedPtr& uj : chain) {
    const urdf::Link& child = *urdf.getLink(uj->child_link_name);
    const LinkInertia child_inertia = link_inertia(source, child);
    check_origin(source, joint_name(uj->name), uj->parent_to_joint_origin_transform);
    X_acc = X_acc * to_isometry(uj->parent_to_joint_origin_transform);
    switch (uj->type) {
      case urdf::Joint::FIXED:
        // The child rides on the last moving link; the base's inertia never matters.
        if (!model.links.empty()) {
          detail::lump_inertia(model.links.back(), child_inertia, X_acc);
          riders.push_back({&child, model.dof() - 1, X_acc});
        }
        continue;
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
      case urdf::Joint::PRISMATIC:
        break;
      default: {
        const char* type = uj->type == urdf::Joint::FLOATING ? "floating" : uj->type == urdf::Joint::PLANAR ? "planar" : "unknown";
        model_fail(source, joint_name(uj->name), std::string("type '") + type +
                                                     "' is not supported; expected revolute, continuous, prismatic or fixed");
      }
    }
    model.joints.push_back(model_joint(source, *uj, child, X_acc, opt, no_effort));
    model.links.push_back(child_inertia);
    riders.push_back({&child, model.dof() - 1, Eigen::Isometry3d::Identity()});
    X_acc.setIdentity();
  }
  return X_acc;
}

RobotModel build_chain(const std::string& source, const urdf::ModelInterface& urdf, const UrdfChainOptions& opt,
                       const std::set<std::string>& no_effort) {
  reject_loops(source, urdf);
  const urdf::LinkConstSharedPtr root = urdf.getRoot();
  const std::string base = opt.base_link.empty() ? root->name : opt.base_link;
  const urdf::LinkConstSharedPtr base_link = urdf.getLink(base);
  if (!base_link) model_fail(source, link_name(base), "base link does not exist in the URDF");
  const std::string tip = chosen_tip(source, urdf, *base_link, opt);

  RobotModel model;
  model.name = urdf.getName();
  model.source = source;
  model.task = opt.task;
  model.gravity_W = opt.gravity_W;
  model.X_W_base = opt.X_W_base;
  const std::vector<urdf::JointConstSharedPtr> chain = chain_joints(source, urdf, base, tip);
  std::set<std::string> chain_links{base};
  for (const auto& uj : chain) chain_links.insert(uj->child_link_name);
  std::vector<Rider> riders;
  const Eigen::Isometry3d X_acc = add_chain_joints(source, urdf, chain, opt, no_effort, model, riders);
  for (const Rider& r : riders) {
    lump_fixed_subtree(source, urdf, *r.link, r.X_owner_link, chain_links, model.links[r.owner]);
  }
  for (int k = 0; k < model.dof(); ++k) {
    if (!(model.links[k].mass_kg > 0.0)) {
      model_fail(source, link_name(model.links[k].name),
                 "moved by " + joint_name(model.joints[k].name) +
                     " but has zero mass together with every link fixed to it; a moving link needs mass > 0");
    }
  }
  if (model.joints.empty()) model_fail(source, link_name(tip), "no moving joint between base '" + base + "' and tip");
  model.X_last_tool = X_acc * opt.X_tip_tool;
  apply_override(source, "torque_limits_Nm", opt.torque_limits_Nm, model, &JointLimits::torque_max_Nm);
  apply_override(source, "velocity_limits", opt.velocity_limits, model, &JointLimits::velocity_max);
  model.validate();
  return model;
}

// Owns urdfdom's tree and takes it apart link by link. A link holds its
// children by shared_ptr, and each link is also in the model's map; when the
// map lets go of a chain of links in the wrong order, the last owner of the
// top link destroys the whole chain in one recursive descent (20 000 fixed
// links in a row: a stack overflow, also in the Python module). Emptying
// every child list first leaves each link to the map alone; it also frees
// a link made its own parent (a cycle of shared_ptrs).
struct UrdfTree {
  urdf::ModelInterfaceSharedPtr model;
  ~UrdfTree() {
    if (!model) return;
    for (auto& entry : model->links_) entry.second->child_links.clear();
  }
};

}  // namespace

RobotModel parse_urdf_model(const std::string& xml, const std::string& source, const UrdfChainOptions& options) {
  UrdfTree tree;
  urdf::ModelInterfaceSharedPtr& urdf = tree.model;
  std::set<std::string> no_effort;
  const std::string patched = detail::prepare_urdf_text(xml, source, no_effort);
  {
    CapturedConsole console;
    urdf = urdf::parseURDF(patched);
    if (!urdf) {
      const std::string why = console.errors().empty() ? std::string("urdfdom rejected it") : console.errors();
      const bool no_root = why.find("No root link") != std::string::npos;
      model_fail(source, "robot", "not a valid URDF: " + why +
                                      (no_root ? " (every link has a parent joint: the joints form a loop)" : ""));
    }
  }
  return build_chain(source, *urdf, options, no_effort);
}

RobotModel load_urdf_model(const std::string& path, const UrdfChainOptions& options) {
  return parse_urdf_model(detail::read_text_file(path), path, options);
}

}  // namespace stiffrt::core
