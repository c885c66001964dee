#pragma once
// The droptort subcommands. Each registers its flags on the CLI11 app and returns the
// function that runs it once parsing succeeded; errors are thrown (InputError -> exit 2).
#include <CLI/CLI.hpp>

#include <functional>
#include <string>

#include "core/version.hpp"

namespace droptort {

struct GlobalOptions {
    int threads = 0;  // 0: all cores
    bool quiet = false;
};

using Command = std::function<int()>;

Command add_generate_command(CLI::App& app, const GlobalOptions& global);
Command add_simulate_command(CLI::App& app, const GlobalOptions& global);
Command add_search_command(CLI::App& app, const GlobalOptions& global);
Command add_optimizers_command(CLI::App& app, const GlobalOptions& global);
Command add_sweep_command(CLI::App& app, const GlobalOptions& global);
Command add_compare_command(CLI::App& app, const GlobalOptions& global);
Command add_reference_command(CLI::App& app, const GlobalOptions& global);
Command add_atlas_command(CLI::App& app, const GlobalOptions& global);


}  // namespace droptort
