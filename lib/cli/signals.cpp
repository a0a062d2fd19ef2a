#include "cli/signals.hpp"

#include <csignal>

namespace gouge {

namespace {
// A signal handler can only communicate through a flag of this type.
volatile std::sig_atomic_t stop_flag = 0;
// The first signal asks for a clean stop; a second one of either kind ends the process at
// once (the default action), so that a tool blocked in a system call can still be stopped.
extern "C" void on_stop_signal(int sig) {
  stop_flag = sig;
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}
}  // namespace

void install_stop_handlers() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

bool stop_requested() { return stop_flag != 0; }
int stop_signal() { return stop_flag; }

}  // namespace gouge
