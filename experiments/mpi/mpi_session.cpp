#include "experiments/mpi/mpi_session.hpp"

#include <tbb/global_control.h>

#include <cstdlib>
#include <exception>
#include <stdexcept>

#include "core/input_error.hpp"

#if DROPTORT_MPI
#include "experiments/mpi/mpi_wait.hpp"
#endif

namespace droptort {

namespace {

int g_rank = 0, g_size = 1;
bool g_initialised = false;

// Launched by mpirun (OpenMPI), or by srun / another PMI launcher.
bool launched_by_mpi() {
    for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
        if (std::getenv(v)) return true;
    return false;
}

int exit_code_of(const std::exception_ptr& e) {
    try {
        std::rethrow_exception(e);
    } catch (const InputError&) {
        return 2;
    } catch (const QuietExit& q) {
        return q.code;
    } catch (...) {
        return 1;
    }
}

}  // namespace

MpiSession::MpiSession(int& argc, char**& argv) {
#if DROPTORT_MPI
    if (!launched_by_mpi()) return;
    // Serialized: a farm's communication runs in one thread of its own while others compute.
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided);
    g_initialised = true;
    if (provided < MPI_THREAD_SERIALIZED)
        throw std::runtime_error(
            "MPI: this MPI library cannot be called from a thread other than main");
    MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
    MPI_Comm_size(MPI_COMM_WORLD, &g_size);
#else
    (void)argc;
    (void)argv;
#endif
}

MpiSession::~MpiSession() {
#if DROPTORT_MPI
    if (!g_initialised) return;
    // Ranks that are done wait here while rank 0 writes the outputs: quietly, not in
    // MPI_Finalize's busy barrier.
    MPI_Request r;
    MPI_Ibarrier(MPI_COMM_WORLD, &r);
    mpi_wait_quietly(r);
    MPI_Finalize();
#endif
}

int mpi_rank() {
    return g_rank;
}
int mpi_size() {
    return g_size;
}

int local_slots() {
    return static_cast<int>(
        tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
}

void mpi_agree(const std::function<void()>& setup) {
    std::exception_ptr error;
    try {
        setup();
    } catch (...) {
        error = std::current_exception();
    }
#if DROPTORT_MPI
    if (g_size > 1) {
        // The lowest failing rank speaks; its exit code is every rank's.
        int mine[2] = {error ? g_rank : g_size, 0}, lowest[2] = {0, 0};
        MPI_Request r;
        MPI_Iallreduce(mine, lowest, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD, &r);
        mpi_wait_quietly(r);
        if (lowest[0] == g_size) return;
        int code = error ? exit_code_of(error) : 0;
        MPI_Ibcast(&code, 1, MPI_INT, lowest[0], MPI_COMM_WORLD, &r);
        mpi_wait_quietly(r);
        if (lowest[0] == g_rank) std::rethrow_exception(error);
        throw QuietExit{code};
    }
#endif
    if (error) std::rethrow_exception(error);
}

}  // namespace droptort
