// The search layer through its library API: evaluator budget and determinism, the local
// search's monotone best, every NLopt algorithm within its budget, the porosity constraint.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <cmath>

#include "core/input_error.hpp"
#include "core/simulation.hpp"
#include "core/union_area.hpp"
#include "objectives/robustness.hpp"
#include "objectives/subspace_objective.hpp"
#include "objectives/tortuosity_objective.hpp"
#include "search/evaluator.hpp"
#include "search/nlopt_optimizer.hpp"
#include "search/registry.hpp"
#include "test_helpers.hpp"

namespace droptort {
namespace {

struct SearchRun {
    long count;
    std::vector<EvalRecord> trace;
    Improvement best;
};

SearchRun run_search(const Objective& obj, const std::string& optimizer, long evaluations,
               const nlohmann::json& settings = nlohmann::json::object(), std::uint64_t seed = 1) {
    Budget b;
    b.max_evaluations = evaluations;
    Evaluator ev(obj, b);
    SearchRun r;
    ev.set_sink([&](const EvalRecord& rec) { r.trace.push_back(rec); });
    ev.evaluate_start();
    make_optimizer(optimizer, settings)->run(ev, seed);
    r.count = ev.count();
    if (ev.best()) r.best = *ev.best();
    return r;
}

TEST(Evaluator, BatchPastTheBudgetIsNotEvaluated) {
    const TortuosityObjective obj(test::random_medium(0.8, 1), SimParams{}, test::single_objective(), 1);
    Budget b;
    b.max_evaluations = 3;
    Evaluator ev(obj, b);
    const auto x = obj.space().start;
    const auto r = ev.evaluate(std::vector<std::vector<double>>(5, x));
    EXPECT_TRUE(r[0] && r[1] && r[2]);
    EXPECT_FALSE(r[3] || r[4]);
    EXPECT_EQ(ev.count(), 3);
    EXPECT_TRUE(ev.stopped());
    EXPECT_EQ(ev.stop_reason(), "evaluations");
    EXPECT_FALSE(ev.evaluate(x));
}

TEST(Evaluator, CpuTimeBudgetStopsOnceTheProcessHasSpentIt) {
    const TortuosityObjective obj(test::random_medium(0.8, 1), SimParams{}, test::single_objective(), 1);
    Budget b;
    b.max_evaluations = 1000000;
    b.max_cpu_seconds = 0.3;
    Evaluator ev(obj, b);
    std::vector<EvalRecord> recs;
    ev.set_sink([&](const EvalRecord& r) { recs.push_back(r); });
    const auto x = obj.space().start;
    while (ev.evaluate(std::vector<std::vector<double>>(2, x))[0]) {
    }
    EXPECT_EQ(ev.stop_reason(), "time");
    EXPECT_GE(ev.elapsed_cpu(), 0.3);
    ASSERT_GE(recs.size(), 2u);
    EXPECT_LT(recs[recs.size() - 3].cpu, 0.3);  // the batch before the last was within it
    for (std::size_t i = 1; i < recs.size(); ++i) EXPECT_GE(recs[i].cpu, recs[i - 1].cpu);
    // An earlier run's CPU seconds count: past the budget already, nothing is evaluated.
    Evaluator resumed(obj, b, 0.0, 0.5);
    EXPECT_EQ(resumed.stop_reason(), "time");
    EXPECT_FALSE(resumed.evaluate(x));
}

TEST(Evaluator, ReplayServesRecordsAndRejectsADifferentSearch) {
    const TortuosityObjective obj(test::random_medium(0.8, 1), SimParams{}, test::single_objective(), 1);
    Budget b;
    b.max_evaluations = 10;
    std::vector<EvalRecord> recs;
    {
        Evaluator ev(obj, b);
        ev.set_sink([&](const EvalRecord& r) { recs.push_back(r); });
        ev.evaluate_start();
    }
    ASSERT_EQ(recs.size(), 1u);
    Evaluator again(obj, b);
    again.set_replay(recs);
    const auto e = again.evaluate_start();
    ASSERT_TRUE(e);
    EXPECT_EQ(e->value, recs[0].e.value);
    Evaluator other(obj, b);
    other.set_replay(recs);
    std::vector<double> moved = obj.space().start;
    moved[0] += 0.01;
    EXPECT_THROW(other.evaluate(moved), std::runtime_error);
}

TEST(LocalSearch, BestNeverDecreasesAndBeatsTheStartWithin200Evaluations) {
    MediumSpec spec;  // the default medium: overlapping, r = 0.05, porosity 0.7, seed 1
    const TortuosityObjective obj(generate_medium(spec), SimParams{}, test::robust_objective(8), 1);
    const SearchRun r = run_search(obj, "local-search", 200);
    ASSERT_EQ(r.count, 200);
    double prev = -INFINITY;
    for (const EvalRecord& rec : r.trace) {
        if (std::isnan(rec.best)) continue;
        EXPECT_GE(rec.best, prev) << "evaluation " << rec.index;
        prev = rec.best;
    }
    EXPECT_GT(r.best.e.value, r.trace.front().e.value);
    EXPECT_GT(r.best.index, 1);
}

TEST(LocalSearch, ThreadCountDoesNotChangeTheTrace) {
    const TortuosityObjective obj(test::random_medium(0.8, 2), SimParams{}, test::robust_objective(8), 3);
    const nlohmann::json batch = {{"batch", 4}};
    SearchRun one, two;
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
        one = run_search(obj, "local-search", 41, batch);
    }
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
        two = run_search(obj, "local-search", 41, batch);
    }
    ASSERT_EQ(one.trace.size(), two.trace.size());
    for (std::size_t i = 0; i < one.trace.size(); ++i) {
        EXPECT_EQ(one.trace[i].hash, two.trace[i].hash);
        EXPECT_EQ(one.trace[i].e.value, two.trace[i].e.value);
    }
    EXPECT_EQ(one.best.layout, two.best.layout);
}

TEST(Nlopt, EveryAlgorithmRunsAndStopsAtItsBudget) {
    // A small layout: 12 grains, 24 coordinates, the fast single objective.
    MediumSpec spec;
    spec.grain_count = 12;
    spec.seed = 4;
    const TortuosityObjective obj(generate_medium(spec), SimParams{}, test::single_objective(), 1);
    for (const NloptAlgorithmInfo& a : nlopt_algorithms()) {
        const SearchRun r = run_search(obj, "nlopt:" + a.name, 40);
        EXPECT_EQ(r.count, 40) << a.name;
        EXPECT_EQ(r.trace.size(), 40u) << a.name;
        for (std::size_t i = 0; i < r.trace.size(); ++i) EXPECT_EQ(r.trace[i].index, static_cast<long>(i + 1));
    }
}

TEST(Nlopt, MultiStartIsDeterministicAcrossThreads) {
    const TortuosityObjective obj(test::random_medium(0.8, 5), SimParams{}, test::single_objective(), 1);
    const nlohmann::json s = {{"starts", 3}};
    SearchRun one, two;
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
        one = run_search(obj, "nlopt:GN_CRS2_LM", 60, s, 7);
    }
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
        two = run_search(obj, "nlopt:GN_CRS2_LM", 60, s, 7);
    }
    ASSERT_EQ(one.trace.size(), two.trace.size());
    for (std::size_t i = 0; i < one.trace.size(); ++i) {
        EXPECT_EQ(one.trace[i].hash, two.trace[i].hash) << i;
        EXPECT_EQ(one.trace[i].stream, two.trace[i].stream);
    }
    EXPECT_EQ(one.best.e.value, two.best.e.value);
}

TEST(Constraints, BestLayoutKeepsThePorosityWithinTolerance) {
    const Medium start = test::random_medium(0.7, 6);
    ObjectiveSettings s = test::single_objective();
    s.porosity_tolerance = 0.01;
    const TortuosityObjective obj(start, SimParams{}, s, 1);
    for (const char* opt : {"random-search", "nlopt:LN_COBYLA", "local-search"}) {
        const SearchRun r = run_search(obj, opt, 80);
        const double phi = measured_porosity(with_layout(start, r.best.layout));
        EXPECT_LE(std::abs(phi - obj.start_porosity()), 0.01 + 1e-12) << opt;
        EXPECT_TRUE(r.best.e.feasible);
        for (const EvalRecord& rec : r.trace)
            if (rec.e.feasible) {
                EXPECT_LE(rec.e.violation, 0.0);
            }
    }
}

TEST(Objective, StuckIsNeverAnImprovementAndRobustCountsStuckAsZero) {
    std::vector<Grain> floor;
    for (int i = 0; i < 20; ++i) floor.push_back({0.05 * i, 0.5, 0.04});
    const Medium closed = test::medium_of(floor);
    const TortuosityObjective s(closed, SimParams{}, test::single_objective(), 1);
    const Evaluation e = s.evaluate(s.space().start);
    EXPECT_EQ(e.status, "stuck");
    EXPECT_FALSE(e.feasible);
    EXPECT_EQ(e.fitness, 0.0);
    ObjectiveSettings r;
    r.starts = 4;
    const TortuosityObjective robust(closed, SimParams{}, r, 1);
    const Evaluation er = robust.evaluate(robust.space().start);
    EXPECT_EQ(er.stuck_fraction, 1.0);
    EXPECT_EQ(er.value, 0.0);
    EXPECT_FALSE(er.feasible);
}

TEST(Objective, RobustOffsetsAreCommonRandomNumbers) {
    const Medium m = test::random_medium(0.7, 1);
    const ObjectiveSettings s = test::robust_objective(8);
    const TortuosityObjective a(m, SimParams{}, s, 5), b(m, SimParams{}, s, 5);
    const TortuosityObjective c(m, SimParams{}, s, 6);
    EXPECT_EQ(a.start_xs(), b.start_xs());
    EXPECT_NE(a.start_xs(), c.start_xs());
    for (double x : a.start_xs()) EXPECT_LE(std::abs(x - 0.5), 1e-3);
    EXPECT_EQ(a.evaluate(a.space().start).value, b.evaluate(b.space().start).value);
}

// The inlet starts come after the jitter starts, one in each strip of width W / M, and adding
// them leaves the jitter starts as they were.
TEST(Objective, InletStartsSpanTheWidthAfterTheJitterStarts) {
    const Medium m = test::random_medium(0.7, 1);
    ObjectiveSettings s;
    s.starts = 3;
    s.inlet_starts = 5;
    const TortuosityObjective plain(m, SimParams{}, test::robust_objective(3), 7), mixed(m, SimParams{}, s, 7);
    ASSERT_EQ(mixed.start_xs().size(), 8u);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(mixed.start_xs()[k], plain.start_xs()[k]);
    for (int k = 0; k < 5; ++k) {
        EXPECT_GE(mixed.start_xs()[3 + k], k * 0.2);
        EXPECT_LT(mixed.start_xs()[3 + k], (k + 1) * 0.2);
    }
    // The stored settings rebuild the same starts whatever the seed (a replay of best.json).
    const nlohmann::json stored = mixed.settings();
    ObjectiveSettings again = s;
    again.offsets = stored["offsets"].get<std::vector<double>>();
    again.inlet_offsets = stored["inlet_offsets"].get<std::vector<double>>();
    EXPECT_EQ(TortuosityObjective(m, SimParams{}, again, 99).start_xs(), mixed.start_xs());
    // With the single objective the inlet starts are a setting given where it does not apply.
    EXPECT_THROW(objective_settings_from_json({{"kind", "single"}, {"inlet_starts", 5}}, "objective"), InputError);
    EXPECT_EQ(TortuosityObjective(m, SimParams{}, test::single_objective(), 7).start_xs().size(), 1u);
    ObjectiveSettings bad = s;
    bad.inlet_offsets = {0.5, 1.0, 0.0, 0.0, 0.0};
    EXPECT_THROW(bad.validate(), InputError);
}

TEST(Robustness, HeldOutReportHasEveryLevel) {
    const auto levels = held_out_robustness(test::random_medium(0.8, 1), SimParams{}, RobustnessSettings{10, {1e-9, 1e-3}}, 1);
    ASSERT_EQ(levels.size(), 3u);  // two epsilons, then the inlet level
    for (const auto& l : levels) {
        EXPECT_EQ(l.starts, 10);
        EXPECT_GE(l.mean_exited, 1.0);
        EXPECT_LE(l.min, l.median);
    }
    EXPECT_FALSE(levels[0].inlet);
    EXPECT_EQ(levels[1].epsilon, 1e-3);
    EXPECT_TRUE(levels[2].inlet);
}

TEST(Robustness, InletStartsAreStratifiedAcrossTheWidthAndLeaveTheEpsilonLevelsAlone) {
    Medium m = test::random_medium(0.8, 1);
    m.domain.width = 2.0;
    RobustnessSettings s{40, {1e-6, 1e-3}};
    const auto with = held_out_starts(m, s, 7);
    s.inlet = false;
    const auto without = held_out_starts(m, s, 7);
    ASSERT_EQ(with.size(), 3u);
    ASSERT_EQ(without.size(), 2u);
    EXPECT_EQ(with[0], without[0]);  // the epsilon levels do not depend on the switch
    EXPECT_EQ(with[1], without[1]);
    for (double x : with[1]) EXPECT_LE(std::abs(x - 1.0), 1e-3);
    ASSERT_EQ(with[2].size(), 40u);
    for (std::size_t k = 0; k < 40; ++k) {  // one start in each strip of width W / N
        EXPECT_GE(with[2][k], k * 0.05) << k;
        EXPECT_LT(with[2][k], (k + 1) * 0.05) << k;
    }
    EXPECT_NE(held_out_starts(m, RobustnessSettings{40}, 8)[3], held_out_starts(m, RobustnessSettings{40}, 7)[3]);
    // The report's inlet level is T over exactly these starts.
    s.inlet = true;
    const auto levels = held_out_robustness(m, SimParams{}, RobustnessSettings{6, {1e-3}}, 7);
    const auto xs = held_out_starts(m, RobustnessSettings{6, {1e-3}}, 7)[1];
    const auto drops = simulate_droplets(m, SimParams{}, xs);
    double sum = 0.0;
    int stuck = 0;
    for (const auto& d : drops) {
        if (d.status == Status::exited) sum += d.tortuosity;
        if (d.status == Status::stuck) ++stuck;
    }
    EXPECT_EQ(levels[1].mean, sum / 6);
    EXPECT_EQ(levels[1].stuck_fraction, stuck / 6.0);
}

TEST(Robustness, JsonRoundTripIsStrictAndReadsOldFiles) {
    const auto levels = held_out_robustness(test::random_medium(0.8, 1), SimParams{}, RobustnessSettings{5, {1e-3}}, 1);
    const nlohmann::json j = robustness_to_json(levels);
    EXPECT_EQ(j[0]["level"], "epsilon");
    EXPECT_EQ(j[1]["level"], "inlet");
    EXPECT_TRUE(j[1]["epsilon"].is_null());
    const auto back = robustness_from_json(nlohmann::json::parse(j.dump()), "r");
    ASSERT_EQ(back.size(), 2u);
    for (std::size_t l = 0; l < 2; ++l) {
        EXPECT_EQ(back[l].inlet, levels[l].inlet);
        EXPECT_EQ(back[l].epsilon, levels[l].epsilon);
        EXPECT_EQ(back[l].mean, levels[l].mean);
        EXPECT_EQ(back[l].median, levels[l].median);
        EXPECT_EQ(back[l].stuck_fraction, levels[l].stuck_fraction);
    }
    // Files written before the inlet level: no "level" key, an epsilon level.
    const auto old = robustness_from_json(nlohmann::json::parse(
        R"([{"epsilon": 1e-9, "starts": 8, "mean": 1.5, "mean_exited": 1.5, "median": 1.4, "min": 1.2,
             "stuck_fraction": 0, "failed": 0}])"), "r");
    ASSERT_EQ(old.size(), 1u);
    EXPECT_FALSE(old[0].inlet);
    EXPECT_EQ(old[0].epsilon, 1e-9);
    auto error_of = [](const char* text) {
        try {
            robustness_from_json(nlohmann::json::parse(text), "r");
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_EQ(error_of(R"([{"level": "middle", "epsilon": 0.1}])").rfind("r.level: must be", 0), 0u);
    EXPECT_EQ(error_of(R"([{"level": "inlet", "epsilon": 0.1}])").rfind("r.epsilon: must be null", 0), 0u);
    EXPECT_EQ(error_of(R"([{"level": "epsilon", "epsilon": null}])").rfind("r.epsilon: must be a number", 0), 0u);
    EXPECT_EQ(error_of(R"([{"level": "inlet", "epsilon": null, "width": 1}])").rfind("r.width: unknown key", 0), 0u)
        << error_of(R"([{"level": "inlet", "epsilon": null, "width": 1}])");
}

TEST(Robustness, SettingsNeedALevel) {
    RobustnessSettings s{5, {}, false};
    EXPECT_THROW(s.validate(), InputError);
    s.inlet = true;
    EXPECT_NO_THROW(s.validate());
    EXPECT_EQ(held_out_starts(test::random_medium(0.8, 1), s, 1).size(), 1u);
}

TEST(Subspace, OnlyTheChosenGrainsMove) {
    const Medium m = test::random_medium(0.7, 1);
    const TortuosityObjective full(m, SimParams{}, test::single_objective(), 1);
    const SubspaceObjective sub(full, {2, 5});
    ASSERT_EQ(sub.space().size(), 4u);
    std::vector<double> x = sub.space().start;
    for (double& v : x) v += 0.01;
    const auto big = sub.expand(x);
    for (std::size_t c = 0; c < big.size(); ++c) {
        const int g = full.space().grain[c];
        if (g == 2 || g == 5) EXPECT_NE(big[c], full.space().start[c]);
        else EXPECT_EQ(big[c], full.space().start[c]);
    }
}

TEST(Registry, UnknownNamesAndSettingsNameTheField) {
    EXPECT_THROW(make_optimizer("nope"), InputError);
    EXPECT_THROW(make_optimizer("nlopt:LN_FOO"), InputError);
    try {
        make_optimizer("local-search", {{"stepp", 1}});
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(e.field(), "optimizer_settings.stepp");
    }
    try {
        make_optimizer("local-search", {{"batch", 0}});
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(e.field(), "optimizer_settings.batch");
    }
    EXPECT_GE(optimizer_specs().size(), 14u);
}

}  // namespace
}  // namespace droptort
