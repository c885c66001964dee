#pragma once
// Ctrl-C for long runs (search, compare): the first SIGINT sets a flag the run polls, so it
// stops after the work in flight and keeps what it found; a second one ends the process at
// once with exit code 130.
#include <atomic>

namespace droptort {

// Clears the flag, installs the handler and returns the flag (also for Budget::cancel).
const std::atomic<bool>& install_ctrl_c();

// For a host that owns SIGINT itself (the Python interpreter): while hosted, install_ctrl_c
// only clears the flag and leaves the signal handlers alone; the host sets the flag with
// request_ctrl_c_stop() when it sees a Ctrl-C, so a second Ctrl-C never ends the host.
void set_ctrl_c_hosted(bool hosted);
void request_ctrl_c_stop();

}  // namespace droptort
