// stiffrt-analyze model: the robot model at one pose — end-effector pose, J,
// M, g and the torque limits — as text or as one JSON object.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "analysis/analysis_report.hpp"
#include "analysis/analysis_setup.hpp"
#include "cli.hpp"
#include "stiffrt/core/model/model_loader.hpp"

namespace stiffrt::core::cli {
namespace {

const std::vector<FlagSpec> kFlags = [] {
  std::vector<FlagSpec> f = {
      {"--config", "FILE", true, "robot model: URDF, chain YAML, or a YAML naming a URDF"},
      {"--q-deg", "a,b,...", true, "joint angles in degrees (metres for prismatic joints), one per joint"},
      {"--json", "", false, "print one JSON object instead of text"},
  };
  for (FlagSpec& c : chain_flags()) f.push_back(std::move(c));
  return f;
}();

std::string usage() {
  return "usage: stiffrt-analyze model --config FILE --q-deg a,b,... [--base LINK --tip LINK] [--json]\n\n"
         "Prints, at pose q, the end-effector pose, the task Jacobian J (rows = task\n"
         "coordinates, world frame, at the tool point), the mass matrix M(q), the\n"
         "gravity torque g(q) and the joint torque limits.\n\nflags:\n" +
         flags_usage(kFlags);
}

// Rounding noise (and -0) prints as 0 in the fixed-point text output.
double tidy(double v) { return std::abs(v) < 1e-12 ? 0.0 : v; }

template <typename Derived>
void print_matrix(std::ostream& os, const Eigen::MatrixBase<Derived>& m, const std::vector<std::string>& rows = {}) {
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    os << "  " << std::setw(3) << (r < static_cast<Eigen::Index>(rows.size()) ? rows[r] : "") << " ";
    for (Eigen::Index c = 0; c < m.cols(); ++c) os << std::setw(12) << tidy(m(r, c));
    os << "\n";
  }
}

template <typename Derived>
void print_row(std::ostream& os, const Eigen::MatrixBase<Derived>& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) os << std::setw(12) << tidy(v[i]);
  os << "\n";
}

int run_model(const std::vector<std::string>& args) {
  const Flags flags = parse_flags(args, kFlags);
  if (printed_help(flags, usage)) return kExitOk;
  const std::string config = flags.value("--config");
  const RobotModel model = load_robot_model(config, chain_choice(flags));
  const JointVector q_si = parse_q_deg(flags.value("--q-deg"), model);
  JointVector q_display = q_si;  // as typed: degrees, or metres for prismatic joints
  for (int i = 0; i < model.dof(); ++i) {
    if (model.joints[i].type == JointType::kRevolute) q_display[i] = q_si[i] * 180.0 / M_PI;
  }

  const ModelTerms t = compute_model_terms(model, q_si);
  const Eigen::Vector3d& p = t.p_m;
  const Eigen::Matrix3d& R = t.R;
  if (flags.has("--json")) {
    std::cout << model_json(model, q_si, t, config).dump(2) << "\n";
    return kExitOk;
  }
  std::ostringstream os;
  os << std::fixed << std::setprecision(6);
  os << "model " << (model.name.empty() ? std::string("(unnamed)") : model.name) << " from " << config << ": "
     << model.dof() << " joints, task " << task_name(model.task) << "\n";
  os << "q [deg, or m for prismatic]:\n     ";
  print_row(os, q_display);
  os << "end-effector position p [m] (world frame):\n     ";
  print_row(os, p);
  os << "end-effector rotation R (world frame):\n";
  print_matrix(os, R);
  os << "task Jacobian J (" << t.J.rows() << " x " << t.J.cols() << ", world frame at the tool point):\n";
  print_matrix(os, t.J, jacobian_row_names(model.task));
  os << "mass matrix M(q) [kg m^2]:\n";
  print_matrix(os, t.M);
  os << "gravity torque g(q) [N m] (holds the arm against gravity):\n     ";
  print_row(os, t.g_Nm);
  os << "torque limits [N m]:\n     ";
  print_row(os, model.torque_limits());
  std::cout << os.str();
  return kExitOk;
}

const bool kRegistered = register_subcommand({"model", "robot model at a pose: end-effector pose, J, M, g, torque limits", run_model});

}  // namespace
}  // namespace stiffrt::core::cli
