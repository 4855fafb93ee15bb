#pragma once
// The signal policy of the processes that drive a robot (`stiffrt run`) or
// stand in for one (`stiffrt-sim`): no signal that can be caught ends the
// process without the clean stop.
//
// stop_signals() is every catchable signal whose default action would end
// the process: HUP (the ssh session or terminal closed), INT, QUIT, TERM,
// USR1, USR2, ALRM, VTALRM, PROF, XCPU (RLIMIT_CPU / RLIMIT_RTTIME), PWR,
// STKFLT, IO, TSTP (a stopped loop would leave the drives on the last
// command: Ctrl-Z stops the run cleanly instead), the real-time signals,
// and ABRT, BUS, FPE, ILL, SEGV, SYS, TRAP when another process sends them
// with kill(). The same signals raised by a fault of this process itself are
// delivered by the kernel whatever the mask (a crash stays a crash; abort()
// unblocks SIGABRT). The runtime blocks them in every thread and takes them
// with sigtimedwait on its supervising thread.
//
// Ignored, as a daemon does: PIPE and XFSZ (writes then fail with EPIPE or
// EFBIG, reported as output errors; checked_stdout.hpp), TTIN and TTOU (a
// loop in the background of a terminal is not stopped by its own output).
// CHLD, CONT, URG, WINCH keep their default (ignored); KILL and STOP cannot
// be caught.
#include <signal.h>

#include <string>

namespace stiffrt::common {

sigset_t stop_signals();

// PIPE, XFSZ, TTIN, TTOU to SIG_IGN.
void ignore_daemon_signals();

// "SIGHUP", "SIGRTMIN+3", or "signal 99".
std::string signal_name(int signo);

}  // namespace stiffrt::common
