// The one place that turns a model path into a RobotModel, so that the
// simulator picks up core's loader (branch core-io) the moment it is merged.
#include "stiffrt/error.hpp"
#include <stdexcept>

#include "stiffrt/sim_bus/simulator.hpp"
#if __has_include("stiffrt/core/model/model_loader.hpp")
#include "stiffrt/core/model/model_loader.hpp"
#define STIFFRT_SIM_HAVE_MODEL_LOADER 1
#else
#define STIFFRT_SIM_HAVE_MODEL_LOADER 0
#endif

namespace stiffrt::sim_bus {

core::RobotModel builtin_model(const std::string& name);  // builtin_models.cpp

bool model_loader_available() noexcept { return STIFFRT_SIM_HAVE_MODEL_LOADER != 0; }

core::RobotModel load_model_file(const std::string& path, const std::string& config_source) {
  if (path.starts_with("builtin:")) {
    core::RobotModel m = builtin_model(path.substr(8));
    if (m.joints.empty()) {
      throw Error(ErrorKind::kConfig, config_source + ": model: value '" + path +
                               "': expected builtin:paper_2link, builtin:paper_4link or a model file");
    }
    return m;
  }
#if STIFFRT_SIM_HAVE_MODEL_LOADER
  return core::load_robot_model(path);
#else
  throw Error(ErrorKind::kConfig, config_source + ": model: value '" + path +
                           "': expected a builtin: model (this build has no model file loader: "
                           "stiffrt::core::load_robot_model is not merged yet)");
#endif
}

std::unique_ptr<Simulator> make_simulator(const SimConfig& config) {
  core::RobotModel model = load_model_file(config.model_path, config.source);
  drivers::JointMapConfig map = drivers::load_joint_map(config.joint_map_path);
  return std::make_unique<Simulator>(std::move(model), std::move(map), config);
}

}  // namespace stiffrt::sim_bus
