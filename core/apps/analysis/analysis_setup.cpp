// Analysis config loading and the shared input checks of region/optimize/sweep.
#include "analysis/analysis_setup.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <Eigen/SVD>
#include <yaml-cpp/yaml.h>

#include "analysis/analysis_report.hpp"
#include "stiffrt/common/bounded_file.hpp"
#include "stiffrt/common/strict_yaml.hpp"
#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/model/model_loader.hpp"
#include "stiffrt/core/feasibility/sfe.hpp"
#include "stiffrt/core/model/workspace.hpp"

namespace stiffrt::core::cli {
namespace {

[[noreturn]] void config_error(const std::string& file, const YAML::Node& node, const std::string& what) {
  const int line = node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
  throw UsageError(file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + what);
}

double yaml_number(const std::string& file, const YAML::Node& node, const std::string& key) {
  if (!node.IsScalar()) config_error(file, node, key + ": expected a number");
  if (common::is_quoted(node)) config_error(file, node, key + ": expected a number, got the quoted string \"" + node.Scalar() + "\"");
  const std::optional<double> v = common::yaml_number(node);
  if (!v) config_error(file, node, key + ": expected a finite decimal number, got '" + node.Scalar() + "'");
  return *v;
}

std::vector<double> yaml_number_list(const std::string& file, const YAML::Node& node, const std::string& key) {
  if (!node.IsSequence()) config_error(file, node, key + ": expected a list of numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < node.size(); ++i) {
    out.push_back(yaml_number(file, node[i], key + "[" + std::to_string(i) + "]"));
  }
  return out;
}

RedundancyResolution parse_resolution(const std::string& text, const std::string& what) {
  if (text == "pinv") return RedundancyResolution::kMoorePenrose;
  if (text == "dyn") return RedundancyResolution::kDynamicallyConsistent;
  throw UsageError(what + ": expected 'pinv' (Moore-Penrose) or 'dyn' (dynamically consistent), got '" + text + "'");
}

bool looks_like_analysis_config(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".urdf" || ext == ".xml") return false;
  try {
    const YAML::Node root = common::load_strict_yaml(common::read_bounded_file(path, common::kMaxConfigBytes, "config file"), path);
    return root.IsMap() && root["robot"];
  } catch (const std::exception&) {
    return false;  // let the model loader report it (it reads through the same strict loader)
  }
}

TaskMatrix stiffness_from_yaml(const std::string& file, const YAML::Node& node) {
  const std::string key = "stiffness_N_per_m";
  if (!node.IsSequence() || node.size() == 0) config_error(file, node, key + ": expected a list of rows [[..], [..]]");
  const int m = static_cast<int>(node.size());
  if (m > kMaxTaskDim) config_error(file, node, key + ": " + std::to_string(m) + " rows, at most 6 expected");
  TaskMatrix K(m, m);
  for (int r = 0; r < m; ++r) {
    const std::vector<double> row = yaml_number_list(file, node[r], key + "[" + std::to_string(r) + "]");
    if (static_cast<int>(row.size()) != m) {
      config_error(file, node[r], key + "[" + std::to_string(r) + "]: " + std::to_string(row.size()) +
                                      " entries, expected " + std::to_string(m) + " (a square matrix)");
    }
    for (int c = 0; c < m; ++c) K(r, c) = row[c];
  }
  return K;
}

}  // namespace

ChainChoice chain_choice(const Flags& flags) {
  ChainChoice c;
  c.base_origin = "--base";
  c.tip_origin = "--tip";
  if (flags.has("--base")) c.base_link = flags.value("--base");
  if (flags.has("--tip")) c.tip_link = flags.value("--tip");
  return c;
}

std::vector<FlagSpec> chain_flags() {
  return {
      {"--base", "LINK", false, "URDF models: the chain's base link (default: the model file's, else the root)"},
      {"--tip", "LINK", false, "URDF models: the chain's tip link (default: the model file's, else the unique leaf)"},
  };
}

AnalysisConfig load_analysis_config(const std::string& path, const ChainChoice& choice) {
  AnalysisConfig cfg;
  cfg.source = path;
  if (const std::string problem = common::regular_file_problem(path); !problem.empty()) {
    throw UsageError(path + ": cannot open the config file: " + problem + "; expected a readable regular file");
  }
  if (!looks_like_analysis_config(path)) {
    cfg.robot_path = path;
    cfg.model = load_robot_model(path, choice);
    return cfg;
  }
  YAML::Node root;
  try {
    root = common::load_strict_yaml(common::read_bounded_file(path, common::kMaxConfigBytes, "config file"), path);
  } catch (const std::exception& e) {
    throw UsageError(e.what());
  }
  static const std::set<std::string> kKeys = {"robot", "stiffness_N_per_m", "direction", "resolution",
                                              "configurations"};
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (!kKeys.count(key)) {
      config_error(path, kv.first,
                   "unknown key '" + key + "' (expected robot, stiffness_N_per_m, direction, resolution, configurations)");
    }
  }
  const YAML::Node robot = root["robot"];
  if (!robot.IsScalar()) config_error(path, robot, "robot: expected a model file name");
  std::filesystem::path robot_path(robot.Scalar());
  if (robot_path.is_relative()) robot_path = std::filesystem::path(path).parent_path() / robot_path;
  cfg.robot_path = robot_path.lexically_normal().string();
  if (const std::string problem = common::regular_file_problem(cfg.robot_path); !problem.empty()) {
    config_error(path, robot, "robot: cannot open '" + cfg.robot_path + "': " + problem);
  }
  cfg.model = load_robot_model(cfg.robot_path, choice);
  const int m = cfg.model.task_dim();
  const int n = cfg.model.dof();
  if (const YAML::Node k = root["stiffness_N_per_m"]) {
    cfg.Kc = stiffness_from_yaml(path, k);
    check_stiffness_input(*cfg.Kc, m, path + ": stiffness_N_per_m");
  }
  if (const YAML::Node d = root["direction"]) cfg.direction = yaml_number_list(path, d, "direction");
  if (const YAML::Node r = root["resolution"]) {
    if (!r.IsScalar()) config_error(path, r, "resolution: expected pinv or dyn");
    cfg.resolution = parse_resolution(r.Scalar(), path + ": resolution");
  }
  if (const YAML::Node c = root["configurations"]) {
    if (!c.IsMap()) config_error(path, c, "configurations: expected a map NAME: [q1, q2, ...] (degrees)");
    for (const auto& kv : c) {
      const std::string name = kv.first.as<std::string>();
      std::vector<double> q = yaml_number_list(path, kv.second, "configurations." + name);
      if (static_cast<int>(q.size()) != n) {
        config_error(path, kv.second, "configurations." + name + ": " + std::to_string(q.size()) +
                                          " angles, the model has " + std::to_string(n) + " joints");
      }
      cfg.configurations_deg[name] = std::move(q);
    }
  }
  return cfg;
}

std::vector<FlagSpec> analysis_flags() {
  std::vector<FlagSpec> f = {
      {"--config", "FILE", true, "analysis config (robot + Kc + poses) or a bare robot model (then --kc)"},
      {"--q-deg", "a,b,...", false, "pose: joint angles in degrees (metres for prismatic), one per joint"},
      {"--pose", "NAME", false, "pose: a named configuration of the analysis config (e.g. A)"},
      {"--kc", "k11,k12,...", false, "Cartesian stiffness in N/m: m*m values row-major, or m values (diagonal)"},
      {"--direction", "dx,dy[,dz]", false, "disturbance direction (any length > 0)"},
      {"--resolution", "pinv|dyn", false, "redundancy resolution of the SFR march (default pinv)"},
      {"--json", "", false, "print one JSON object instead of text"},
  };
  for (FlagSpec& c : chain_flags()) f.push_back(std::move(c));
  return f;
}

TaskMatrix parse_stiffness(const std::string& text, int m, const std::string& what) {
  const std::vector<double> v = parse_number_list(text, what);
  TaskMatrix K = TaskMatrix::Zero(m, m);
  if (static_cast<int>(v.size()) == m * m) {
    for (int r = 0; r < m; ++r)
      for (int c = 0; c < m; ++c) K(r, c) = v[r * m + c];
  } else if (static_cast<int>(v.size()) == m) {
    for (int i = 0; i < m; ++i) K(i, i) = v[i];
  } else {
    throw UsageError(what + ": got " + std::to_string(v.size()) + " values, the task space (m = " +
                     std::to_string(m) + ") needs " + std::to_string(m * m) + " (row-major) or " +
                     std::to_string(m) + " (diagonal)");
  }
  return K;
}

double smallest_singular_value(const RobotModel& model, const JointVector& q) {
  Workspace ws(model);
  forward_kinematics(model, q, ws);
  task_jacobian(model, ws);
  const Eigen::MatrixXd J = ws.J;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
  const auto& s = svd.singularValues();
  return s.size() ? s[s.size() - 1] : 0.0;
}

AnalysisInputs resolve_analysis_inputs(const Flags& flags, bool need_direction) {
  AnalysisInputs in;
  in.config = load_analysis_config(flags.value("--config"), chain_choice(flags));
  const RobotModel& model = in.config.model;
  const int m = model.task_dim();

  if (flags.has("--kc")) {
    in.Kc = parse_stiffness(flags.value("--kc"), m, "--kc");
    check_stiffness_input(in.Kc, m, "--kc");
  } else if (in.config.Kc) {
    in.Kc = *in.config.Kc;
  } else {
    throw UsageError("--kc: required (the config " + in.config.source + " gives no stiffness_N_per_m)");
  }

  if (flags.has("--q-deg") == flags.has("--pose")) {
    throw UsageError("give the pose with exactly one of --q-deg a,b,... or --pose NAME");
  }
  if (flags.has("--q-deg")) {
    in.q0 = parse_q_deg(flags.value("--q-deg"), model);
  } else {
    in.pose_name = flags.value("--pose");
    const auto it = in.config.configurations_deg.find(in.pose_name);
    if (it == in.config.configurations_deg.end()) {
      std::string known;
      for (const auto& kv : in.config.configurations_deg) {
        if (!known.empty()) known += ", ";
        known += kv.first;
      }
      throw UsageError("--pose: no configuration '" + in.pose_name + "' in " + in.config.source +
                       " (known: " + (known.empty() ? "none" : known) + ")");
    }
    std::string text;
    for (double v : it->second) {
      if (!text.empty()) text += ',';
      text += std::to_string(v);
    }
    in.q0 = parse_q_deg(text, model, "--pose " + in.pose_name);
  }

  std::optional<std::vector<double>> dir;
  std::string dir_what = "--direction";
  if (flags.has("--direction")) {
    dir = parse_number_list(flags.value("--direction"), "--direction");
  } else if (in.config.direction) {
    dir = in.config.direction;
    dir_what = in.config.source + ": direction";
  }
  if (dir) {
    in.direction = checked_direction(*dir, model, dir_what);
  } else if (need_direction) {
    throw UsageError("--direction: required (the config " + in.config.source + " gives no default direction)");
  }

  if (flags.has("--resolution")) {
    in.resolution = parse_resolution(flags.value("--resolution"), "--resolution");
  } else if (in.config.resolution) {
    in.resolution = *in.config.resolution;
  }

  check_not_singular(model, in.q0);
  return in;
}

}  // namespace stiffrt::core::cli
