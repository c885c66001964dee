// The exact savings of the evaluation path (docs/contributing.md#exact-savings): pooling a
// batch's droplets over every thread, stopping a candidate once its stuck or failed starts
// decide it, not simulating one whose porosity decides it, serving probe_paths from the
// evaluation's recording, decoding a ramp batch in parallel, and resuming the droplets of
// grain-wise moves from the layout moved. Each one, alone and all together, on several
// optimizers, a periodic medium and one between walls, on 1 and 2 threads, makes the same
// decisions as none of them: every candidate the same (its hash), the same best and
// improvements, the same counts, every feasible candidate's record bit for bit. And each saves
// something where it should.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "objectives/search_objective.hpp"
#include "search/evaluator.hpp"
#include "search/registry.hpp"
#include "search/search_config.hpp"
#include "test_helpers.hpp"

namespace droptort {
namespace {

using nlohmann::json;

// The sanitizer suite (at about a tenth of the speed) runs the periodic medium only, with every
// saving at once (on one and two threads); the release suite also runs each saving alone, and
// the walls medium.
#ifdef DROPTORT_SANITIZED
constexpr long kEvaluations = 30;
constexpr bool kFullGrid = false;
#else
constexpr long kEvaluations = 48;
constexpr bool kFullGrid = true;
#endif

struct Outcome {
    std::vector<EvalRecord> trace;
    std::optional<Improvement> best;
    std::vector<Improvement> improvements;
    long count = 0, failed = 0;
    std::string stop;
    long probes = 0, probes_served = 0, probe_steps_saved = 0;
    long resumed_steps = 0;
};

struct Case {
    std::string optimizer;
    json settings;
    std::string medium;  // "periodic" | "walls"
    ObjectiveSettings objective;
};

Medium medium_of(const std::string& kind) {
    if (kind == "periodic") return default_medium();
    Medium m = test::random_medium(0.75, 5);
    m.domain.periodic_x = false;
    for (Grain& g : m.grains) g.x = std::clamp(g.x, g.r, 1.0 - g.r);
    return m;
}

ObjectiveSettings small_robust(const std::string& infeasible = "reject") {
    ObjectiveSettings s = test::robust_objective(6, 2);
    s.infeasible = infeasible;
    return s;
}

// One search as SearchSession::run makes it, with the given savings, on 'threads' threads;
// 'replay': records an earlier run's checkpoint would serve.
Outcome search(const Case& c, const ExactSavings& savings, int threads, long evaluations = kEvaluations,
               std::vector<EvalRecord> replay = {}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    const std::uint64_t seed = 3;
    const Medium m = medium_of(c.medium);
    SearchObjective space(m, SimParams{}, c.objective, seed);
    std::unique_ptr<Optimizer> opt = make_optimizer(c.optimizer, c.settings);
    Budget budget;
    budget.max_evaluations = evaluations;
    Evaluator ev(space.objective(), budget);
    ev.set_savings(savings);
    ev.set_replay(std::move(replay));
    Outcome o;
    ev.set_sink([&](const EvalRecord& r) { o.trace.push_back(r); });
    ev.evaluate_start();
    opt->run(ev, seed);
    o.best = ev.best();
    o.improvements = ev.improvements();
    o.count = ev.count();
    o.failed = ev.failed();
    o.stop = ev.stop_reason();
    o.probes = ev.probes();
    o.probes_served = ev.probes_served();
    o.probe_steps_saved = ev.probe_steps_saved();
    o.resumed_steps = ev.resumed_steps();
    return o;
}

ExactSavings none() {
    ExactSavings s;
    s.pooled = s.stop_decided = s.skip_decided = s.recorded_paths = s.parallel_decode = s.resumed = false;
    return s;
}

// Each saving on its own (the shortcuts need the pooled path, so they come with it), then all.
std::vector<std::pair<std::string, ExactSavings>> variants() {
    std::vector<std::pair<std::string, ExactSavings>> v;
    if (!kFullGrid) return {{"all", ExactSavings{}}};
    ExactSavings s = none();
    s.pooled = true;
    v.push_back({"pooled", s});
    s.stop_decided = true;
    v.push_back({"pooled + stop", s});
    s.stop_decided = false;
    s.skip_decided = true;
    v.push_back({"pooled + skip", s});
    s.skip_decided = false;
    s.recorded_paths = true;
    v.push_back({"pooled + recorded paths", s});
    s.recorded_paths = false;
    s.resumed = true;
    v.push_back({"pooled + resumed", s});
    s = none();
    s.parallel_decode = true;
    v.push_back({"parallel decode", s});
    v.push_back({"all", ExactSavings{}});
    return v;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

std::string without_wall(const EvalRecord& r) {
    json j = record_to_json(r);
    j.erase("w");
    j.erase("c");
    return j.dump();
}

// The same decisions: the same candidates, best, improvements and counts; every candidate
// evaluated in full (no shortcut) the same record bit for bit; every other one infeasible with
// fitness 0 in both, and no shortcut taken where the reference's candidate was feasible.
void expect_same_decisions(const Outcome& ref, const Outcome& got, const std::string& where) {
    SCOPED_TRACE(where);
    ASSERT_EQ(got.trace.size(), ref.trace.size());
    EXPECT_EQ(got.count, ref.count);
    EXPECT_EQ(got.failed, ref.failed);
    EXPECT_EQ(got.stop, ref.stop);
    for (std::size_t i = 0; i < ref.trace.size(); ++i) {
        const EvalRecord& a = ref.trace[i];
        const EvalRecord& b = got.trace[i];
        ASSERT_EQ(b.hash, a.hash) << "evaluation " << a.index << ": another candidate";
        EXPECT_TRUE(a.e.shortcut.empty());
        if (b.e.shortcut.empty()) {
            EXPECT_EQ(without_wall(b), without_wall(a)) << "evaluation " << a.index;
        } else {
            EXPECT_FALSE(a.e.feasible) << "evaluation " << a.index;
            EXPECT_FALSE(b.e.feasible);
            EXPECT_EQ(b.e.fitness, 0.0);
            EXPECT_EQ(a.e.fitness, 0.0);
            EXPECT_EQ(b.e.porosity, a.e.porosity);
            EXPECT_EQ(b.e.violation, a.e.violation);
            EXPECT_LE(b.e.steps, a.e.steps);
            if (b.e.shortcut == "skipped") {
                EXPECT_EQ(b.e.status, "porosity");
                EXPECT_GT(b.e.violation, 0.0);
                EXPECT_EQ(b.e.steps, 0);
                EXPECT_EQ(b.e.value, 0.0);
            } else {
                ASSERT_EQ(b.e.shortcut, "stopped");
                EXPECT_TRUE(b.e.status == "stuck" || b.e.status == "failed") << b.e.status;
                EXPECT_TRUE(a.e.status == "stuck" || a.e.status == "failed") << a.e.status;
                EXPECT_LE(b.e.stuck_fraction, a.e.stuck_fraction);
                EXPECT_LT(b.e.steps, a.e.steps);
            }
        }
        EXPECT_EQ(std::memcmp(&b.best, &a.best, sizeof(double)), 0) << "evaluation " << a.index;  // NaN before any
    }
    ASSERT_EQ(got.best.has_value(), ref.best.has_value());
    if (ref.best) {
        EXPECT_EQ(got.best->index, ref.best->index);
        EXPECT_TRUE(same_bits(got.best->layout, ref.best->layout));
        EXPECT_EQ(got.best->e.value, ref.best->e.value);
    }
    ASSERT_EQ(got.improvements.size(), ref.improvements.size());
    for (std::size_t k = 0; k < ref.improvements.size(); ++k) {
        EXPECT_EQ(got.improvements[k].index, ref.improvements[k].index);
        EXPECT_TRUE(same_bits(got.improvements[k].layout, ref.improvements[k].layout));
    }
}

std::map<std::string, long> shortcuts_taken(const Outcome& o) {
    std::map<std::string, long> n;
    for (const EvalRecord& r : o.trace)
        if (!r.e.shortcut.empty()) ++n[r.e.shortcut];
    return n;
}

std::vector<Case> cases() {
    std::vector<Case> v;
    for (const std::string medium : {"periodic", "walls"}) {
        if (!kFullGrid && medium == "walls") continue;
        // Ramp search: 16 samples, 2 elites refined with 12 evaluations each, then the polish.
        v.push_back({"ramp-search", {{"batch", 4}, {"samples", 16}, {"elites", 2}, {"refine", 12}}, medium, small_robust()});
        v.push_back({"path-guided", {{"batch", 4}}, medium, small_robust()});
        v.push_back({"beam", {{"batch", 4}, {"beam", 2}, {"children", 3}, {"constructions", 1}}, medium, small_robust()});
        v.push_back({"map-elites", {{"batch", 4}, {"bins", 5}}, medium, small_robust()});
        v.push_back({"local-search", {{"batch", 4}}, medium, small_robust()});
    }
    // Under "penalty" an infeasible candidate's fitness needs its value: only a failed start
    // stops it, and no porosity skips it.
    v.push_back({"path-guided", {{"batch", 4}}, "periodic", small_robust("penalty")});
    return v;
}

TEST(ExactSavings, EachSavingAloneAndAllMakeTheSameDecisions) {
    std::map<std::string, long> taken;  // over the cases: shortcut -> candidates
    long served = 0;
    std::map<std::string, long> served_by, resumed_by;
    for (const Case& c : cases()) {
        const std::string name = c.optimizer + ", " + c.medium + ", " + c.objective.infeasible;
        const Outcome ref = search(c, none(), 1);
        ASSERT_EQ(ref.count, kEvaluations) << name;
        for (const auto& [label, s] : variants()) {
            const Outcome got = search(c, s, label == "all" ? 1 : 2);
            expect_same_decisions(ref, got, name + ", " + label);
            const auto n = shortcuts_taken(got);
            if (!s.stop_decided) {
                EXPECT_EQ(n.count("stopped"), 0u) << name << ", " << label;
            }
            if (!s.skip_decided) {
                EXPECT_EQ(n.count("skipped"), 0u) << name << ", " << label;
            }
            if (!s.recorded_paths) {
                EXPECT_EQ(got.probes_served, 0) << name << ", " << label;
            }
            if (!s.resumed) {
                EXPECT_EQ(got.resumed_steps, 0) << name << ", " << label;
            }
            if (c.objective.infeasible == "penalty") {
                EXPECT_TRUE(n.empty()) << name << ", " << label;
            }
            if (label == "all") {
                for (const auto& [k, count] : n) taken[c.optimizer + " " + k] += count;
                served += got.probes_served;
                served_by[c.optimizer] += got.probes_served;
                resumed_by[c.optimizer] += got.resumed_steps;
                // What recorded paths save: a probe's simulation of the candidate, each time.
                if (got.probes_served > 0) {
                    EXPECT_GT(got.probe_steps_saved, 0) << name;
                }
                // MAP-Elites keeps a new elite's recording instead of probing it when chosen.
                if (c.optimizer == "map-elites") {
                    EXPECT_LT(got.probes, ref.probes) << name;
                } else {
                    EXPECT_EQ(got.probes, ref.probes) << name;
                }
            }
        }
        // All on two threads too.
        expect_same_decisions(ref, search(c, ExactSavings{}, 2), name + ", all, 2 threads");
    }
    // Where each saves: ramp layouts out of the porosity band are skipped and the stuck ones
    // stopped; probes of accepted layouts (path-guided, the ramp search's polish), of kept
    // children (beam) and of new elites (MAP-Elites) are served from the recording.
    EXPECT_GT(taken["ramp-search skipped"], 0);
    EXPECT_GT(taken["ramp-search stopped"], 0);
    EXPECT_GT(served, 0);
    for (const char* opt : {"path-guided", "beam"}) EXPECT_GT(served_by[opt], 0) << opt;
    // Path-guided moves (and the ramp search's polish, which is one) resume their droplets.
    EXPECT_GT(resumed_by["path-guided"], 0);
    EXPECT_EQ(taken["beam stopped"], 0) << "beam keeps stuck children by value: never stopped";
}

TEST(ExactSavings, RecordedPathsAreTheProbesBitForBit) {
    // With a path recording declared, the evaluator serves the paths a probe gives, bit for
    // bit, and only for candidates of the last batch recorded at the same interval.
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    SearchObjective space(medium_of("periodic"), SimParams{}, small_robust(), 3);
    Budget budget;
    budget.max_evaluations = 8;
    Evaluator ev(space.objective(), budget);
    ev.set_shortcuts(Evaluator::fitness_only(20));
    std::vector<std::vector<double>> batch(4, space.objective().space().start);
    for (std::size_t k = 1; k < batch.size(); ++k) batch[k][2 * k] += 0.01 * static_cast<double>(k);
    const auto results = ev.evaluate(batch);
    std::size_t recorded = 0;
    for (std::size_t k = 0; k < batch.size(); ++k) {
        ASSERT_TRUE(results[k]);
        const auto* rec = ev.recorded_paths(k, 20);
        if (!results[k]->shortcut.empty()) {
            EXPECT_EQ(rec, nullptr);
            continue;
        }
        ASSERT_NE(rec, nullptr) << "candidate " << k;
        ++recorded;
        const auto probe = space.objective().probe_paths(batch[k], 20);
        ASSERT_EQ(rec->size(), probe.size());
        for (std::size_t d = 0; d < probe.size(); ++d) {
            ASSERT_EQ((*rec)[d].size(), probe[d].size());
            for (std::size_t q = 0; q < probe[d].size(); ++q)
                EXPECT_EQ(std::memcmp(&(*rec)[d][q], &probe[d][q], sizeof(PathPoint)), 0) << k << " " << d << " " << q;
        }
        EXPECT_EQ(ev.recorded_paths(k, 10), nullptr) << "recorded every 20 steps, not 10";
        const long served = ev.probes_served();
        EXPECT_EQ(ev.probe_paths(batch[k], 20).size(), probe.size());
        EXPECT_EQ(ev.probes_served(), served + 1);
    }
    EXPECT_GT(recorded, 0u);
    // Another layout is probed, not served.
    std::vector<double> other = batch[0];
    other[0] += 0.02;
    const long served = ev.probes_served();
    (void)ev.probe_paths(other, 20);
    EXPECT_EQ(ev.probes_served(), served);
}

TEST(ExactSavings, ACheckpointResumesAcrossSavings) {
    // A run with the savings resumed from one without them (and the other way round) serves
    // the other's records and goes on to the same decisions as either uninterrupted run.
    const Case c{"ramp-search", {{"batch", 4}, {"samples", 16}, {"elites", 2}, {"refine", 12}}, "periodic", small_robust()};
    const Outcome plain = search(c, none(), 2), saved = search(c, ExactSavings{}, 2);
    expect_same_decisions(plain, saved, "uninterrupted");
    for (int way = 0; way < 2; ++way) {
        const Outcome& first = way == 0 ? plain : saved;
        std::vector<EvalRecord> head(first.trace.begin(), first.trace.begin() + kEvaluations / 2);
        // A checkpoint line read back (the shortcut is in the checkpoint).
        for (EvalRecord& r : head) r = record_from_json(record_to_json(r), "checkpoint");
        const Outcome resumed = search(c, way == 0 ? ExactSavings{} : none(), 2, kEvaluations, head);
        expect_same_decisions(plain, resumed, way == 0 ? "saved after plain" : "plain after saved");
        for (std::size_t i = 0; i < head.size(); ++i) EXPECT_EQ(resumed.trace[i].e.shortcut, first.trace[i].e.shortcut);
    }
}

TEST(ExactSavings, ACheckpointLineWithoutTheShortcutReadsAsNone) {
    // Lines written before the shortcut field existed resume as evaluated in full.
    EvalRecord r;
    r.index = r.local = 1;
    r.e.status = "ok";
    json j = record_to_json(r);
    ASSERT_TRUE(j.contains("sc"));
    j.erase("sc");
    EXPECT_EQ(record_from_json(j, "line").e.shortcut, "");
    j["sc"] = "stopped";
    EXPECT_EQ(record_from_json(j, "line").e.shortcut, "stopped");
}

}  // namespace
}  // namespace droptort
