#pragma once
// The analysis inputs a runtime config already holds (the file `stiffrt
// --config` runs), so that `stiffrt-analyze region/optimize --config
// config/demo_*.yaml` analyses what the demo runs:
//   robot.model (+ base_link/tip_link)   the model, relative to the config
//   controller.stiffness                 Kc: m values (diagonal) or m x m rows
//   controller.disturbance_direction,    the direction, in this order of
//   else simulation.environment.direction  preference (a push along x y z on a
//                                        planar task keeps x y)
//   simulation.initial_q (rad)           the configuration "initial" (degrees)
// Only these keys are read; the runtime's own reader checks the rest when it
// runs the file. Errors name the file, line and key (UsageError).
#include <string>

#include <yaml-cpp/yaml.h>

#include "analysis/analysis_setup.hpp"

namespace stiffrt::core::cli {

// A runtime config: `robot:` is a map (an analysis config's is a file name).
bool is_runtime_config(const YAML::Node& root);

AnalysisConfig analysis_from_runtime_config(const std::string& path, const YAML::Node& root,
                                            const ChainChoice& choice);

}  // namespace stiffrt::core::cli
