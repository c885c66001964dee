#pragma once
// The droptort command line as a function, so that a host (main(), the Python module) runs a
// subcommand in-process through exactly the code path of the executable.
#include <string>
#include <vector>

namespace droptort {

enum class CliErrors {
    print,  // the executable: print one line to stderr and return 2 (input) or 1 (runtime)
    raise,  // a host: let InputError (also for bad flags) and other exceptions propagate
};

// args without the program name, e.g. {"search", "--quiet", "--out", "dir"}. Returns the
// subcommand's exit code (0 success, 130 interrupted by Ctrl-C, ...).
int run_cli(const std::vector<std::string>& args, CliErrors errors = CliErrors::print);

}  // namespace droptort
