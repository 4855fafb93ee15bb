// Analysis inputs from a runtime config (runtime_config_inputs.hpp).
#include "analysis/runtime_config_inputs.hpp"

#include <cmath>
#include <filesystem>
#include <optional>
#include <vector>

#include "analysis/analysis_report.hpp"
#include "stiffrt/common/bounded_file.hpp"
#include "stiffrt/common/strict_yaml.hpp"

namespace stiffrt::core::cli {
namespace {

[[noreturn]] void fail(const std::string& file, const YAML::Node& node, const std::string& what) {
  const int line = node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
  throw UsageError(file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + what);
}

std::vector<double> numbers(const std::string& file, const YAML::Node& node, const std::string& key) {
  if (!node.IsDefined() || !node.IsSequence()) fail(file, node, key + ": expected a list of numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::optional<double> v = node[i].IsScalar() && !common::is_quoted(node[i]) ? common::yaml_number(node[i])
                                                                                      : std::nullopt;
    if (!v) fail(file, node[i], key + "[" + std::to_string(i) + "]: expected a finite decimal number");
    out.push_back(*v);
  }
  return out;
}

// controller.stiffness: m values (diagonal) or m rows of m.
TaskMatrix stiffness(const std::string& file, const YAML::Node& node, int m) {
  const std::string key = "controller.stiffness";
  if (!node.IsSequence() || node.size() == 0) fail(file, node, key + ": expected m values or m rows of m");
  TaskMatrix K = TaskMatrix::Zero(m, m);
  if (node[0].IsSequence()) {
    if (static_cast<int>(node.size()) != m) fail(file, node, key + ": " + std::to_string(node.size()) + " rows for m = " + std::to_string(m));
    for (int r = 0; r < m; ++r) {
      const std::vector<double> row = numbers(file, node[r], key + "[" + std::to_string(r) + "]");
      if (static_cast<int>(row.size()) != m) fail(file, node[r], key + ": a row of " + std::to_string(row.size()) + ", expected " + std::to_string(m));
      for (int c = 0; c < m; ++c) K(r, c) = row[c];
    }
  } else {
    const std::vector<double> d = numbers(file, node, key);
    if (static_cast<int>(d.size()) != m) fail(file, node, key + ": " + std::to_string(d.size()) + " values for m = " + std::to_string(m));
    for (int i = 0; i < m; ++i) K(i, i) = d[i];
  }
  check_stiffness_input(K, m, file + ": " + key);
  return K;
}

// yaml-cpp throws on the type of a key a const map lacks: ask IsDefined first.
bool has_map(const YAML::Node& node) { return node.IsDefined() && node.IsMap(); }
bool has_scalar(const YAML::Node& node) { return node.IsDefined() && node.IsScalar(); }

}  // namespace

bool is_runtime_config(const YAML::Node& root) { return has_map(root) && has_map(root["robot"]); }

AnalysisConfig analysis_from_runtime_config(const std::string& path, const YAML::Node& root,
                                            const ChainChoice& choice) {
  AnalysisConfig cfg;
  cfg.source = path;
  const YAML::Node robot = root["robot"];
  const YAML::Node model = robot["model"];
  if (!has_scalar(model)) fail(path, robot, "robot.model: expected a model file name");
  std::filesystem::path model_path(model.Scalar());
  if (model_path.is_relative()) model_path = std::filesystem::path(path).parent_path() / model_path;
  cfg.robot_path = model_path.lexically_normal().string();
  if (const std::string problem = common::regular_file_problem(cfg.robot_path); !problem.empty()) {
    fail(path, model, "robot.model: cannot open '" + cfg.robot_path + "': " + problem);
  }
  ChainChoice chain = choice;  // --base/--tip override the config's links
  if (chain.base_link.empty() && has_scalar(robot["base_link"])) chain.base_link = robot["base_link"].Scalar();
  if (chain.tip_link.empty() && has_scalar(robot["tip_link"])) chain.tip_link = robot["tip_link"].Scalar();
  cfg.model = load_robot_model(cfg.robot_path, chain);
  const int m = cfg.model.task_dim();

  const YAML::Node controller = root["controller"];
  if (has_map(controller) && controller["stiffness"].IsDefined()) cfg.Kc = stiffness(path, controller["stiffness"], m);
  const YAML::Node sim = root["simulation"];
  if (has_map(controller) && controller["disturbance_direction"].IsDefined()) {
    cfg.direction = numbers(path, controller["disturbance_direction"], "controller.disturbance_direction");
  } else if (has_map(sim) && has_map(sim["environment"]) && sim["environment"]["direction"].IsDefined()) {
    std::vector<double> d = numbers(path, sim["environment"]["direction"], "simulation.environment.direction");
    // The environment pushes in 3-D; a planar task takes its x y (a z push does not reach it).
    if (m == 2 && d.size() == 3 && d[2] == 0.0) d.resize(2);
    cfg.direction = d;
  }
  if (has_map(sim) && sim["initial_q"].IsDefined()) {
    std::vector<double> q = numbers(path, sim["initial_q"], "simulation.initial_q");
    if (static_cast<int>(q.size()) == cfg.model.dof()) {
      for (double& v : q) v *= 180.0 / M_PI;  // configurations are in degrees
      cfg.configurations_deg["initial"] = q;
    }
  }
  return cfg;
}

}  // namespace stiffrt::core::cli
