#pragma once
// MPI for the whole process: initialised in main() only when an MPI launcher (mpirun, srun)
// started it, so the same binary run by hand never touches MPI and behaves exactly as
// without it. Rank 0 reads checkpoints and writes every output; the other ranks compute.
#include <functional>

namespace droptort {

class MpiSession {
  public:
    MpiSession(int& argc, char**& argv);
    ~MpiSession();  // waits for every rank without spinning, then MPI_Finalize
    MpiSession(const MpiSession&) = delete;
    MpiSession& operator=(const MpiSession&) = delete;
};

// 0 and 1 when MPI is not in use (not compiled in, or no launcher).
int mpi_rank();
int mpi_size();
inline bool mpi_root() {
    return mpi_rank() == 0;
}
// More than one rank: the commands distribute their work (otherwise they run as before).
inline bool mpi_distributed() {
    return mpi_size() > 1;
}

// A rank that leaves a collective step because another rank failed: run_cli returns 'code'
// without printing (the failing rank printed the one-line error).
struct QuietExit {
    int code;
};

// Runs 'setup' (reading inputs, checking the output folder) on every rank and makes all ranks
// agree: if it threw anywhere, the lowest failing rank rethrows its exception (printed by
// run_cli as without MPI: one line, exit 2 for bad input) and every other rank throws
// QuietExit with that exit code. Without MPI it simply runs 'setup'.
void mpi_agree(const std::function<void()>& setup);

// This rank's TBB thread limit (--threads, or all cores): how many work units it runs at once.
int local_slots();

}  // namespace droptort
