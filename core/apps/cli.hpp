#pragma once
// Shared helpers of the stiffrt-analyze subcommands: flag parsing with
// unknown-flag errors, number lists, JSON conversion, the subcommand
// registry and the one-line-error/exit-2 guard. A new subcommand is one file
// cmd_<name>.cpp in this folder (picked up by CMake) that calls
// register_subcommand() from a namespace-scope initialiser.
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "stiffrt/core/model/robot_model.hpp"

namespace stiffrt::core::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitBadInput = 2;  // usage, unreadable file, bad model, bad numbers
// `map` stopped by SIGINT or SIGTERM (128 + SIGINT, as a shell reports it):
// the rows finished before the stop are written.
inline constexpr int kExitInterrupted = 130;

// Bad command-line input; run_guarded prints it as one line and exits 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct FlagSpec {
  std::string name;        // with dashes: "--config"
  std::string value_name;  // empty: a switch without a value (e.g. "--json")
  bool required = false;
  std::string help;
};

// Parsed flags: "--name value", "--name=value" or a bare switch.
class Flags {
 public:
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  // The value of a flag that takes one; UsageError when it was not given.
  const std::string& value(const std::string& name) const;

 private:
  friend Flags parse_flags(const std::vector<std::string>&, const std::vector<FlagSpec>&);
  std::map<std::string, std::string> values_;
};

// Throws UsageError for an unknown flag, a flag given twice, a missing value,
// a stray positional argument or a missing required flag. "--help" is always
// accepted (check flags.has("--help") before anything else).
Flags parse_flags(const std::vector<std::string>& args, const std::vector<FlagSpec>& spec);

// True when the flags ask for --help: usage() is then printed on stdout and
// the subcommand returns kExitOk without doing anything else.
bool printed_help(const Flags& flags, std::string (*usage)());

// The flag table as usage text, one flag a line.
std::string flags_usage(const std::vector<FlagSpec>& spec);

// "1, 2.5,-3" → {1, 2.5, -3}; UsageError naming `flag` and the bad item.
std::vector<double> parse_number_list(const std::string& text, const std::string& flag);

// --q-deg: one value per joint of `model`: degrees for revolute joints
// (returned in radians), metres for prismatic joints (returned as given).
JointVector parse_q_deg(const std::string& text, const RobotModel& model, const std::string& flag = "--q-deg");

// Eigen → JSON: a vector becomes a flat array, a matrix an array of rows.
template <typename Derived>
nlohmann::json to_json(const Eigen::MatrixBase<Derived>& m) {
  nlohmann::json out = nlohmann::json::array();
  if (m.cols() == 1) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) out.push_back(m(i, 0));
    return out;
  }
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    out.push_back(row);
  }
  return out;
}

// "planar_xy" / "position_3d" / "pose_6d" (the YAML names).
std::string task_name(TaskSpace task);

// Runs `body`; any exception becomes "stiffrt-analyze <command>: error: <what>"
// on stderr (one line) and exit code 2, a common::OutputError (an --svg file
// that could not be written) exit code 3.
int run_guarded(const std::string& command, const std::function<int()>& body);

struct Subcommand {
  std::string name;     // "model"
  std::string summary;  // one line for the command list
  std::function<int(const std::vector<std::string>& args)> run;  // args after the name
};

// Adds a subcommand (call from a static initialiser); returns true.
bool register_subcommand(Subcommand command);
// Registered subcommands, sorted by name.
std::vector<Subcommand> subcommands();

}  // namespace stiffrt::core::cli
