// droptort search: the flags of a search session (search/search_session.hpp), its folder
// (experiments/search/search_folder.hpp), the progress line and Ctrl-C; nothing else.
#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <thread>

#include "core/input_error.hpp"
#include "core/json_file.hpp"
#include "core/json_object.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/cli/ctrl_c.hpp"
#include "experiments/cli/progress_line.hpp"
#include "experiments/mpi/candidates_over_ranks.hpp"
#include "experiments/mpi/mpi_session.hpp"
#include "experiments/search/search_folder.hpp"
#include "search/registry.hpp"
#include "search/search_config.hpp"
#include "search/search_session.hpp"

namespace droptort {

namespace fs = std::filesystem;

namespace {

struct SearchFlags {
    std::string config, medium, optimizer, objective, out = "out/search";
    long evaluations = 0;
    double seconds = -1.0;
    double cpu_seconds = -1.0;
    int starts = 0;
    double jitter = -1.0;
    int inlet_starts = -1;  // -1: not given
    int held_out_starts = 0;  // 0: not given
    std::uint64_t seed = 0;
    bool seed_given = false;
    bool resume = false;
    bool print_config = false;
};

// The flags that set a config field, by the field's path, for error messages.
const char* flag_of(const std::string& field) {
    static const std::pair<const char*, const char*> table[] = {
        {"objective.kind", "--objective"},       {"objective.starts", "--starts"},
        {"objective.jitter", "--jitter"},        {"objective.inlet_starts", "--inlet-starts"},
        {"robustness.starts", "--held-out-starts"}, {"optimizer", "--optimizer"},
    };
    for (const auto& [path, flag] : table)
        if (field == path) return flag;
    return nullptr;
}

// The config --config and the flags give (without --resume's saved config): the flags are
// written into the document, which is then read once, strictly, so that a flag meets the same
// checks as the field it sets (a robust objective's --starts with --objective single is an
// error naming --starts, not a silent drop).
SearchConfig config_from_flags(const SearchFlags& f) {
    nlohmann::json j = f.config.empty() ? nlohmann::json::object() : read_json_file(f.config, "--config");
    if (!j.is_object()) return search_config_from_json(j, f.config);  // the reader's own error
    std::vector<std::string> set;  // the fields the flags set
    auto put = [&](nlohmann::json& section, const char* key, const char* path, nlohmann::json v) {
        section[key] = std::move(v);
        set.emplace_back(path);
    };
    if (!f.medium.empty()) j["medium"] = f.medium;
    if (!f.optimizer.empty()) put(j, "optimizer", "optimizer", f.optimizer);
    if (!f.objective.empty() || f.starts || f.jitter >= 0.0 || f.inlet_starts >= 0) {
        if (!j.contains("objective")) j["objective"] = nlohmann::json::object();
        nlohmann::json& ob = j["objective"];
        if (ob.is_object()) {
            if (!f.objective.empty()) put(ob, "kind", "objective.kind", f.objective);
            if (f.starts) {
                put(ob, "starts", "objective.starts", f.starts);
                // Offsets a config stores for another K are drawn afresh.
                if (ob.contains("offsets") && ob["offsets"].is_array() && static_cast<int>(ob["offsets"].size()) != f.starts)
                    ob.erase("offsets");
            }
            if (f.jitter >= 0.0) put(ob, "jitter", "objective.jitter", f.jitter);
            if (f.inlet_starts >= 0) {
                put(ob, "inlet_starts", "objective.inlet_starts", f.inlet_starts);
                if (ob.contains("inlet_offsets") && ob["inlet_offsets"].is_array() &&
                    static_cast<int>(ob["inlet_offsets"].size()) != f.inlet_starts)
                    ob.erase("inlet_offsets");
            }
        }
    }
    if (f.held_out_starts) {
        if (!j.contains("robustness")) j["robustness"] = nlohmann::json::object();
        if (j["robustness"].is_object()) put(j["robustness"], "starts", "robustness.starts", f.held_out_starts);
    }
    if (f.seed_given) j["seed"] = f.seed;
    try {
        return search_config_from_json(j, "");
    } catch (const InputError& e) {
        // A field a flag set is named by the flag; the others by their path in the file.
        if (std::find(set.begin(), set.end(), e.field()) != set.end()) throw e.renamed(flag_of(e.field()));
        throw f.config.empty() || e.field().empty() ? e : e.renamed(f.config + ": " + e.field());
    }
}

// --resume: the saved config. A search flag may be repeated with the saved value (so the
// command that started the search, with --resume added, continues it); a different value is
// an error naming the flag. Only the budget (--evaluations, --time, --cpu-time) may change.
SearchConfig resume_config(const SearchFlags& f, const fs::path& out) {
    SearchConfig c = saved_search_config(out);
    auto differs = [](const char* flag, const std::string& saved, const std::string& given) {
        return InputError(flag, "differs from the saved search (saved " + saved + ", given " + given +
                                    "); --resume may change only --evaluations, --time and --cpu-time");
    };
    auto quoted = [](const std::string& s) { return "\"" + s + "\""; };
    if (c.objective.kind == "single" && f.objective.empty()) {
        // The robust objective's flags against a saved single objective: ignored flags are errors.
        for (const auto& [given, flag] : {std::pair{f.starts != 0, "--starts"}, std::pair{f.jitter >= 0.0, "--jitter"},
                                           std::pair{f.inlet_starts >= 0, "--inlet-starts"}})
            if (given) throw InputError(flag, "is not used with these settings (it applies only with kind robust): remove it");
    }
    if (!f.optimizer.empty() && f.optimizer != c.optimizer) throw differs("--optimizer", quoted(c.optimizer), quoted(f.optimizer));
    if (!f.objective.empty() && f.objective != c.objective.kind)
        throw differs("--objective", quoted(c.objective.kind), quoted(f.objective));
    if (f.starts && f.starts != c.objective.starts)
        throw differs("--starts", std::to_string(c.objective.starts), std::to_string(f.starts));
    if (f.jitter >= 0.0 && f.jitter != c.objective.jitter)
        throw differs("--jitter", number_text(c.objective.jitter), number_text(f.jitter));
    if (f.inlet_starts >= 0 && f.inlet_starts != c.objective.inlet_starts)
        throw differs("--inlet-starts", std::to_string(c.objective.inlet_starts), std::to_string(f.inlet_starts));
    if (f.held_out_starts && f.held_out_starts != c.robustness.starts)
        throw differs("--held-out-starts", std::to_string(c.robustness.starts), std::to_string(f.held_out_starts));
    if (f.seed_given && f.seed != c.seed) throw differs("--seed", std::to_string(c.seed), std::to_string(f.seed));
    if (!f.config.empty() || !f.medium.empty()) {
        // What --config and the flags given resolve to must be the saved search: a flag the
        // search was started with is repeated too (an absent flag does not mean "as saved"
        // here, or an edited config could pass unnoticed).
        const SearchConfig given = config_from_flags(f);
        const std::string hint = "; repeat the flags the search was started with (--resume may change only "
                                 "--evaluations, --time and --cpu-time)";
        // The media by content, whatever file (or embedded default) they come from.
        check_same_medium(resolve_medium(c), resolve_medium(given), f.medium.empty() ? "--config" : "--medium",
                          (f.medium.empty() ? std::string(" (a --medium flag too?)") : std::string()) + hint);
        if (!f.config.empty()) check_same_search(c, given, "--config", hint);
    }
    return c;
}

// The config of this run: a fresh one from --config and flags, or on --resume the saved one
// with only the budget extendable.
SearchConfig resolve_config(const SearchFlags& f, const fs::path& out) {
    SearchConfig c = f.resume ? resume_config(f, out) : config_from_flags(f);
    if (f.evaluations) {
        c.evaluations = f.evaluations;
        c.evaluations_given = true;
    }
    if (f.seconds >= 0.0) c.seconds = f.seconds;
    if (f.cpu_seconds >= 0.0) c.cpu_seconds = f.cpu_seconds;
    apply_budget_defaults(c);  // --time or --cpu-time alone: no evaluation limit
    try {
        resolve_optimizer_settings(c);
    } catch (const InputError& e) {
        if (e.field() == "optimizer" && !f.optimizer.empty()) throw e.renamed("--optimizer");
        // Settings from a file are named with the file, as config_from_flags names its fields.
        if (!f.config.empty() && !f.resume && e.field().rfind("optimizer", 0) == 0) throw e.renamed(f.config + ": " + e.field());
        throw;
    }
    return c;
}

}  // namespace

Command add_search_command(CLI::App& app, const GlobalOptions& global) {
    auto* cmd = app.add_subcommand("search", "Search a grain layout of maximum droplet tortuosity");
    auto f = std::make_shared<SearchFlags>();
    cmd->add_option("--config", f->config, "Search config JSON (droptort.search/1); flags override it");
    cmd->add_option("--medium", f->medium, "Starting medium JSON (default: the embedded medium, phi 0.7, r 0.05, seed 1)");
    cmd->add_option("--optimizer", f->optimizer, "Optimizer name (droptort optimizers); default " + SearchConfig{}.optimizer);
    cmd->add_option("--evaluations", f->evaluations,
                    "Evaluation budget (default " + std::to_string(SearchConfig{}.evaluations) +
                        "; none with a time budget alone)")->check(CLI::Range(1L, 1000000000L));
    cmd->add_option("--time", f->seconds, "Wall-time budget in seconds (0: none); with --evaluations whichever comes first")->check(CLI::Range(0.0, 1e7));
    cmd->add_option("--cpu-time", f->cpu_seconds,
                    "CPU-time budget: the process's CPU seconds, all threads (0: none; 5 minutes on 2 cores: 600); "
                    "unlike --time, not shortened by other work on the machine")
        ->check(CLI::Range(0.0, 1e8));
    cmd->add_option("--objective", f->objective, "single (the paper's, one start) or robust (default)");
    cmd->add_option("--starts", f->starts,
                    "Robust objective: K starts at the middle (default " + std::to_string(ObjectiveSettings{}.starts) + ")")
        ->check(CLI::Range(1, 4096));
    cmd->add_option("--jitter", f->jitter, "Robust objective: start jitter epsilon")->check(CLI::Range(0.0, 0.5));
    cmd->add_option("--inlet-starts", f->inlet_starts,
                    "Robust objective: M more starts across the whole top width (default " +
                        std::to_string(ObjectiveSettings{}.inlet_starts) + ")")
        ->check(CLI::Range(0, 4096));
    cmd->add_option("--held-out-starts", f->held_out_starts,
                    "Held-out report: N fresh starts per level (robustness.starts, default 50)")
        ->check(CLI::Range(1, 100000));
    cmd->add_option("--seed", f->seed, "Seed of the search (offsets, optimizer)")->each([f](const std::string&) {
        f->seed_given = true;
    });
    cmd->add_option("--out", f->out, "Output folder")->capture_default_str();
    cmd->add_flag("--resume", f->resume, "Continue the search saved in --out (its own flags may be repeated with the saved values)");
    cmd->add_flag("--print-config", f->print_config,
                  "Print the resolved config (every default filled in) as JSON and exit: the config this search runs");
    return [f, &global]() {
        const fs::path out(f->out);
        if (f->print_config) {
            const SearchConfig c = resolve_config(*f, out);
            std::printf("%s\n", search_config_to_json(c).dump(1).c_str());
            return 0;
        }
        // Every rank resolves the config and medium and builds the same session (and so the
        // same objective); rank 0 alone checks the folder, reads the checkpoint and writes.
        std::unique_ptr<SearchSession> session;
        std::unique_ptr<SearchFolder> folder;
        std::vector<EvalRecord> replay;
        mpi_agree([&] {
            SearchConfig c = resolve_config(*f, out);
            session = std::make_unique<SearchSession>(c, resolve_medium(c));
            if (!mpi_root()) return;
            folder = std::make_unique<SearchFolder>(out, f->resume);
            replay = folder->open(*session);
        });
        // MPI: the evaluator's batches go to every rank, candidate by candidate.
        std::unique_ptr<CandidatesOverRanks> ranks;
        if (mpi_distributed()) {
            ranks = std::make_unique<CandidatesOverRanks>(session->objective());
            if (!mpi_root()) {
                ranks->serve();
                return 0;
            }
        }
        const SearchConfig& c = session->config();
        const long replayed = static_cast<long>(replay.size());
        const double t_begin = replay.empty() ? 0.0 : replay.back().wall;  // the resumed run's clock starts there
        const double cpu_begin = replay.empty() ? 0.0 : replay.back().cpu;
        session->resume(std::move(replay));
        session->set_farm(ranks.get());
        session->set_hooks(folder->hooks());

        // Ctrl-C from here on stops the search after the batch in flight and keeps the best; the
        // progress thread watches for it and shows a live line unless --quiet.
        const std::atomic<bool>& interrupted = install_ctrl_c();
        std::atomic<bool> done{false};
        std::thread progress_thread([&] {
            std::optional<ProgressLine> line;
            if (!global.quiet) line.emplace(ProgressLine::for_stderr());
            const bool unlimited = c.evaluations >= kUnlimitedEvaluations;
            for (bool last = false; !last;) {  // at least one line, and a final one with the totals
                for (int i = 0; i < 10 && !done; ++i) {
                    if (interrupted) session->request_stop();
                    std::this_thread::sleep_for(std::chrono::milliseconds(100));
                }
                last = done;
                if (!line) continue;
                const SearchProgress p = session->progress();
                const double rate = std::max(0L, p.evaluations - replayed) / std::max(1e-9, p.seconds - t_begin);
                double left = unlimited ? 1e300 : (c.evaluations - p.evaluations) / std::max(rate, 1e-9);
                if (c.seconds > 0.0) left = std::min(left, c.seconds - p.seconds);
                if (c.cpu_seconds > 0.0 && p.cpu_seconds > cpu_begin && p.seconds > t_begin)  // at this run's CPU rate
                    left = std::min(left, (c.cpu_seconds - p.cpu_seconds) * (p.seconds - t_begin) / (p.cpu_seconds - cpu_begin));
                char buf[300];
                std::snprintf(buf, sizeof buf, "search: %ld%s evaluations (%ld failed), best %s, %.1f eval/s, ~%.0f s left",
                              p.evaluations, unlimited ? "" : ("/" + std::to_string(c.evaluations)).c_str(), p.failed,
                              std::isnan(p.best) ? "-" : std::to_string(p.best).c_str(), rate, std::max(0.0, left));
                line->update(buf, p.seconds);
            }
            if (line) line->finish();
        });
        SearchOutcome o;
        std::exception_ptr failure;
        try {
            o = session->run();
        } catch (...) {
            failure = std::current_exception();  // judging the best failed
        }
        done = true;
        progress_thread.join();
        if (ranks) {
            report_traffic(ranks->traffic(), global.quiet, "search");
            if (!global.quiet && ranks->resumed_steps() > 0)
                std::fprintf(stderr, "search: MPI: resumed droplets left %ld steps unsimulated\n",
                             ranks->resumed_steps());
            ranks.reset();  // the other ranks are done
        }
        signal(SIGINT, SIG_DFL);
        if (failure) std::rethrow_exception(failure);
        if (o.error && !o.best) {
            folder->abandon();
            std::rethrow_exception(o.error);
        }
        if (!o.best) {
            folder->abandon();  // what was evaluated, for the diagnosis
            throw std::runtime_error("no feasible layout was evaluated (every evaluation was rejected; " +
                                     std::to_string(o.failed) + " of " + std::to_string(o.evaluations) +
                                     " failed: NaN or blow-up, see trace.csv)");
        }
        folder->finish(*session, o);
        if (!global.quiet) {
            std::printf("%s with the %s objective: %ld evaluations (%s, %ld failed), best value %.6f at evaluation %ld, "
                        "T(middle start) %.6f (%s), porosity %.4f (start %.4f)\n",
                        session->optimizer().name().c_str(), session->objective().name().c_str(), o.evaluations,
                        o.stop_reason.c_str(), o.failed, o.best->e.value, o.best->index, o.middle.tortuosity,
                        to_string(o.middle.status), o.best_medium.porosity, o.start_porosity);
            std::printf("held-out robustness (%d fresh starts per level%s):\n%s", c.robustness.starts,
                        c.robustness.inlet ? "; inlet: spread over the whole top width" : "",
                        held_out_lines(o.held_out).c_str());
            std::printf("wrote %s/best.json, best.png, accepted.png, trace.csv\n", out.string().c_str());
        }
        if (o.error) std::rethrow_exception(o.error);
        return interrupted ? 130 : 0;
    };
}

}  // namespace droptort
