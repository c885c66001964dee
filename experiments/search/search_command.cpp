// droptort search: an optimizer against a tortuosity objective under one budget; writes
// best.json (droptort.best/1), trace.csv, best.png and a checkpoint that --resume continues.
#include <algorithm>
#include <csignal>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include "core/input_error.hpp"
#include "core/json_io.hpp"
#include "core/json_object.hpp"
#include "core/simulation.hpp"
#include "core/union_area.hpp"
#include "experiments/output/archive_output.hpp"
#include "experiments/output/best_file.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/cli/ctrl_c.hpp"
#include "experiments/output/file_io.hpp"
#include "experiments/cli/progress_line.hpp"
#include "experiments/mpi/candidates_over_ranks.hpp"
#include "experiments/mpi/mpi_session.hpp"
#include "experiments/output/render.hpp"
#include "experiments/search/search_checkpoint.hpp"
#include "experiments/search/search_config.hpp"
#include "objectives/robustness.hpp"
#include "objectives/search_objective.hpp"
#include "search/evaluator.hpp"
#include "search/optimizer.hpp"

namespace droptort {

namespace fs = std::filesystem;

namespace {

struct SearchFlags {
    std::string config, medium, optimizer, objective, out = "out/search";
    long evaluations = 0;
    double seconds = -1.0;
    int starts = 0;
    double jitter = -1.0;
    int inlet_starts = -1;  // -1: not given
    int held_out_starts = 0;  // 0: not given
    std::uint64_t seed = 0;
    bool seed_given = false;
    bool resume = false;
};

// The config --config and the flags give (without --resume's saved config).
SearchConfig config_from_flags(const SearchFlags& f) {
    SearchConfig c;
    if (!f.config.empty()) c = search_config_from_json(read_json_file(f.config, "--config"), f.config);
    if (!f.medium.empty()) c.medium = f.medium;
    if (!f.optimizer.empty()) c.optimizer = f.optimizer;
    if (!f.objective.empty()) c.objective.kind = f.objective;
    if (f.starts) c.objective.starts = f.starts;
    if (f.jitter >= 0.0) c.objective.jitter = f.jitter;
    if (f.inlet_starts >= 0) c.objective.inlet_starts = f.inlet_starts;
    if (f.held_out_starts) c.robustness.starts = f.held_out_starts;
    if (f.seed_given) c.seed = f.seed;
    if (f.starts && !c.objective.offsets.empty() && static_cast<int>(c.objective.offsets.size()) != f.starts)
        c.objective.offsets.clear();
    // Offsets a config stores for another M are drawn afresh, as the K offsets above.
    if (f.inlet_starts >= 0 && static_cast<int>(c.objective.inlet_offsets.size()) != f.inlet_starts)
        c.objective.inlet_offsets.clear();
    return c;
}

std::string json_text(const nlohmann::json& v) {
    return v.is_number() ? number_text(v.get<double>()) : v.dump();
}

// The first path where two JSON values differ ("" when equal).
std::string first_difference(const nlohmann::json& a, const nlohmann::json& b, const std::string& path) {
    if (a.is_object() && b.is_object()) {
        for (auto it = a.begin(); it != a.end(); ++it) {
            const std::string p = path.empty() ? it.key() : path + "." + it.key();
            if (!b.contains(it.key())) return p;
            if (std::string d = first_difference(it.value(), b[it.key()], p); !d.empty()) return d;
        }
        for (auto it = b.begin(); it != b.end(); ++it)
            if (!a.contains(it.key())) return path.empty() ? it.key() : path + "." + it.key();
        return "";
    }
    if (a.is_number() && b.is_number()) return a.get<double>() == b.get<double>() ? "" : path;
    return a == b ? "" : path;
}

nlohmann::json at_path(const nlohmann::json& j, const std::string& path) {
    const nlohmann::json* v = &j;
    std::size_t from = 0;
    while (from <= path.size()) {
        const std::size_t dot = std::min(path.find('.', from), path.size());
        const std::string key = path.substr(from, dot - from);
        if (!v->is_object() || !v->contains(key)) return nullptr;
        v = &(*v)[key];
        from = dot + 1;
    }
    return *v;
}

// The same grains in the same domain (provenance and stored porosity aside).
bool same_layout(const Medium& a, const Medium& b) {
    auto same = [](const Grain& g, const Grain& h) { return g.x == h.x && g.y == h.y && g.r == h.r; };
    return a.domain.width == b.domain.width && a.domain.height == b.domain.height &&
           a.domain.periodic_x == b.domain.periodic_x && a.overlapping == b.overlapping &&
           std::equal(a.grains.begin(), a.grains.end(), b.grains.begin(), b.grains.end(), same);
}

// --resume: the saved config. A search flag may be repeated with the saved value (so the
// command that started the search, with --resume added, continues it); a different value is
// an error naming the flag. Only the budget (--evaluations, --time) may change.
SearchConfig resume_config(const SearchFlags& f, const fs::path& out) {
    const fs::path saved_file = out / "config.json";
    if (!fs::exists(saved_file)) throw InputError("--resume", "no search to resume in '" + out.string() + "' (no config.json)");
    SearchConfig c = search_config_from_json(read_json_file(saved_file.string(), "--resume"), saved_file.string());
    auto differs = [](const char* flag, const std::string& saved, const std::string& given) {
        return InputError(flag, "differs from the saved search (saved " + saved + ", given " + given +
                                    "); --resume may change only --evaluations and --time");
    };
    auto quoted = [](const std::string& s) { return "\"" + s + "\""; };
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
        const char* flag = f.medium.empty() ? "--config" : "--medium";
        const std::string hint = "; repeat the flags the search was started with (--resume may change only "
                                 "--evaluations and --time)";
        // The media by content, whatever file (or embedded default) they come from.
        if (!same_layout(resolve_medium(given), resolve_medium(c)))
            throw InputError(flag, std::string("gives another medium than the saved search's") +
                                       (f.medium.empty() ? " (a --medium flag too?)" : "") + hint);
        if (!f.config.empty()) {
            // Everything but the medium (compared above) and the budget (which may change).
            nlohmann::json a = search_config_to_json(c), b = search_config_to_json(given);
            for (nlohmann::json* j : {&a, &b}) {
                j->erase("medium");
                (*j)["budget"].erase("evaluations");
                (*j)["budget"].erase("seconds");
            }
            if (const std::string d = first_difference(a, b, ""); !d.empty())
                throw InputError("--config", "differs from the saved search at " + d + " (saved " +
                                                 json_text(at_path(a, d)) + ", given " + json_text(at_path(b, d)) + ")" + hint);
        }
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
    apply_budget_defaults(c);  // --time alone: a wall-time budget, no evaluation limit
    try {
        c.objective.validate();
    } catch (const InputError& e) {
        const std::string flag = e.field() == "kind" ? "--objective" : e.field() == "starts" ? "--starts"
                                 : e.field() == "jitter" ? "--jitter"
                                 : e.field() == "inlet_starts" && f.inlet_starts >= 0 ? "--inlet-starts"
                                                                                      : "objective." + e.field();
        throw e.renamed(flag);
    }
    return c;
}

std::string trace_header() {
    return "evaluation,stream,wall_seconds,value,best_so_far,fitness,feasible,status,porosity,tortuosity,"
           "stuck_fraction,steps\n";
}

void write_trace_row(std::FILE* f, const EvalRecord& r) {
    std::fprintf(f, "%ld,%d,%.3f,%.17g,%.17g,%.17g,%d,%s,%.17g,%.17g,%.6g,%ld\n", r.index, r.stream, r.wall,
                 r.e.value, r.best, r.e.fitness, r.e.feasible ? 1 : 0, r.e.status.c_str(), r.e.porosity,
                 r.e.tortuosity, r.e.stuck_fraction, r.e.steps);
}

std::string robustness_lines(const std::vector<RobustnessLevel>& levels) {
    std::string s;
    char buf[256], name[32];
    for (const RobustnessLevel& r : levels) {
        if (r.inlet) std::snprintf(name, sizeof name, "inlet");
        else std::snprintf(name, sizeof name, "eps %-7.0e", r.epsilon);
        std::snprintf(buf, sizeof buf,
                      "  %-11s mean %.4f (stuck as 0), exited %.4f, median %.4f, min %.4f, stuck %.1f%%, failed %d\n",
                      name, r.mean, r.mean_exited, r.median, r.min, 100.0 * r.stuck_fraction, r.failed);
        s += buf;
    }
    return s;
}

}  // namespace

Command add_search_command(CLI::App& app, const GlobalOptions& global) {
    auto* cmd = app.add_subcommand("search", "Search a grain layout of maximum droplet tortuosity");
    auto f = std::make_shared<SearchFlags>();
    cmd->add_option("--config", f->config, "Search config JSON (droptort.search/1); flags override it");
    cmd->add_option("--medium", f->medium, "Starting medium JSON (default: the embedded medium, phi 0.7, r 0.05, seed 1)");
    cmd->add_option("--optimizer", f->optimizer, "Optimizer name (droptort optimizers); default ramp-search");
    cmd->add_option("--evaluations", f->evaluations, "Evaluation budget (default 2000; none with a time budget alone)")->check(CLI::Range(1L, 1000000000L));
    cmd->add_option("--time", f->seconds, "Wall-time budget in seconds (0: none); with --evaluations whichever comes first")->check(CLI::Range(0.0, 1e7));
    cmd->add_option("--objective", f->objective, "single (the paper's, one start) or robust (default)");
    cmd->add_option("--starts", f->starts, "Robust objective: droplet starts K")->check(CLI::Range(1, 4096));
    cmd->add_option("--jitter", f->jitter, "Robust objective: start jitter epsilon")->check(CLI::Range(0.0, 0.5));
    cmd->add_option("--inlet-starts", f->inlet_starts,
                    "Robust objective: M more starts across the whole top width (default 0)")
        ->check(CLI::Range(0, 4096));
    cmd->add_option("--held-out-starts", f->held_out_starts,
                    "Held-out report: N fresh starts per level (robustness.starts, default 50)")
        ->check(CLI::Range(1, 100000));
    cmd->add_option("--seed", f->seed, "Seed of the search (offsets, optimizer)")->each([f](const std::string&) {
        f->seed_given = true;
    });
    cmd->add_option("--out", f->out, "Output folder")->capture_default_str();
    cmd->add_flag("--resume", f->resume, "Continue the search saved in --out (its own flags may be repeated with the saved values)");
    return [f, &global]() {
        const fs::path out(f->out);
        const fs::path ckpt = out / "checkpoint.jsonl";
        // Every rank resolves the config and medium (and so builds the same objective); rank 0
        // alone checks the folder, reads the checkpoint and writes.
        SearchConfig c;
        Medium start;
        std::unique_ptr<Optimizer> optimizer;
        std::vector<EvalRecord> replay;
        mpi_agree([&] {
            c = resolve_config(*f, out);
            start = resolve_medium(c);
            if (start.grains.empty()) throw InputError("medium", "has no grains to move");
            c.params.validate();
            optimizer = make_optimizer(c.optimizer, c.optimizer_settings);
            c.encoding.validate(static_cast<int>(start.grains.size()));
            if (!mpi_root()) return;

            std::error_code ec;
            fs::create_directories(out, ec);
            if (ec) throw InputError("--out", "cannot create folder '" + out.string() + "': " + ec.message());
            if (!f->resume && fs::exists(ckpt))
                throw InputError("--out", "'" + out.string() + "' already holds a search: use --resume or another --out");
            if (f->resume) replay = read_search_checkpoint(ckpt);
            PendingFile cfg(out / "config.json");
            nlohmann::json cj = search_config_to_json(c);
            if (cj["medium"].is_null()) cj["medium"] = medium_to_json(start);  // self-contained
            cfg.write(cj.dump(1) + "\n");
            cfg.commit();
        });

        // The space searched: every grain, the grains near the start's paths, or an encoding.
        const SearchObjective space(start, c.params, c.objective, c.seed, c.restrict_distance, c.encoding);
        const TortuosityObjective& full = space.full();
        const Objective& objective = space.objective();
        // MPI: the evaluator's batches go to every rank, candidate by candidate.
        std::unique_ptr<CandidatesOverRanks> ranks;
        if (mpi_distributed()) {
            ranks = std::make_unique<CandidatesOverRanks>(objective);
            if (!mpi_root()) {
                ranks->serve();
                return 0;
            }
        }

        Progress progress;
        Budget budget;
        budget.max_evaluations = c.evaluations;
        budget.max_seconds = c.seconds;
        if (c.target) {
            budget.has_target = true;
            budget.target = *c.target;
        }
        // Ctrl-C from here on stops the search after the batch in flight and keeps the best.
        const std::atomic<bool>& g_interrupted = install_ctrl_c();
        budget.cancel = &g_interrupted;
        budget.progress = &progress;
        Evaluator ev(objective, budget, replay.empty() ? 0.0 : replay.back().wall);
        const long replayed = static_cast<long>(replay.size());
        ev.set_replay(std::move(replay));
        ev.set_farm(ranks.get());

        const bool need_header = !fs::exists(ckpt) || fs::file_size(ckpt) == 0 || !f->resume;
        std::FILE* ck = std::fopen(ckpt.c_str(), f->resume ? "ab" : "wb");
        if (!ck) throw std::runtime_error("cannot write '" + ckpt.string() + "'");
        if (need_header) std::fprintf(ck, "{\"schema\":\"%s\"}\n", kSearchCheckpointSchema);
        const fs::path trace_partial = out / "trace.csv.partial";
        std::FILE* tr = std::fopen(trace_partial.c_str(), "wb");
        if (!tr) throw std::runtime_error("cannot write '" + trace_partial.string() + "'");
        std::fputs(trace_header().c_str(), tr);
        ev.set_sink([&](const EvalRecord& r) { write_trace_row(tr, r); });
        std::mutex ck_mutex;
        ev.set_checkpoint([&](const EvalRecord& r) {
            const std::string line = record_to_json(r).dump() + "\n";
            std::lock_guard<std::mutex> lock(ck_mutex);
            std::fputs(line.c_str(), ck);
            std::fflush(ck);  // a killed run loses at most the line being written
        });

        std::atomic<bool> done{false};
        const double t_begin = ev.elapsed();
        std::thread progress_thread([&] {
            if (global.quiet) return;
            ProgressLine line = ProgressLine::for_stderr();
            const bool unlimited = c.evaluations >= kUnlimitedEvaluations;
            for (bool last = false; !last;) {  // at least one line, and a final one with the totals
                for (int i = 0; i < 10 && !done; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
                last = done;
                const long n = progress.evaluations.load();
                const double t = ev.elapsed(), best = progress.best.load();
                const double rate = std::max(0L, n - replayed) / std::max(1e-9, t - t_begin);
                double left = unlimited ? 1e300 : (c.evaluations - n) / std::max(rate, 1e-9);
                if (c.seconds > 0.0) left = std::min(left, c.seconds - t);
                char buf[300];
                std::snprintf(buf, sizeof buf, "search: %ld%s evaluations (%ld failed), best %s, %.1f eval/s, ~%.0f s left",
                              n, unlimited ? "" : ("/" + std::to_string(c.evaluations)).c_str(), progress.failed.load(),
                              best > -1e300 ? std::to_string(best).c_str() : "-", rate, std::max(0.0, left));
                line.update(buf, t);
            }
            line.finish();
        });
        std::exception_ptr failure;
        try {
            ev.evaluate_start();  // evaluation 1 for every optimizer: the reference
            optimizer->run(ev, c.seed);
        } catch (...) {
            failure = std::current_exception();
        }
        done = true;
        progress_thread.join();
        if (ranks) {
            report_traffic(ranks->traffic(), global.quiet, "search");
            ranks.reset();  // the other ranks are done: rank 0 judges and writes alone
        }
        signal(SIGINT, SIG_DFL);
        std::fclose(ck);
        std::fclose(tr);
        if (failure && !ev.best()) std::rethrow_exception(failure);
        if (!ev.best()) {
            fs::rename(trace_partial, out / "trace.csv");  // what was evaluated, for the diagnosis
            throw std::runtime_error("no feasible layout was evaluated (every evaluation was rejected; " +
                                     std::to_string(ev.failed()) + " of " + std::to_string(ev.count()) +
                                     " failed: NaN or blow-up, see trace.csv)");
        }

        // The best layout, replayed at the single middle start with its path for the picture.
        const Improvement& best = *ev.best();
        auto full_layout = [&](const std::vector<double>& x) { return space.full_layout(x); };
        Medium best_medium = with_layout(start, full_layout(best.layout));
        best_medium.porosity = measured_porosity(best_medium);
        best_medium.generator.kind = "search";
        SimOptions so;
        so.record_path = true;
        const double mid[] = {0.5 * start.domain.width};
        const DropletResult single = simulate_droplets(best_medium, c.params, mid, so).front();
        const auto robustness = held_out_robustness(best_medium, c.params, c.robustness, c.seed);

        nlohmann::json bj = {
            {"schema", kBestSchema},
            {"medium", medium_to_json(best_medium)},
            {"params", params_to_json(c.params)},
            {"objective", {{"name", objective.name()}, {"settings", objective.settings()}}},
            {"optimizer", {{"name", optimizer->name()}, {"settings", optimizer->settings()}}},
            {"seed", c.seed},
            {"evaluations", ev.count()},
            {"failed_evaluations", ev.failed()},
            {"best_evaluation", best.index},
            {"stop_reason", failure ? "error" : ev.stop_reason()},
            {"value", best.e.value},
            {"tortuosity", single.tortuosity},
            {"single_status", to_string(single.status)},
            {"porosity", best_medium.porosity},
            {"start_porosity", full.start_porosity()},
            {"stuck_fraction", best.e.stuck_fraction},
            {"robustness", robustness_to_json(robustness)},
            {"wall_seconds", ev.elapsed()},
            {"provenance", {{"version", version_string()}}},
        };
        PendingFile best_file(out / "best.json");
        best_file.write(bj.dump(1) + "\n");
        // best.png: the best layout with the paths of its held-out starts (a subset of the
        // largest-epsilon level's and of the inlet level's, thin), the middle start thick: where
        // droplets go, not only the one the paper's objective follows.
        const auto held_starts = held_out_starts(best_medium, c.robustness, c.seed);
        const RobustnessLevel* headline = nullptr;  // the largest epsilon (1e-3 by default)
        const RobustnessLevel* inlet = nullptr;
        std::vector<double> eps_xs, inlet_xs;
        auto every_nth = [](const std::vector<double>& xs, std::size_t at_most) {
            std::vector<double> v;
            for (std::size_t i = 0; i < std::min(at_most, xs.size()); ++i) v.push_back(xs[i * xs.size() / std::min(at_most, xs.size())]);
            return v;
        };
        for (std::size_t l = 0; l < robustness.size(); ++l) {
            if (robustness[l].inlet) {
                inlet = &robustness[l];
                inlet_xs = every_nth(held_starts[l], 25);
            } else if (!headline || robustness[l].epsilon > headline->epsilon) {
                headline = &robustness[l];
                eps_xs = every_nth(held_starts[l], 20);
            }
        }
        std::vector<double> xs{mid[0]};
        xs.insert(xs.end(), eps_xs.begin(), eps_xs.end());
        xs.insert(xs.end(), inlet_xs.begin(), inlet_xs.end());
        std::vector<DropletResult> drops = simulate_droplets(best_medium, c.params, xs, so);
        char title[240], held[200] = "", legend[200];
        std::snprintf(title, sizeof title, "%s, %s objective: value %.4f, T(middle) %.4f%s", optimizer->name().c_str(),
                      objective.name().c_str(), best.e.value, single.tortuosity,
                      single.status == Status::exited ? "" : (std::string(" ") + to_string(single.status)).c_str());
        if (headline)
            std::snprintf(held, sizeof held, "held-out mean T %.4f at eps %.0e (stuck %.0f%%)", headline->mean,
                          headline->epsilon, 100.0 * headline->stuck_fraction);
        if (inlet)
            std::snprintf(held + std::strlen(held), sizeof held - std::strlen(held), "%s%.4f across the inlet (stuck %.0f%%)",
                          headline ? ", " : "held-out mean T ", inlet->mean, 100.0 * inlet->stuck_fraction);
        std::snprintf(legend, sizeof legend,
                      "thick: the middle start; thin: %zu held-out starts at eps %.0e, %zu across the inlet; red: stuck",
                      eps_xs.size(), headline ? headline->epsilon : 0.0, inlet_xs.size());
        RenderOptions ro;
        ro.title = title;
        ro.subtitle = std::string(held) + "\n" + legend;
        ro.thick = 0;
        PendingFile png(out / "best.png");
        render_png(png.temp_path().string(), best_medium, drops, start_height(best_medium, c.params), ro);
        // accepted.png: the paper's Fig. 6, the best path thick, earlier accepted layouts' paths thin.
        RenderOptions fig6;
        const auto& imps = ev.improvements();
        const std::size_t from = imps.size() > 40 ? imps.size() - 40 : 0;
        for (std::size_t i = from; i + 1 < imps.size(); ++i) {
            const Medium m = with_layout(start, full_layout(imps[i].layout));
            fig6.thin_paths.push_back(simulate_droplets(m, c.params, mid, so).front().path);
        }
        fig6.title = title;
        fig6.subtitle = std::string(held) + "\nthick: the middle start; thin: the middle start in the layouts accepted before (the paper's Fig. 6)";
        PendingFile accepted_png(out / "accepted.png");
        render_png(accepted_png.temp_path().string(), best_medium, {single}, start_height(best_medium, c.params), fig6);
        if (const nlohmann::json archive = optimizer->archive(); !archive.is_null())
            write_archive(out, archive, start, c.params, full_layout);
        best_file.commit();
        png.commit();
        accepted_png.commit();
        fs::rename(trace_partial, out / "trace.csv");
        if (!global.quiet) {
            std::printf("%s with the %s objective: %ld evaluations (%s, %ld failed), best value %.6f at evaluation %ld, "
                        "T(middle start) %.6f (%s), porosity %.4f (start %.4f)\n",
                        optimizer->name().c_str(), objective.name().c_str(), ev.count(),
                        failure ? "error" : ev.stop_reason().c_str(), ev.failed(), best.e.value, best.index, single.tortuosity,
                        to_string(single.status), best_medium.porosity, full.start_porosity());
            std::printf("held-out robustness (%d fresh starts per level%s):\n%s", c.robustness.starts,
                        c.robustness.inlet ? "; inlet: spread over the whole top width" : "",
                        robustness_lines(robustness).c_str());
            std::printf("wrote %s/best.json, best.png, accepted.png, trace.csv\n", out.string().c_str());
        }
        if (failure) std::rethrow_exception(failure);
        return g_interrupted ? 130 : 0;
    };
}

Command add_optimizers_command(CLI::App& app, const GlobalOptions&) {
    app.add_subcommand("optimizers", "List every optimizer name");
    return [] {
        for (const OptimizerInfo& i : optimizer_list()) std::printf("%-28s %s\n", i.name.c_str(), i.description.c_str());
        return 0;
    };
}

}  // namespace droptort
