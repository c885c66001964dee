// droptort: the command line (DESIGN §5). Exit codes: 0 success, 1 runtime failure,
// 2 bad usage or input (one line naming the problem).
#include <tbb/global_control.h>

#include <cstdio>
#include <memory>

#include "core/input_error.hpp"
#include "experiments/commands.hpp"

int main(int argc, char** argv) {
    using namespace droptort;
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

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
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
    } catch (const InputError& e) {
        std::fprintf(stderr, "droptort: error: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "droptort: failed: %s\n", e.what());
        return 1;
    }
    return 2;
}
