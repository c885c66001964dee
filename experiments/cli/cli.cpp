// droptort: the command line (docs/formats.md). Exit codes: 0 success, 1 runtime failure,
// 2 bad usage or input (one line naming the problem).
#include "experiments/cli/cli.hpp"

#include <tbb/global_control.h>

#include <algorithm>
#include <cstdio>
#include <memory>

#include "core/input_error.hpp"
#include "core/nearest_name.hpp"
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
        {"atlas", add_atlas_command(app, global)},
        {"reference", add_reference_command(app, global)},
    };
    // Unknown arguments are collected, not refused by CLI11, so that the error can name the
    // nearest valid flag.
    app.allow_extras();
    for (auto* sub : app.get_subcommands([](CLI::App*) { return true; })) {
        sub->fallthrough();  // global flags are accepted after the subcommand too
        sub->allow_extras();
    }

    // CLI11 parses an argv; the program name first, as main() receives it.
    std::vector<std::string> storage{"droptort"};
    storage.insert(storage.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& s : storage) argv.push_back(s.data());
    auto usage_error = [&](const std::string& message) {
        if (errors == CliErrors::raise) throw InputError("", message);
        std::fprintf(stderr, "droptort: %s (see --help)\n", message.c_str());
        return 2;
    };
    std::vector<std::string> command_names;
    for (const auto& [name, run] : commands) command_names.push_back(name);
    // The subcommand is the first argument that is neither a global flag nor its value.
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        if (a == "--threads") {
            ++i;
            continue;
        }
        if (a.rfind("-", 0) == 0) continue;
        if (std::find(command_names.begin(), command_names.end(), a) == command_names.end())
            return usage_error("unknown command \"" + a + "\"" + did_you_mean(a, command_names) +
                               "; commands: " + name_list(command_names));
        break;
    }
    try {
        app.parse(static_cast<int>(argv.size()), argv.data());
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
        return usage_error(e.what());
    }
    // An argument nobody took: a mistyped flag, named with the nearest one the command has.
    if (const std::vector<std::string> rest = app.remaining(true); !rest.empty()) {
        const std::vector<CLI::App*> subs = app.get_subcommands();
        std::vector<std::string> flags;
        for (const CLI::App* a : {subs.empty() ? nullptr : static_cast<const CLI::App*>(subs.front()),
                                  static_cast<const CLI::App*>(&app)})
            if (a)
                for (const CLI::Option* o : a->get_options())
                    for (const std::string& n : o->get_lnames()) flags.push_back("--" + n);
        const std::string& bad = rest.front();
        return usage_error(std::string(bad.rfind("-", 0) == 0 ? "unknown flag " : "unexpected argument ") + bad +
                           (subs.empty() ? "" : " for " + subs.front()->get_name()) + did_you_mean(bad, flags));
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
