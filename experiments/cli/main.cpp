// droptort: the command line (docs/formats.md); the commands themselves are in experiments/cli/cli.cpp.
#include <string>
#include <vector>

#include "experiments/cli/cli.hpp"
#include "experiments/mpi/mpi_session.hpp"

int main(int argc, char** argv) {
    // MPI only when started by mpirun or srun; finalised after the command returns.
    droptort::MpiSession mpi(argc, argv);
    return droptort::run_cli(std::vector<std::string>(argv + 1, argv + argc));
}
