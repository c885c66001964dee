// droptort search: an optimizer against a tortuosity objective under one budget; writes
// best.json (droptort.best/1), trace.csv, best.png and a checkpoint that --resume continues.
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include "core/input_error.hpp"
#include "core/json_io.hpp"
#include "core/simulation.hpp"
#include "core/union_area.hpp"
#include "experiments/archive_output.hpp"
#include "experiments/best_file.hpp"
#include "experiments/commands.hpp"
#include "experiments/ctrl_c.hpp"
#include "experiments/file_io.hpp"
#include "experiments/render.hpp"
#include "experiments/search_checkpoint.hpp"
#include "experiments/search_config.hpp"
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
    std::uint64_t seed = 0;
    bool seed_given = false;
    bool resume = false;
};

// The config of this run: a fresh one from --config and flags, or on --resume the saved one
// with only the budget extendable.
SearchConfig resolve_config(const SearchFlags& f, const fs::path& out) {
    SearchConfig c;
    if (f.resume) {
        if (!f.config.empty() || !f.medium.empty() || !f.optimizer.empty() || !f.objective.empty() ||
            f.starts || f.jitter >= 0.0 || f.seed_given)
            throw InputError("--resume", "continues the saved search; only --evaluations and --time may change");
        const fs::path saved = out / "config.json";
        if (!fs::exists(saved)) throw InputError("--resume", "no search to resume in '" + out.string() + "' (no config.json)");
        c = search_config_from_json(read_json_file(saved.string(), "--resume"), saved.string());
    } else if (!f.config.empty()) {
        c = search_config_from_json(read_json_file(f.config, "--config"), f.config);
    }
    if (!f.medium.empty()) c.medium = f.medium;
    if (!f.optimizer.empty()) c.optimizer = f.optimizer;
    if (!f.objective.empty()) c.objective.kind = f.objective;
    if (f.starts) c.objective.starts = f.starts;
    if (f.jitter >= 0.0) c.objective.jitter = f.jitter;
    if (f.seed_given) c.seed = f.seed;
    if (f.evaluations) c.evaluations = f.evaluations;
    if (f.seconds >= 0.0) c.seconds = f.seconds;
    if (f.starts && !c.objective.offsets.empty() && static_cast<int>(c.objective.offsets.size()) != f.starts)
        c.objective.offsets.clear();
    try {
        c.objective.validate();
    } catch (const InputError& e) {
        const std::string flag = e.field() == "kind" ? "--objective" : e.field() == "starts" ? "--starts"
                                 : e.field() == "jitter" ? "--jitter" : "objective." + e.field();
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
    char buf[256];
    for (const RobustnessLevel& r : levels) {
        std::snprintf(buf, sizeof buf,
                      "  eps %-7.0e mean %.4f (stuck as 0), exited %.4f, median %.4f, min %.4f, stuck %.1f%%, failed %d\n",
                      r.epsilon, r.mean, r.mean_exited, r.median, r.min, 100.0 * r.stuck_fraction, r.failed);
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
    cmd->add_option("--optimizer", f->optimizer, "Optimizer name (droptort optimizers); default local-search");
    cmd->add_option("--evaluations", f->evaluations, "Evaluation budget")->check(CLI::Range(1L, 1000000000L));
    cmd->add_option("--time", f->seconds, "Wall-time budget in seconds (0: none)")->check(CLI::Range(0.0, 1e7));
    cmd->add_option("--objective", f->objective, "single (the paper's, one start) or robust (default)");
    cmd->add_option("--starts", f->starts, "Robust objective: droplet starts K")->check(CLI::Range(1, 4096));
    cmd->add_option("--jitter", f->jitter, "Robust objective: start jitter epsilon")->check(CLI::Range(0.0, 0.5));
    cmd->add_option("--seed", f->seed, "Seed of the search (offsets, optimizer)")->each([f](const std::string&) {
        f->seed_given = true;
    });
    cmd->add_option("--out", f->out, "Output folder")->capture_default_str();
    cmd->add_flag("--resume", f->resume, "Continue the search saved in --out");
    return [f, &global]() {
        const fs::path out(f->out);
        SearchConfig c = resolve_config(*f, out);
        const Medium start = resolve_medium(c);
        if (start.grains.empty()) throw InputError("medium", "has no grains to move");
        c.params.validate();
        auto optimizer = make_optimizer(c.optimizer, c.optimizer_settings);
        c.encoding.validate(static_cast<int>(start.grains.size()));

        std::error_code ec;
        fs::create_directories(out, ec);
        if (ec) throw InputError("--out", "cannot create folder '" + out.string() + "': " + ec.message());
        const fs::path ckpt = out / "checkpoint.jsonl";
        if (!f->resume && fs::exists(ckpt))
            throw InputError("--out", "'" + out.string() + "' already holds a search: use --resume or another --out");
        std::vector<EvalRecord> replay;
        if (f->resume) replay = read_search_checkpoint(ckpt);
        {
            PendingFile cfg(out / "config.json");
            nlohmann::json cj = search_config_to_json(c);
            if (cj["medium"].is_null()) cj["medium"] = medium_to_json(start);  // self-contained
            cfg.write(cj.dump(1) + "\n");
            cfg.commit();
        }

        // The space searched: every grain, the grains near the start's paths, or an encoding.
        const SearchObjective space(start, c.params, c.objective, c.seed, c.restrict_distance, c.encoding);
        const TortuosityObjective& full = space.full();
        const Objective& objective = space.objective();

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
        std::thread progress_line([&] {
            if (global.quiet) return;
            for (bool last = false; !last;) {  // at least one line, and a final one with the totals
                for (int i = 0; i < 10 && !done; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
                last = done;
                const long n = progress.evaluations.load();
                const double t = ev.elapsed(), best = progress.best.load();
                const double rate = std::max(0L, n - replayed) / std::max(1e-9, t - t_begin);
                double left = (c.evaluations - n) / std::max(rate, 1e-9);
                if (c.seconds > 0.0) left = std::min(left, c.seconds - t);
                std::fprintf(stderr, "\rsearch: %ld/%ld evaluations (%ld failed), best %s, %.1f eval/s, ~%.0f s left   ",
                             n, c.evaluations, progress.failed.load(), best > -1e300 ? std::to_string(best).c_str() : "-",
                             rate, std::max(0.0, left));
            }
            std::fprintf(stderr, "\n");
        });
        std::exception_ptr failure;
        try {
            ev.evaluate_start();  // evaluation 1 for every optimizer: the reference
            optimizer->run(ev, c.seed);
        } catch (...) {
            failure = std::current_exception();
        }
        done = true;
        progress_line.join();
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
        // Fig. 6 of the paper: the best path thick, earlier accepted layouts' paths thin.
        RenderOptions ro;
        const auto& imps = ev.improvements();
        const std::size_t from = imps.size() > 40 ? imps.size() - 40 : 0;
        for (std::size_t i = from; i + 1 < imps.size(); ++i) {
            const Medium m = with_layout(start, full_layout(imps[i].layout));
            ro.thin_paths.push_back(simulate_droplets(m, c.params, mid, so).front().path);
        }
        char title[200];
        std::snprintf(title, sizeof title, "%s, %s objective: value %.4f, T(middle) %.4f%s, held-out mean %.4f",
                      optimizer->name().c_str(), objective.name().c_str(), best.e.value, single.tortuosity,
                      single.status == Status::exited ? "" : (std::string(" ") + to_string(single.status)).c_str(),
                      robustness.back().mean);
        ro.title = title;
        PendingFile png(out / "best.png");
        render_png(png.temp_path().string(), best_medium, {single}, start_height(best_medium, c.params), ro);
        if (const nlohmann::json archive = optimizer->archive(); !archive.is_null())
            write_archive(out, archive, start, c.params, full_layout);
        best_file.commit();
        png.commit();
        fs::rename(trace_partial, out / "trace.csv");
        if (!global.quiet) {
            std::printf("%s with the %s objective: %ld evaluations (%s, %ld failed), best value %.6f at evaluation %ld, "
                        "T(middle start) %.6f (%s), porosity %.4f (start %.4f)\n",
                        optimizer->name().c_str(), objective.name().c_str(), ev.count(),
                        failure ? "error" : ev.stop_reason().c_str(), ev.failed(), best.e.value, best.index, single.tortuosity,
                        to_string(single.status), best_medium.porosity, full.start_porosity());
            std::printf("held-out robustness (%d fresh starts):\n%s", c.robustness.starts,
                        robustness_lines(robustness).c_str());
            std::printf("wrote %s/best.json, best.png, trace.csv\n", out.string().c_str());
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
