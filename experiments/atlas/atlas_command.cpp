// droptort atlas: the max-tortuosity atlas (experiments/atlas/atlas.hpp) from one config. Writes
// DIR/config.json, checkpoint.jsonl (one line per finished run or reference: rerunning the same
// command continues), atlas.csv, atlas.md and summary.json (of the units finished so far,
// rewritten as each ends) and, per cell, cells/<cell>/medium.json and
// cells/<cell>/seed-<s>/best.json + best.png. Runs go one at a time per rank (each search uses
// every thread: a time budget means the same machine share for every cell, and a CPU-time budget
// the same compute however busy the machine is), spread over MPI ranks as the sweep's media are.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "core/input_error.hpp"
#include "core/json_file.hpp"
#include "core/json_io.hpp"
#include "core/simulation.hpp"
#include "experiments/atlas/atlas.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/cli/ctrl_c.hpp"
#include "experiments/cli/progress_line.hpp"
#include "experiments/mpi/mpi_session.hpp"
#include "experiments/mpi/work_farm.hpp"
#include "experiments/output/file_io.hpp"
#include "experiments/output/render.hpp"

namespace droptort {

namespace fs = std::filesystem;

namespace {

inline constexpr const char* kAtlasCheckpointSchema = "droptort.atlas-checkpoint/1";

struct AtlasFlags {
    std::string config, out;
    bool resume = false;
};

// A unit of work: the reference of a cell, or the run of (cell, seed).
struct Unit {
    bool reference = false;
    std::size_t cell = 0;
    std::uint64_t seed = 0;
    std::string key() const {
        return reference ? "ref " + std::to_string(cell) : "run " + std::to_string(cell) + " " + std::to_string(seed);
    }
};

Unit unit_of(const std::string& key) {
    Unit u;
    std::istringstream in(key);
    std::string kind;
    in >> kind >> u.cell;
    u.reference = kind == "ref";
    if (!u.reference) in >> u.seed;
    return u;
}

// The picture of a run: its best layout with the middle start's path thick and 15 starts spread
// over the inlet thin (blue exited, red stuck), the held-out figures in the title.
void write_picture(const fs::path& file, const AtlasCell& cell, const nlohmann::json& best) {
    const Medium m = medium_from_json(best["medium"], "best.medium");
    const SimParams p = params_from_json(best["params"], SimParams{}, "best.params");
    std::vector<double> xs{0.5 * m.domain.width};
    for (int k = 0; k < 15; ++k) xs.push_back((k + 0.5) * m.domain.width / 15.0);
    SimOptions so;
    so.record_path = true;
    const auto drops = simulate_droplets(m, p, xs, so);
    std::string held;
    for (const nlohmann::json& l : best["robustness"]) {
        char b[120];
        if (l.value("level", "epsilon") == "inlet")
            std::snprintf(b, sizeof b, "%sinlet %.3f (stuck %.0f%%)", held.empty() ? "" : ", ", l["mean"].get<double>(),
                          100.0 * l["stuck_fraction"].get<double>());
        else
            std::snprintf(b, sizeof b, "%seps %.0e %.3f (stuck %.0f%%)", held.empty() ? "" : ", ", l["epsilon"].get<double>(),
                          l["mean"].get<double>(), 100.0 * l["stuck_fraction"].get<double>());
        held += b;
    }
    RenderOptions ro;
    ro.title = cell.id() + ": held-out T " + held;
    ro.subtitle = "thick: the middle start; thin: 15 starts across the inlet (blue exited, red stuck); green dots: starts";
    ro.thick = 0;
    ro.width_px = 420;
    PendingFile png(file);
    render_png(png.temp_path().string(), m, drops, start_height(m, p), ro);
    png.commit();
}

}  // namespace

Command add_atlas_command(CLI::App& app, const GlobalOptions& global) {
    auto* cmd = app.add_subcommand(
        "atlas", "The max-tortuosity atlas: a search per cell (porosity, radius, boundary, gap) and seed, judged held out");
    auto f = std::make_shared<AtlasFlags>();
    cmd->add_option("--config", f->config, "Atlas config JSON (droptort.atlas/1); optional with --resume");
    cmd->add_option("--out", f->out, "Output folder (an atlas found there with the same config is continued)")->required();
    cmd->add_flag("--resume", f->resume, "Continue the atlas saved in --out (its config.json)");
    return [f, &global]() {
        const fs::path out(f->out);
        const fs::path saved = out / "config.json", ckpt = out / "checkpoint.jsonl";
        AtlasConfig c;
        std::vector<Unit> units;
        std::vector<AtlasRun> runs;
        std::vector<CellReference> refs;
        std::vector<Unit> todo;
        bool has_header = false;
        mpi_agree([&] {
            if (f->config.empty() && !f->resume)
                throw InputError("--config", "is required (or --resume to continue --out)");
            if (f->resume && !fs::exists(saved))
                throw InputError("--resume", "no atlas to resume in '" + out.string() + "' (no config.json)");
            const std::string source = f->config.empty() ? saved.string() : f->config;
            c = atlas_config_from_json(read_json_file(source, f->config.empty() ? "--resume" : "--config"), "");
            for (std::size_t i = 0; i < c.cells.size(); ++i) {
                if (c.reference_media > 0) units.push_back({true, i, 0});
                for (std::uint64_t s : c.cells[i].seeds) units.push_back({false, i, s});
            }
            if (!mpi_root()) return;
            const std::string cfg_text = atlas_config_to_json(c).dump(1) + "\n";
            if (fs::exists(ckpt) && (!fs::exists(saved) || read_text_file(saved.string(), "--out") != cfg_text))
                throw InputError("--out", "'" + out.string() + "' holds an atlas with another config: use another --out");
            // Every cell's start medium first: a cell whose medium cannot be made (a non-overlapping
            // medium beyond the jamming limit) is an input error before anything is written.
            std::vector<Medium> media;
            for (const AtlasCell& cell : c.cells) media.push_back(atlas_medium(c, cell));
            std::error_code ec;
            fs::create_directories(out / "cells", ec);
            if (ec) throw InputError("--out", "cannot create folder '" + out.string() + "': " + ec.message());
            for (std::size_t i = 0; i < c.cells.size(); ++i) {
                fs::create_directories(out / "cells" / c.cells[i].id());
                write_file(out / "cells" / c.cells[i].id() / "medium.json", medium_to_json(media[i]).dump(1) + "\n");
            }
            write_file(saved, cfg_text);
            std::set<std::string> done;
            const auto lines = read_json_lines_truncating(ckpt);
            has_header = !lines.empty();
            if (has_header && schema_of(lines.front()) != kAtlasCheckpointSchema)
                throw InputError(ckpt.string(), "is not an atlas checkpoint");
            for (std::size_t n = 1; n < lines.size(); ++n) {
                const std::string where = ckpt.string() + ":" + std::to_string(n + 1);
                const nlohmann::json& l = lines[n];
                const bool ref = l.is_object() && l.value("kind", "") == "reference";
                Unit u;
                if (ref) {
                    refs.push_back(atlas_reference_from_json(l, where));
                    u = {true, refs.back().cell, 0};
                } else {
                    runs.push_back(atlas_run_from_json(l, where));
                    u = {false, runs.back().cell, runs.back().seed};
                }
                if (u.cell >= c.cells.size() || !done.insert(u.key()).second)
                    throw InputError(where, "is not a unit of this atlas, or a repeated one");
            }
            for (const Unit& u : units)
                if (!done.count(u.key())) todo.push_back(u);
        });

        Progress progress;
        auto run_unit = [&](const Unit& u) {
            return u.reference ? atlas_reference_to_json(atlas_reference(c, u.cell)).dump()
                               : atlas_run_to_json(atlas_run(c, u.cell, u.seed, &progress)).dump();
        };
        std::unique_ptr<WorkFarm> farm;
        if (mpi_distributed()) {
            farm = std::make_unique<WorkFarm>([&](const std::string& key) { return run_unit(unit_of(key)); },
                                              &progress.evaluations, 1, 0);
            if (!mpi_root()) {
                farm->serve();
                return 0;
            }
        }
        const std::size_t finished_before = units.size() - todo.size();
        if (!global.quiet && finished_before > 0)
            std::fprintf(stderr, "atlas: resuming, %zu/%zu units done\n", finished_before, units.size());
        // The tables of the units finished so far, rewritten as each one ends: a grid of hours can
        // be read (and an interrupted one committed) before it is complete.
        auto write_tables = [&] {
            const AtlasOutputs o = atlas_outputs(c, runs, refs);
            write_file(out / "atlas.csv", o.csv);
            write_file(out / "atlas.md", o.markdown);
            write_file(out / "summary.json", o.summary.dump(1) + "\n");
            return o;
        };
        write_tables();
        std::FILE* ck = std::fopen(ckpt.c_str(), "ab");
        if (!ck) throw std::runtime_error("cannot write '" + ckpt.string() + "'");
        if (!has_header) {
            std::fprintf(ck, "{\"schema\":\"%s\"}\n", kAtlasCheckpointSchema);
            std::fflush(ck);
        }

        const std::atomic<bool>& interrupted = install_ctrl_c();
        std::atomic<long> units_done{static_cast<long>(finished_before)};
        // What runs now (one rank: the unit in hand; over MPI ranks the units are elsewhere).
        std::mutex now_mu;
        std::string now;
        std::atomic<bool> finished{false};
        const auto t0 = std::chrono::steady_clock::now();
        std::thread progress_thread([&] {
            if (global.quiet || todo.empty()) return;
            ProgressLine line = ProgressLine::for_stderr();
            for (bool last = false; !last;) {
                for (int i = 0; i < 10 && !finished; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
                last = finished;
                const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                const long n = progress.evaluations.load() + (farm ? farm->remote_progress() : 0);
                std::string in_hand;
                {
                    std::lock_guard<std::mutex> lock(now_mu);
                    if (!now.empty()) in_hand = ", now " + now;
                }
                char buf[400];
                std::snprintf(buf, sizeof buf, "atlas: %ld/%zu units (cell references and runs), %ld evaluations, %.0f s%s%s",
                              units_done.load(), units.size(), n, el, in_hand.c_str(),
                              interrupted ? " (stopping after the units in flight)" : "");
                line.update(buf, el);
            }
            line.finish();
        });
        std::mutex mu;
        auto record = [&](const std::string& line) {
            const nlohmann::json j = nlohmann::json::parse(line);
            std::lock_guard<std::mutex> lock(mu);
            if (j.value("kind", "") == "reference") {
                refs.push_back(atlas_reference_from_json(j, "a unit's result"));
            } else {
                runs.push_back(atlas_run_from_json(j, "a unit's result"));
                const AtlasRun& r = runs.back();
                const AtlasCell& cell = c.cells[r.cell];
                const fs::path dir = out / "cells" / cell.id() / ("seed-" + std::to_string(r.seed));
                fs::create_directories(dir);
                write_file(dir / "best.json", r.best.dump(1) + "\n");
                write_picture(dir / "best.png", cell, r.best);
            }
            // The checkpoint line after the unit's files: a unit counts as done once they are in
            // place. The tables follow it (a kill between the two is made good on the next start).
            std::fputs((line + "\n").c_str(), ck);
            std::fflush(ck);
            ++units_done;
            write_tables();
        };
        std::exception_ptr failure;
        if (farm) {
            std::vector<std::string> keys;
            for (const Unit& u : todo) keys.push_back(u.key());
            try {
                farm->run(keys, [&](std::size_t, std::string line) { record(line); }, [&] { return interrupted.load(); });
            } catch (...) {
                failure = std::current_exception();
            }
            report_traffic(farm->traffic(), global.quiet, "atlas");
        } else {
            try {
                for (const Unit& u : todo) {
                    if (interrupted) break;
                    {
                        std::lock_guard<std::mutex> lock(now_mu);
                        const std::string id = c.cells[u.cell].id();
                        now = u.reference ? "the random media of " + id : id + " seed " + std::to_string(u.seed);
                    }
                    record(run_unit(u));
                }
                std::lock_guard<std::mutex> lock(now_mu);
                now.clear();
            } catch (...) {
                failure = std::current_exception();
            }
        }
        finished = true;
        progress_thread.join();
        farm.reset();
        signal(SIGINT, SIG_DFL);
        std::fclose(ck);
        if (failure) std::rethrow_exception(failure);
        if (interrupted) {
            if (!global.quiet)
                std::fprintf(stderr, "atlas: interrupted, %ld/%zu units kept in %s; run the same command again to continue\n",
                             units_done.load(), units.size(), ckpt.string().c_str());
            return 130;
        }
        const AtlasOutputs o = write_tables();
        if (!global.quiet) {
            std::printf("%s", o.markdown.c_str());
            std::printf("wrote %s/atlas.csv, atlas.md, summary.json and cells/ (%zu cells, %zu runs)\n", out.string().c_str(),
                        c.cells.size(), runs.size());
        }
        return 0;
    };
}

}  // namespace droptort
