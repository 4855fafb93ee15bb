#pragma once
// The inputs shared by the analysis subcommands (region, optimize, sweep):
// a robot model, the Cartesian stiffness Kc, the pose q0 and the disturbance
// direction, from the command line and an optional analysis config.
//
// `--config FILE` is either
//  - an analysis config (a YAML map with a `robot:` key; strict schema, an
//    unknown key is an error naming the file, line and key):
//      robot: robots/paper_2link.yaml      # model file, relative to this file
//      stiffness_N_per_m: [[1000, 200], [200, 2000]]   # Kc, m x m (optional)
//      direction: [0, -1]                   # default disturbance direction (optional)
//      resolution: pinv | dyn               # default redundancy resolution (optional)
//      configurations:                      # named poses in degrees (optional)
//        A: [10, 110]
//  - or a bare robot model (URDF or model YAML, see docs/configuration.md);
//    then --kc is required.
// Command-line flags override the config (--kc, --direction, --resolution);
// --q-deg and --pose NAME choose the pose (exactly one of them).
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cli.hpp"
#include "stiffrt/core/model/model_loader.hpp"
#include "stiffrt/core/model/robot_model.hpp"
#include "stiffrt/core/feasibility/sfr.hpp"
#include "stiffrt/core/model/types.hpp"

namespace stiffrt::core::cli {

struct AnalysisConfig {
  std::string source;      // the --config file
  std::string robot_path;  // the model file actually loaded
  RobotModel model;
  std::optional<TaskMatrix> Kc;               // N/m (N·m/rad rotational)
  std::optional<std::vector<double>> direction;
  std::optional<RedundancyResolution> resolution;
  std::map<std::string, std::vector<double>> configurations_deg;  // name → q (deg / m)
};

// Reads an analysis config or a bare model; throws UsageError / ModelError
// naming the file, key and value. `choice` picks the chain of a URDF-based
// model (--base/--tip); empty keeps the model file's own choice.
AnalysisConfig load_analysis_config(const std::string& path, const ChainChoice& choice = {});

// --base LINK / --tip LINK (either may be absent) as a chain choice.
ChainChoice chain_choice(const Flags& flags);

// The two flag specs, for subcommands with their own flag tables.
std::vector<FlagSpec> chain_flags();

// The flags every analysis subcommand takes (append your own).
std::vector<FlagSpec> analysis_flags();

struct AnalysisInputs {
  AnalysisConfig config;
  TaskMatrix Kc;            // checked SPD, m x m
  JointVector q0;           // rad (m for prismatic)
  std::string pose_name;    // --pose NAME, or "" for --q-deg
  TaskVector direction;     // unit, m entries (a 3-vector is padded with zero rotation for 6-D tasks)
  RedundancyResolution resolution = RedundancyResolution::kMoorePenrose;
};

// Resolves --config, --kc, --q-deg/--pose, --direction, --resolution into
// checked inputs. `need_direction`: error when none is given anywhere.
// Throws UsageError for a Kc that is not SPD or of the wrong size, a
// direction of zero length or the wrong dimension, a wrong joint count, an
// unknown pose name, and a singular pose (J loses rank at q0).
AnalysisInputs resolve_analysis_inputs(const Flags& flags, bool need_direction = true);

// "1000,200,200,2000" (m² values, row-major) or "1000,2000" (m values: diagonal).
TaskMatrix parse_stiffness(const std::string& text, int m, const std::string& what);

// Smallest singular value of J at q (to report singular poses).
double smallest_singular_value(const RobotModel& model, const JointVector& q);

}  // namespace stiffrt::core::cli
