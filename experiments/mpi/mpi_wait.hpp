#pragma once
// Waiting on MPI without burning a core: OpenMPI's blocking calls poll at full speed, which on
// a machine whose cores all compute (a rank per core) takes a core from the simulations. Only
// for code compiled with MPI.
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <thread>

namespace droptort {

// Polling with nothing to do: sleep, and longer the longer nothing happens (20 us doubling
// to 1 ms), so that a message is picked up soon after a busy moment while an idle wait costs
// a few hundred wake-ups a second, not a core.
class IdleBackoff {
public:
    void idle() {
        std::this_thread::sleep_for(wait_);
        wait_ = std::min(wait_ * 2, std::chrono::microseconds(1000));
    }
    void busy() { wait_ = std::chrono::microseconds(20); }

private:
    std::chrono::microseconds wait_{20};
};

inline void mpi_wait_quietly(MPI_Request& request) {
    for (IdleBackoff backoff;;) {
        int done = 0;
        MPI_Test(&request, &done, MPI_STATUS_IGNORE);
        if (done) return;
        backoff.idle();
    }
}

}  // namespace droptort
