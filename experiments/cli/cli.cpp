// droptort: the command line (DESIGN §5). Exit codes: 0 success, 1 runtime failure,
// 2 bad usage or input (one line naming the problem).
#include "experiments/cli/cli.hpp"

#include <tbb/global_control.h>

#include <cstdio>
#include <memory>

#include "core/input_error.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/mpi/mpi_session.hpp"

namespace droptort {

int run_cli(const std::vector<std::string>& args, CliErrors errors) {
    CLI::App app{"droptort: droplet tortuosity of porous media, and searches for its maximum"};
    app.require_subcommand(1);
    GlobalOptions global;
    app.add_option("--threads", global.threads, "Worker threads (default: all cores)")
        ->check(CLI::Range(1, 4096));
    app.add_flag("--quiet", global.quiet, "Print nothing but errors");
    app.set_version_flag("--version", version_string());
    const std::vector<std::pair<std::string, Command>> commands = {
        {"generate", add_generate_command(app, global)},
        {"simulate", add_simulate_command(app, global)},
        {"search", add_search_command(app, global)},
        {"optimizers", add_optimizers_command(app, global)},
        {"sweep", add_sweep_command(app, global)},
        {"compare", add_compare_command(app, global)},
    };
    for (auto* sub : app.get_subcommands([](CLI::App*) { return true; }))
        sub->fallthrough();  // global flags are accepted after the subcommand too

    // CLI11 parses an argv; the program name first, as main() receives it.
    std::vector<std::string> storage{"droptort"};
    storage.insert(storage.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& s : storage) argv.push_back(s.data());
    try {
        app.parse(static_cast<int>(argv.size()), argv.data());
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
        if (errors == CliErrors::raise) throw InputError("", std::string(e.what()));
        std::fprintf(stderr, "droptort: %s (see --help)\n", e.what());
        return 2;
    }
    std::unique_ptr<tbb::global_control> limit;
    if (global.threads > 0)
        limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                      static_cast<std::size_t>(global.threads));
    try {
        for (const auto& [name, run] : commands)
            if (app.got_subcommand(name)) return run();
    } catch (const QuietExit& e) {
        return e.code;  // another rank failed and printed why
    } catch (const InputError& e) {
        if (errors == CliErrors::raise) throw;
        std::fprintf(stderr, "droptort: error: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        if (errors == CliErrors::raise) throw;
        std::fprintf(stderr, "droptort: failed: %s\n", e.what());
        return 1;
    }
    return 2;
}

}  // namespace droptort
