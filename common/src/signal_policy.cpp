#include "stiffrt/common/signal_policy.hpp"

#include <cstring>

namespace stiffrt::common {

sigset_t stop_signals() {
  sigset_t set;
  sigemptyset(&set);
  for (const int s : {SIGHUP, SIGINT, SIGQUIT, SIGTERM, SIGUSR1, SIGUSR2, SIGALRM, SIGVTALRM, SIGPROF, SIGXCPU,
                      SIGPWR, SIGSTKFLT, SIGIO, SIGTSTP, SIGABRT, SIGBUS, SIGFPE, SIGILL, SIGSEGV, SIGSYS, SIGTRAP}) {
    sigaddset(&set, s);
  }
  // SIGRTMIN, not 32: the C library keeps the first real-time signals for
  // itself (thread cancellation, setxid) and refuses to block them.
  for (int s = SIGRTMIN; s <= SIGRTMAX; ++s) sigaddset(&set, s);
  return set;
}

void ignore_daemon_signals() {
  for (const int s : {SIGPIPE, SIGXFSZ, SIGTTIN, SIGTTOU}) ::signal(s, SIG_IGN);
}

std::string signal_name(int signo) {
  if (signo >= SIGRTMIN && signo <= SIGRTMAX) {
    return signo == SIGRTMIN ? "SIGRTMIN" : "SIGRTMIN+" + std::to_string(signo - SIGRTMIN);
  }
  if (const char* abbrev = ::sigabbrev_np(signo); abbrev != nullptr) return std::string("SIG") + abbrev;
  return "signal " + std::to_string(signo);
}

}  // namespace stiffrt::common
