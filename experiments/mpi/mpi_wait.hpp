#pragma once
// Waiting on an MPI request without burning a core: OpenMPI's blocking calls poll at full
// speed, which on a machine whose cores all compute (a rank per core) takes a core from the
// simulations. Only for code compiled with MPI.
#include <mpi.h>

#include <chrono>
#include <thread>

namespace droptort {

inline void mpi_wait_quietly(MPI_Request& request) {
    for (int done = 0;;) {
        MPI_Test(&request, &done, MPI_STATUS_IGNORE);
        if (done) return;
        std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
}

}  // namespace droptort
