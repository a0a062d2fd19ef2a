// SIGINT and SIGTERM ask a long run to stop at the next step, write its state and exit; a
// second one ends the process at once.
#pragma once

namespace gouge {

void install_stop_handlers();
bool stop_requested();
int stop_signal();  // the signal that asked to stop (0: none)

}  // namespace gouge
