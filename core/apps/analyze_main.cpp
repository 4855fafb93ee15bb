// stiffrt-analyze: offline analysis of a robot model. Dispatches to the
// subcommands registered by the cmd_*.cpp files of this folder.
#include <iostream>
#include <string>
#include <vector>

#include "cli.hpp"

namespace {

void print_usage(std::ostream& os) {
  os << "usage: stiffrt-analyze <command> [flags]   (stiffrt-analyze <command> --help for its flags)\n\ncommands:\n";
  for (const auto& c : stiffrt::core::cli::subcommands()) {
    std::string name = "  " + c.name;
    if (name.size() < 14) name.resize(14, ' ');
    os << name << " " << c.summary << "\n";
  }
  os << "\nexit codes: 0 ok, 2 bad input (flags, numbers, unreadable file, bad model)\n";
}

}  // namespace

int main(int argc, char** argv) {
  namespace cli = stiffrt::core::cli;
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    std::cerr << "stiffrt-analyze: error: no command given (try stiffrt-analyze --help)\n";
    return cli::kExitBadInput;
  }
  if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    print_usage(std::cout);
    return cli::kExitOk;
  }
  for (const auto& c : cli::subcommands()) {
    if (c.name == args[0]) {
      const std::vector<std::string> rest(args.begin() + 1, args.end());
      return cli::run_guarded(c.name, [&] { return c.run(rest); });
    }
  }
  std::string known;
  for (const auto& c : cli::subcommands()) known += (known.empty() ? "" : ", ") + c.name;
  std::cerr << "stiffrt-analyze: error: unknown command '" << args[0] << "' (commands: " << known << ")\n";
  return cli::kExitBadInput;
}
