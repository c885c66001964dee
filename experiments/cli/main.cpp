// droptort: the command line (DESIGN §5); the commands themselves are in experiments/cli/cli.cpp.
#include <string>
#include <vector>

#include "experiments/cli/cli.hpp"

int main(int argc, char** argv) {
    return droptort::run_cli(std::vector<std::string>(argv + 1, argv + argc));
}
