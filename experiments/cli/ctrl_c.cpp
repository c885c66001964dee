#include "experiments/cli/ctrl_c.hpp"

#include <csignal>
#include <cstdlib>

namespace droptort {

namespace {

std::atomic<bool> g_interrupted{false};
std::atomic<bool> g_hosted{false};

extern "C" void on_sigint(int) {
    if (g_interrupted.exchange(true)) std::_Exit(130);  // a second Ctrl-C ends at once
}

}  // namespace

const std::atomic<bool>& install_ctrl_c() {
    g_interrupted = false;
    if (g_hosted) return g_interrupted;
    struct sigaction sa {};
    sa.sa_handler = on_sigint;
    sigaction(SIGINT, &sa, nullptr);
    return g_interrupted;
}

void set_ctrl_c_hosted(bool hosted) { g_hosted = hosted; }

void request_ctrl_c_stop() { g_interrupted = true; }

}  // namespace droptort
