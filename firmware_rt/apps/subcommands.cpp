#include "subcommands.hpp"

#include <iostream>
#include <map>

#include "flags.hpp"

namespace stiffrt::firmware_rt::app {
namespace {

std::map<std::string, Subcommand>& registry() {
  static std::map<std::string, Subcommand> commands;
  return commands;
}

}  // namespace

bool register_subcommand(Subcommand command) {
  const std::string name = command.name;
  return registry().emplace(name, std::move(command)).second;
}

int dispatch(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  // A first argument that is not a flag names the subcommand; otherwise `run`.
  std::string name = "run";
  if (!args.empty() && !args[0].starts_with("-")) {
    name = args[0];
    args.erase(args.begin());
  }
  const auto it = registry().find(name);
  if (it == registry().end()) {
    std::cerr << "stiffrt: error: unknown subcommand '" << name << "'; expected one of:";
    for (const auto& [n, c] : registry()) std::cerr << " " << n;
    std::cerr << " (try stiffrt --help)\n";
    return kExitUsage;
  }
  return it->second.run(args);
}

}  // namespace stiffrt::firmware_rt::app
