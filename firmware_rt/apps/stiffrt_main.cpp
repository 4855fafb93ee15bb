// stiffrt: the 1 kHz runtime. Subcommands register themselves (subcommands.hpp);
// without one, `run` is meant.
#include "stiffrt/common/checked_stdout.hpp"
#include "stiffrt/common/signal_policy.hpp"
#include "subcommands.hpp"

int main(int argc, char** argv) {
  // Before anything is written: a closed stdout is EPIPE (an output error,
  // exit 3), never a SIGPIPE that ends the loop without its stop.
  stiffrt::common::install_checked_stdout();
  stiffrt::common::ignore_daemon_signals();
  return stiffrt::common::finish_stdout("stiffrt", stiffrt::firmware_rt::app::dispatch(argc, argv));
}
