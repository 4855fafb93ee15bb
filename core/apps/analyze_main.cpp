// stiffrt-analyze: offline analysis of a robot model. Dispatches to the
// subcommands registered by the cmd_*.cpp files of this folder.
#include <iostream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "stiffrt/common/checked_stdout.hpp"
#include "stiffrt/common/output_file.hpp"

namespace {

void print_usage(std::ostream& os) {
  os << "usage: stiffrt-analyze <command> [flags]   (stiffrt-analyze <command> --help for its flags)\n\ncommands:\n";
  for (const auto& c : stiffrt::core::cli::subcommands()) {
    std::string name = "  " + c.name;
    if (name.size() < 14) name.resize(14, ' ');
    os << name << " " << c.summary << "\n";
  }
  os << "\nexit codes: 0 ok, 2 bad input (flags, numbers, unreadable file, bad model), 3 output lost\n"
        "(stdout or an --svg file could not be written: closed pipe, full disk, FIFO without reader),\n"
        "130 map stopped by SIGINT or SIGTERM (the points finished before the stop are written)\n";
}

}  // namespace

int run(int argc, char** argv) {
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

// Every command's text, --json and --svg output is checked: lost output is
// exit 3 naming stdout or the file (checked_stdout.hpp, output_file.hpp).
int main(int argc, char** argv) {
  stiffrt::common::install_checked_stdout();
  return stiffrt::common::finish_stdout("stiffrt-analyze", run(argc, argv));
}
