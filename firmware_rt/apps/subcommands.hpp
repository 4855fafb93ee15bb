#pragma once
// `stiffrt [SUBCOMMAND] ...`: the default is `run` (stiffrt --config FILE ...).
// A subcommand lives in its own file apps/cmd_<name>.cpp and registers itself
// with one line at namespace scope:
//
//   static const bool kRegistered = stiffrt::firmware_rt::app::register_subcommand(
//       {"replay", "re-run a recorded CAN log through the loop", run_replay});
//
// run(args) gets the arguments after the subcommand name and returns the exit
// code (0 ok, 2 bad input).
#include <functional>
#include <string>
#include <vector>

namespace stiffrt::firmware_rt::app {

struct Subcommand {
  std::string name;
  std::string summary;
  std::function<int(const std::vector<std::string>& args)> run;
};

bool register_subcommand(Subcommand command);
int dispatch(int argc, char** argv);

}  // namespace stiffrt::firmware_rt::app
