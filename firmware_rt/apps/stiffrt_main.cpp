// stiffrt: the 1 kHz runtime. Subcommands register themselves (subcommands.hpp);
// without one, `run` is meant.
#include "subcommands.hpp"

int main(int argc, char** argv) { return stiffrt::firmware_rt::app::dispatch(argc, argv); }
