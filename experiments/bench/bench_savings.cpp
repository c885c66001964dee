// droptort_bench_savings: what the exact savings of the evaluation path buy (not part of ctest).
//   build/release/experiments/bench/droptort_bench_savings [--evaluations N] [--optimizer NAME]
//       [--config FILE] [--seed S] [--rounds R] [--variants none,pooled,...,all] [--no-kernel]
// Two measurements, each alternating today's path and the new ones in every round, and the
// ratios pair by pair (the median and the range), so that a machine whose speed drifts still
// compares like with like:
//   kernel  a batch of 8 candidate layouts (the default medium, every coordinate jittered) x
//           the default objective's 32 starts, simulated as the evaluator did before (one
//           candidate per TBB task, simulate_droplets) and pooled (simulate_droplet_groups):
//           wall ns per point-step, and the pooled run's lane use;
//   search  the search of the config (default: the default search) at a fixed evaluation
//           count in-process (SearchSession's evaluator and optimizer, without the held-out
//           report), once per variant of ExactSavings and round: evaluations per second, and
//           from the records (the trace's steps and shortcut columns) the steps each saving
//           did not simulate, against the run with none; every variant's decisions are checked
//           against that run's (the same candidates and the same best, bit for bit).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/random_stream.hpp"
#include "core/simulation.hpp"
#include "objectives/search_objective.hpp"
#include "search/evaluator.hpp"
#include "search/registry.hpp"
#include "search/search_config.hpp"

namespace {

using namespace droptort;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n == 0 ? 0.0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string range(const std::vector<double>& v) {
    char b[64];
    std::snprintf(b, sizeof b, "[%.3f, %.3f]", *std::min_element(v.begin(), v.end()),
                  *std::max_element(v.begin(), v.end()));
    return b;
}

// ---- kernel: one batch, per candidate (before) and pooled ----

void bench_kernel(int rounds) {
    const Medium base = default_medium();
    const SimParams p;
    const TortuosityObjective objective(base, p, ObjectiveSettings{}, 1);
    const std::vector<double>& starts = objective.start_xs();
    std::vector<Medium> media;
    for (int k = 0; k < 8; ++k) {
        RandomStream rng(7, static_cast<std::uint64_t>(k));
        Medium m = base;
        for (Grain& g : m.grains) {
            g.x += rng.uniform(-0.005, 0.005);
            g.y = std::clamp(g.y + rng.uniform(-0.005, 0.005), 0.0, 1.0);
        }
        media.push_back(std::move(m));
    }
    std::vector<double> before, pooled, ratio;
    DropletPoolStats stats;
    double point_steps = 0.0;
    for (int r = 0; r < rounds; ++r) {
        // Before: one candidate per task, its droplets in its own blocks (the evaluator's old loop).
        Clock::time_point t0 = Clock::now();
        std::vector<std::vector<DropletResult>> a(media.size());
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, media.size(), 1), [&](const auto& range) {
            for (std::size_t i = range.begin(); i != range.end(); ++i) a[i] = simulate_droplets(media[i], p, starts);
        });
        const double ta = seconds_since(t0);
        t0 = Clock::now();
        std::vector<DropletGroup> groups;
        for (const Medium& m : media) groups.push_back({&m, starts, {}});
        DropletPoolStats s;
        const auto b = simulate_droplet_groups(groups, p, SimOptions{}, &s);
        const double tb = seconds_since(t0);
        point_steps = 0.0;
        for (std::size_t i = 0; i < media.size(); ++i)
            for (std::size_t k = 0; k < starts.size(); ++k) {
                point_steps += static_cast<double>(a[i][k].steps) * p.np;
                if (a[i][k].steps != b[i].drops[k].steps || a[i][k].path_length != b[i].drops[k].path_length) {
                    std::fprintf(stderr, "pooled result differs (candidate %zu, start %zu)\n", i, k);
                    std::exit(1);
                }
            }
        before.push_back(ta * 1e9 / point_steps);
        pooled.push_back(tb * 1e9 / point_steps);
        ratio.push_back(tb / ta);
        stats = s;
    }
    std::printf("kernel: 8 candidates x %zu starts, %.0f point-steps per batch, %d rounds\n", starts.size(),
                point_steps, rounds);
    std::printf("  per candidate (before)  %8.2f ns per point-step (median, wall)\n", median(before));
    std::printf("  pooled                  %8.2f ns per point-step (median, wall)\n", median(pooled));
    std::printf("  pooled / before         %8.3f %s (time ratio pair by pair)\n", median(ratio), range(ratio).c_str());
    std::printf("  pooled lane use         %8.3f (live droplet steps / lane steps), %ld splits\n",
                static_cast<double>(stats.droplet_steps) / static_cast<double>(std::max(1L, stats.lane_steps)),
                stats.splits);
}

// ---- resumed: grain-wise moves of one layout, fresh and resumed from its recording ----

void bench_resumed(int rounds) {
    const Medium base = default_medium();
    const SimParams p;
    const TortuosityObjective objective(base, p, ObjectiveSettings{}, 1);
    const std::vector<double>& starts = objective.start_xs();
    MediumRecording parent;
    {
        DropletGroup g{&base, starts, {}};
        g.record = &parent;
        simulate_droplet_groups(std::span<const DropletGroup>(&g, 1), p);
    }
    // 8 children, each with one grain moved (grains spread over the box).
    std::vector<Medium> media;
    for (std::size_t k = 0; k < 8; ++k) {
        Medium m = base;
        Grain& g = m.grains[(k * 5 + 2) % m.grains.size()];
        g.x += 0.003;
        g.y += 0.002;
        media.push_back(std::move(m));
    }
    std::vector<double> fresh_t, resumed_t, ratio;
    DropletPoolStats fs, rs;
    double steps = 0.0;
    for (int r = 0; r < rounds; ++r) {
        std::vector<DropletGroup> groups;
        for (const Medium& m : media) groups.push_back({&m, starts, {}});
        DropletPoolStats a, b;
        Clock::time_point t0 = Clock::now();
        const auto fresh = simulate_droplet_groups(groups, p, SimOptions{}, &a);
        const double ta = seconds_since(t0);
        for (DropletGroup& g : groups) g.resume = &parent;
        t0 = Clock::now();
        const auto resumed = simulate_droplet_groups(groups, p, SimOptions{}, &b);
        const double tb = seconds_since(t0);
        steps = 0.0;
        for (std::size_t i = 0; i < media.size(); ++i)
            for (std::size_t k = 0; k < starts.size(); ++k) {
                steps += static_cast<double>(fresh[i].drops[k].steps);
                if (fresh[i].drops[k].steps != resumed[i].drops[k].steps ||
                    fresh[i].drops[k].path_length != resumed[i].drops[k].path_length) {
                    std::fprintf(stderr, "resumed result differs (candidate %zu, start %zu)\n", i, k);
                    std::exit(1);
                }
            }
        fresh_t.push_back(ta);
        resumed_t.push_back(tb);
        ratio.push_back(tb / ta);
        fs = a;
        rs = b;
    }
    std::printf("resumed: 8 layouts of one grain moved x %zu starts, %.0f droplet steps, %d rounds\n", starts.size(),
                steps, rounds);
    std::printf("  steps resumed           %8.3f of the steps\n", static_cast<double>(rs.resumed_steps) / steps);
    std::printf("  resumed / fresh         %8.3f %s (time ratio pair by pair)\n", median(ratio), range(ratio).c_str());
    std::printf("  lane use fresh, resumed %8.3f %8.3f (live droplet steps / lane steps)\n",
                static_cast<double>(fs.droplet_steps) / static_cast<double>(std::max(1L, fs.lane_steps)),
                static_cast<double>(rs.droplet_steps) / static_cast<double>(std::max(1L, rs.lane_steps)));
}

// ---- search: one run per variant ----

struct Run {
    double seconds = 0.0;
    std::vector<EvalRecord> records;
    std::optional<Improvement> best;
    long probe_steps_saved = 0, probes_served = 0, resumed_steps = 0;
};

Run run_search(const SearchConfig& config, const Medium& start, const ExactSavings& savings) {
    SearchObjective space(start, config.params, config.objective, config.seed, config.restrict_distance,
                          config.encoding);
    std::unique_ptr<Optimizer> opt = make_optimizer(config.optimizer, config.optimizer_settings);
    Budget budget;
    budget.max_evaluations = config.evaluations;
    Run run;
    const Clock::time_point t0 = Clock::now();
    Evaluator ev(space.objective(), budget);
    ev.set_savings(savings);
    ev.set_sink([&](const EvalRecord& r) { run.records.push_back(r); });
    ev.evaluate_start();
    opt->run(ev, config.seed);
    run.seconds = seconds_since(t0);
    run.best = ev.best();
    run.probe_steps_saved = ev.probe_steps_saved();
    run.probes_served = ev.probes_served();
    run.resumed_steps = ev.resumed_steps();
    return run;
}

ExactSavings variant(const std::string& name) {
    ExactSavings s;
    if (name == "all") return s;
    s.pooled = s.stop_decided = s.skip_decided = s.recorded_paths = s.parallel_decode = s.resumed = false;
    if (name == "none") return s;
    if (name == "decode") {
        s.parallel_decode = true;
        return s;
    }
    s.pooled = true;
    if (name == "pooled") return s;
    if (name == "stop") s.stop_decided = true;
    else if (name == "skip") s.skip_decided = true;
    else if (name == "paths") s.recorded_paths = true;
    else if (name == "resumed") s.resumed = true;
    else throw std::runtime_error("unknown variant '" + name + "' (none, pooled, stop, skip, paths, resumed, decode, all)");
    return s;
}

bool same_decisions(const Run& a, const Run& b) {
    if (a.records.size() != b.records.size() || a.best.has_value() != b.best.has_value()) return false;
    for (std::size_t i = 0; i < a.records.size(); ++i)
        if (a.records[i].hash != b.records[i].hash || a.records[i].e.feasible != b.records[i].e.feasible) return false;
    return !a.best || (a.best->index == b.best->index && same_candidate(a.best->layout, b.best->layout) &&
                       a.best->e.value == b.best->e.value);
}

void bench_search(const SearchConfig& config, const Medium& start, const std::vector<std::string>& names, int rounds) {
    std::map<std::string, std::vector<double>> secs, ratios;
    std::map<std::string, Run> last;
    bool identical = true;
    for (int r = 0; r < rounds; ++r) {
        // Rotated each round, so that no variant always runs first (a cold or a warm machine).
        std::vector<std::string> order = names;
        std::rotate(order.begin(), order.begin() + r % static_cast<int>(order.size()), order.end());
        std::map<std::string, double> t;
        for (const std::string& n : order) {
            Run run = run_search(config, start, variant(n));
            t[n] = run.seconds;
            secs[n].push_back(run.seconds);
            last[n] = std::move(run);
        }
        for (const std::string& n : names)
            if (t.count("none")) ratios[n].push_back(t[n] / t["none"]);
        if (last.count("none"))
            for (const std::string& n : names) identical = identical && same_decisions(last["none"], last[n]);
    }
    const long evaluations = static_cast<long>(last[names.front()].records.size());
    std::printf("search: %s, %ld evaluations, seed %llu, %d rounds\n", config.optimizer.c_str(), evaluations,
                static_cast<unsigned long long>(config.seed), rounds);
    std::printf("  %-8s %10s %12s %22s %14s %14s %14s %14s %14s\n", "variant", "seconds", "evals/s", "time / none",
                "steps", "stopped saved", "skipped saved", "probes saved", "resumed saved");
    const Run* ref = last.count("none") ? &last["none"] : nullptr;
    for (const std::string& n : names) {
        const Run& run = last[n];
        long steps = 0, stopped = 0, skipped = 0;
        for (std::size_t i = 0; i < run.records.size(); ++i) {
            const EvalRecord& x = run.records[i];
            steps += x.e.steps;
            if (!ref || i >= ref->records.size()) continue;
            const long before = ref->records[i].e.steps;
            if (x.e.shortcut == "stopped") stopped += before - x.e.steps;
            if (x.e.shortcut == "skipped") skipped += before;
        }
        const double s = median(secs[n]);
        std::string ratio = ratios.count(n) ? (std::to_string(median(ratios[n])).substr(0, 5) + " " + range(ratios[n])) : "-";
        std::printf("  %-8s %10.2f %12.2f %22s %14ld %14ld %14ld %14ld %14ld\n", n.c_str(), s, evaluations / s,
                    ratio.c_str(), steps, stopped, skipped, run.probe_steps_saved, run.resumed_steps);
    }
    if (ref) std::printf("  decisions identical to none: %s\n", identical ? "yes" : "NO");
    if (!identical) std::exit(1);
}

std::vector<std::string> split(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream in(s);
    for (std::string item; std::getline(in, item, ',');)
        if (!item.empty()) out.push_back(item);
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        SearchConfig config;
        nlohmann::json doc = nlohmann::json::object();
        std::string optimizer;
        long evaluations = 300;
        std::uint64_t seed = 1;
        int rounds = 3;
        bool kernel = true;
        std::vector<std::string> names = {"none", "pooled", "stop", "skip", "paths", "resumed", "decode", "all"};
        for (int i = 1; i < argc; ++i) {
            const std::string a = argv[i];
            auto value = [&]() -> std::string {
                if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
                return argv[++i];
            };
            if (a == "--evaluations") evaluations = std::stol(value());
            else if (a == "--optimizer") optimizer = value();
            else if (a == "--seed") seed = std::stoull(value());
            else if (a == "--rounds") rounds = std::stoi(value());
            else if (a == "--variants") names = split(value());
            else if (a == "--no-kernel") kernel = false;
            else if (a == "--config") {
                std::ifstream f(value());
                if (!f) throw std::runtime_error("cannot read the config");
                doc = nlohmann::json::parse(f);
            } else {
                std::fprintf(stderr,
                             "usage: droptort_bench_savings [--evaluations N] [--optimizer NAME] [--config FILE] "
                             "[--seed S] [--rounds R] [--variants none,pooled,stop,skip,paths,resumed,decode,all] "
                             "[--no-kernel]\n");
                return 2;
            }
        }
        config = search_config_from_json(doc, "config");
        if (!optimizer.empty()) {
            config.optimizer = optimizer;
            if (!doc.contains("optimizer_settings")) config.optimizer_settings = nlohmann::json::object();
        }
        config.evaluations = evaluations;
        config.seed = seed;
        resolve_optimizer_settings(config);
        const Medium start = resolve_medium(config);
        if (kernel) {
            bench_kernel(rounds);
            bench_resumed(rounds);
        }
        bench_search(config, start, names, rounds);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "droptort_bench_savings: %s\n", e.what());
        return 1;
    }
    return 0;
}
