#pragma once
// Ctrl-C for long runs (search, compare): the first SIGINT sets a flag the run polls, so it
// stops after the work in flight and keeps what it found; a second one ends the process at
// once with exit code 130.
#include <atomic>

namespace droptort {

// Clears the flag, installs the handler and returns the flag (also for Budget::cancel).
const std::atomic<bool>& install_ctrl_c();

}  // namespace droptort
