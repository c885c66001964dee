// droptort compare: a grid of optimizers x objectives x media instances x seeds under one
// evaluation budget (docs/model.md#held-out-robustness, docs/formats.md#compare-outputs). Writes DIR/config.json, checkpoint.jsonl (one line per
// finished run: rerunning the same command continues), traces.csv, runs.csv, curves.csv,
// ecdf.csv, summary.json, summary.md and instances/instance-<i>.json.
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <thread>

#include "core/input_error.hpp"
#include "experiments/compare/compare_checkpoint.hpp"
#include "core/json_io.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/compare/compare.hpp"
#include "experiments/compare/compare_config.hpp"
#include "experiments/cli/ctrl_c.hpp"
#include "experiments/output/file_io.hpp"
#include "experiments/output/ioh_output.hpp"
#include "experiments/cli/progress_line.hpp"
#include "experiments/mpi/mpi_session.hpp"
#include "experiments/mpi/work_farm.hpp"

namespace droptort {

namespace fs = std::filesystem;

namespace {

struct CompareFlags {
    std::string config, out;
    bool resume = false;
};

}  // namespace

Command add_compare_command(CLI::App& app, const GlobalOptions& global) {
    auto* cmd = app.add_subcommand(
        "compare", "Compare optimizers: optimizers x objectives x media x seeds, one budget");
    auto f = std::make_shared<CompareFlags>();
    cmd->add_option("--config", f->config,
                    "Comparison config JSON (droptort.compare/1); optional with --resume");
    cmd->add_option("--out", f->out,
                    "Output folder (a comparison found there with the same config is continued)")
        ->required();
    cmd->add_flag("--resume", f->resume,
                  "Continue the comparison saved in --out (its config.json)");
    return [f, &global]() {
        const fs::path out(f->out);
        const fs::path saved = out / "config.json", ckpt = out / "checkpoint.jsonl";
        // Every rank reads the config (and builds the instances); rank 0 alone checks the
        // folder, reads the checkpoint and writes.
        CompareConfig c;
        std::vector<Medium> instances;
        std::vector<RunKey> keys;
        std::vector<RunResult> results;
        std::vector<char> done;
        std::vector<RunKey> todo;
        CompareCheckpoint saved_runs;
        mpi_agree([&] {
            if (f->config.empty() && !f->resume)
                throw InputError("--config", "is required (or --resume to continue --out)");
            if (f->resume && !fs::exists(saved))
                throw InputError("--resume",
                                 "no comparison to resume in '" + out.string() + "' (no config.json)");
            const std::string source = f->config.empty() ? saved.string() : f->config;
            c = compare_config_from_json(
                read_json_file(source, f->config.empty() ? "--resume" : "--config"), source);
            c.params.validate();
            instances = compare_instances(c);
            keys = compare_runs(c);
            if (!mpi_root()) return;
            const std::string cfg_text = compare_config_to_json(c).dump(1) + "\n";
            const bool resuming = fs::exists(ckpt);
            if (resuming && (!fs::exists(saved) || read_text_file(saved.string(), "--out") != cfg_text))
                throw InputError(
                    "--out",
                    "'" + out.string() + "' holds a comparison with another config: use another --out");
            if (f->resume && !resuming && !f->config.empty() &&
                read_text_file(saved.string(), "--out") != cfg_text)
                throw InputError("--config",
                                 "differs from the comparison saved in '" + out.string() + "'");
            std::error_code ec;
            fs::create_directories(out / "instances", ec);
            if (ec)
                throw InputError("--out",
                                 "cannot create folder '" + out.string() + "': " + ec.message());
            for (std::size_t i = 0; i < instances.size(); ++i)
                write_file(out / "instances" / ("instance-" + std::to_string(i) + ".json"),
                           medium_to_json(instances[i]).dump(1) + "\n");
            write_file(saved, cfg_text);

            // Finished runs from the checkpoint (a torn last line is dropped).
            saved_runs = read_compare_checkpoint(ckpt, keys.size());
            results.resize(keys.size());
            done.assign(keys.size(), 0);
            for (std::size_t i = 0; i < keys.size(); ++i)
                if (saved_runs.runs[i]) {
                    const std::size_t levels = c.held_out.epsilons.size() + (c.held_out.inlet ? 1 : 0);
                    if (saved_runs.runs[i]->held_out.size() != levels)
                        throw InputError(ckpt.string(), "run " + std::to_string(i) + " has " +
                                                            std::to_string(saved_runs.runs[i]->held_out.size()) +
                                                            " held-out levels, the config gives " + std::to_string(levels));
                    done[i] = 1;
                    results[i] = std::move(*saved_runs.runs[i]);
                }
            for (const RunKey& k : keys)
                if (!done[static_cast<std::size_t>(k.run)]) todo.push_back(k);
        });

        // MPI: a unit is a run id, its result the run's checkpoint line; every rank reports
        // its evaluations for the progress line.
        Progress progress;
        std::unique_ptr<WorkFarm> farm;
        if (mpi_distributed()) {
            farm = std::make_unique<WorkFarm>(
                [&](const std::string& unit) {
                    const RunKey& k = keys.at(static_cast<std::size_t>(std::stoul(unit)));
                    return run_to_json(c, k, run_compare_one(c, instances, k, &progress)).dump();
                },
                &progress.evaluations, 0, 0);
            if (!mpi_root()) {
                farm->serve();
                return 0;
            }
        }
        const long finished_before = static_cast<long>(keys.size() - todo.size());
        if (!global.quiet && finished_before > 0)
            std::fprintf(stderr, "compare: resuming, %ld/%zu runs done\n", finished_before,
                         keys.size());

        std::FILE* ck = std::fopen(ckpt.c_str(), "ab");
        if (!ck) throw std::runtime_error("cannot write '" + ckpt.string() + "'");
        if (!saved_runs.has_header) {
            std::fprintf(ck, "{\"schema\":\"%s\"}\n", kCompareCheckpointSchema);
            std::fflush(ck);
        }

        const std::atomic<bool>& g_interrupted = install_ctrl_c();
        std::atomic<long> runs_done{finished_before};
        std::atomic<bool> finished{false};
        const auto t0 = std::chrono::steady_clock::now();
        const long total_evals = static_cast<long>(todo.size()) * c.evaluations;
        std::thread progress_thread([&] {
            if (global.quiet || todo.empty()) return;
            ProgressLine line = ProgressLine::for_stderr();
            for (bool last = false; !last;) {  // a final line with the totals
                for (int i = 0; i < 10 && !finished; ++i)
                    std::this_thread::sleep_for(std::chrono::milliseconds(100));
                last = finished;
                const double el =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                const long n = progress.evaluations.load() + (farm ? farm->remote_progress() : 0);
                const double left =
                    n > 0 ? el * static_cast<double>(total_evals - n) / static_cast<double>(n)
                          : 0.0;
                char buf[300];
                std::snprintf(buf, sizeof buf,
                              "compare: %ld/%zu runs, %ld/%ld evaluations, %.0f s, ~%.0f s left%s",
                              runs_done.load(), keys.size(), n, total_evals, el, std::max(0.0, left),
                              g_interrupted ? " (stopping after the runs in flight)" : "");
                line.update(buf, el);
            }
            line.finish();
        });
        std::mutex mu;
        std::exception_ptr failure;
        std::atomic<bool> failed{false};
        auto record = [&](RunResult r, const std::string& json_line) {
            std::lock_guard<std::mutex> lock(mu);
            std::fputs((json_line + "\n").c_str(), ck);
            std::fflush(ck);  // a killed comparison loses at most the run being written
            done[static_cast<std::size_t>(r.run)] = 1;
            results[static_cast<std::size_t>(r.run)] = std::move(r);
            ++runs_done;
        };
        if (farm) {
            std::vector<std::string> units;
            for (const RunKey& k : todo) units.push_back(std::to_string(k.run));
            try {
                farm->run(
                    units,
                    [&](std::size_t, std::string line) { record(run_from_json(nlohmann::json::parse(line), "a rank's run"), line); },
                    [&] { return g_interrupted.load(); });
            } catch (...) {
                failure = std::current_exception();
            }
            report_traffic(farm->traffic(), global.quiet, "compare");
        } else {
            tbb::parallel_for(std::size_t{0}, todo.size(), std::size_t{1}, [&](std::size_t i) {
                if (g_interrupted || failed) return;  // Ctrl-C: start nothing new, finish what runs
                // Isolated: while this run waits inside its own parallel loops, its thread must
                // not pick up another run (NLopt's generator state is per thread).
                RunResult r;
                try {
                    tbb::this_task_arena::isolate(
                        [&] { r = run_compare_one(c, instances, todo[i], &progress); });
                } catch (...) {
                    // Caught here, not by TBB: an exception escaping the loop would cancel the
                    // runs in flight half-way, and a cancelled run must never be checkpointed.
                    std::lock_guard<std::mutex> lock(mu);
                    if (!failure) failure = std::current_exception();
                    failed = true;
                    return;
                }
                const std::string line = run_to_json(c, todo[i], r).dump();
                record(std::move(r), line);
            });
        }
        finished = true;
        progress_thread.join();
        farm.reset();  // the other ranks are done
        signal(SIGINT, SIG_DFL);
        std::fclose(ck);
        if (failure) std::rethrow_exception(failure);
        if (g_interrupted) {
            if (!global.quiet)
                std::fprintf(stderr,
                             "compare: interrupted, %ld/%zu runs kept in %s; run the same command "
                             "again to continue\n",
                             runs_done.load(), keys.size(), ckpt.string().c_str());
            return 130;
        }

        const CompareOutputs o = compare_outputs(c, results);
        write_file(out / "traces.csv", o.traces_csv);
        write_file(out / "runs.csv", o.runs_csv);
        write_file(out / "curves.csv", o.curves_csv);
        write_file(out / "ecdf.csv", o.ecdf_csv);
        write_file(out / "summary.md", o.markdown);
        write_file(out / "summary.json", o.summary.dump(1) + "\n");
        for (const IohFile& f : ioh_files(c, results)) write_file(out / "ioh" / f.path, f.text);  // IOHanalyzer
        if (!global.quiet) {
            for (const auto& ob : o.summary["objectives"]) {
                std::printf("objective %s (held-out mean T at eps %g, median over runs):\n",
                            ob["objective"].get<std::string>().c_str(), c.headline_epsilon);
                for (const auto& label : ob["ranking"])
                    for (const auto& row : ob["optimizers"])
                        if (row["optimizer"] == label) {
                            const auto& h = row["held_out"];
                            std::printf("  %2d. %-28s %s\n", row["rank"].get<int>(),
                                        label.get<std::string>().c_str(),
                                        h["median"].is_null()
                                            ? "-"
                                            : std::to_string(h["median"].get<double>()).c_str());
                        }
            }
            const double el =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            std::printf(
                "wrote %s/summary.json, summary.md, runs.csv, traces.csv (%zu runs, %.1f s this "
                "session)\n",
                out.string().c_str(), keys.size(), el);
        }
        return 0;
    };
}

}  // namespace droptort
