// Racing over the starts (EvaluationShortcuts::race_starts, the ramp search's `race`): a
// candidate whose first round of starts falls below the threshold is decided on it, every other
// one gets a full run's evaluation bit for bit; the same on one and two threads; the ramp
// search's refinement races when asked and is unchanged when not; a racing run resumes from its
// checkpoint records to the uninterrupted trace.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <algorithm>
#include <cstring>
#include <optional>

#include <nlohmann/json.hpp>

#include "core/input_error.hpp"
#include "core/random_stream.hpp"
#include "core/simulation.hpp"
#include "core/union_area.hpp"
#include "objectives/search_objective.hpp"
#include "search/evaluator.hpp"
#include "search/registry.hpp"
#include "search/search_config.hpp"
#include "test_helpers.hpp"

namespace droptort {
namespace {

using nlohmann::json;

#ifdef DROPTORT_SANITIZED
constexpr int kCandidates = 4;
#else
constexpr int kCandidates = 8;
#endif

std::string record_text(const Evaluation& e) {
    EvalRecord r;
    r.e = e;
    json j = record_to_json(r);
    j.erase("w");
    j.erase("c");
    return j.dump();
}

// The start layout and copies with three grains moved at random each (some of them worse than
// the start, some not).
std::vector<std::vector<double>> candidates(const Objective& o) {
    std::vector<std::vector<double>> xs{o.space().start};
    const std::size_t grains = o.space().size() / 2;
    for (int k = 1; k < kCandidates; ++k) {
        RandomStream rng(11, static_cast<std::uint64_t>(k));
        std::vector<double> x = o.space().start;
        for (int moved = 0; moved < 3; ++moved) {
            const std::size_t g = 2 * static_cast<std::size_t>(rng.below(grains));
            for (std::size_t q : {g, g + 1})
                x[q] = std::clamp(x[q] + rng.uniform(-0.1, 0.1), o.space().lower[q], o.space().upper[q]);
        }
        xs.push_back(std::move(x));
    }
    return xs;
}

std::vector<Evaluation> evaluate(const TortuosityObjective& o, const std::vector<std::vector<double>>& xs,
                                 const EvaluationShortcuts& sc, int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    std::vector<const std::vector<double>*> ptrs;
    for (const auto& x : xs) ptrs.push_back(&x);
    return o.evaluate_batch(ptrs, sc, nullptr);
}

TEST(Racing, SurvivorsGetTheFullEvaluationAndTheOthersTheirFirstRounds) {
    const TortuosityObjective o(default_medium(), SimParams{}, test::robust_objective(6, 6), 3);
    const auto xs = candidates(o);
    EvaluationShortcuts full = Evaluator::fitness_only();
    const std::vector<Evaluation> ref = evaluate(o, xs, full, 2);
    // The first round: starts floor(j n / 4) of the n = 12, i.e. 0, 3, 6, 9 (middle and inlet).
    const std::vector<double>& x0 = o.start_xs();
    ASSERT_EQ(x0.size(), 12u);
    const std::vector<double> first{x0[0], x0[3], x0[6], x0[9]};
    // The threshold between the candidates' first-round values, so that some race out and some not.
    std::vector<double> firsts;
    for (const auto& x : xs) {
        Medium m = default_medium();
        for (std::size_t g = 0; g < m.grains.size(); ++g) {
            m.grains[g].x = x[2 * g];
            m.grains[g].y = x[2 * g + 1];
        }
        m.porosity = measured_porosity(m);
        firsts.push_back(o.score(m, simulate_droplets(m, SimParams{}, first)).value);
    }
    std::vector<double> sorted = firsts;
    std::sort(sorted.begin(), sorted.end());
    sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
    ASSERT_GE(sorted.size(), 2u) << "a threshold between two values";
    EvaluationShortcuts race = full;
    race.race_starts = 4;
    race.race_below = 0.5 * (sorted[(sorted.size() - 1) / 2] + sorted[(sorted.size() + 1) / 2]);
    const std::vector<Evaluation> got = evaluate(o, xs, race, 2);
    int raced = 0, kept = 0;
    for (std::size_t i = 0; i < xs.size(); ++i) {
        SCOPED_TRACE(i);
        if (ref[i].shortcut == "skipped") {  // decided before any droplet: racing changes nothing
            EXPECT_EQ(record_text(got[i]), record_text(ref[i]));
            continue;
        }
        if (got[i].shortcut == "stopped") {  // its stuck starts decided it in the first round
            EXPECT_FALSE(ref[i].feasible);
            continue;
        }
        if (firsts[i] < race.race_below) {
            ++raced;
            EXPECT_EQ(got[i].shortcut, "raced");
            EXPECT_EQ(got[i].status, "raced");
            EXPECT_FALSE(got[i].feasible);
            EXPECT_EQ(got[i].fitness, 0.0);
            EXPECT_EQ(std::memcmp(&got[i].value, &firsts[i], sizeof(double)), 0) << "the first round's value";
            EXPECT_LT(got[i].steps, ref[i].steps);
        } else {
            ++kept;
            EXPECT_EQ(record_text(got[i]), record_text(ref[i])) << "a full run's bits";
        }
    }
    EXPECT_GT(raced, 0);
    EXPECT_GT(kept, 0);
    // The same on one thread; and racing with every start in the first round is no racing.
    const std::vector<Evaluation> one = evaluate(o, xs, race, 1);
    for (std::size_t i = 0; i < xs.size(); ++i) EXPECT_EQ(record_text(one[i]), record_text(got[i])) << i;
    race.race_starts = 12;
    const std::vector<Evaluation> all = evaluate(o, xs, race, 2);
    for (std::size_t i = 0; i < xs.size(); ++i) EXPECT_EQ(record_text(all[i]), record_text(ref[i])) << i;
}

struct SearchRun {
    std::vector<EvalRecord> trace;
    std::optional<Improvement> best;
};

SearchRun ramp_search(int race, int threads, long evaluations, std::vector<EvalRecord> replay = {}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    SearchObjective space(default_medium(), SimParams{}, test::robust_objective(4, 4), 3);
    json settings = {{"batch", 4}, {"samples", 8}, {"elites", 1}, {"refine", 40}, {"race", race}};
    std::unique_ptr<Optimizer> opt = make_optimizer("ramp-search", settings);
    Budget budget;
    budget.max_evaluations = evaluations;
    Evaluator ev(space.objective(), budget);
    ev.set_replay(std::move(replay));
    SearchRun r;
    ev.set_sink([&](const EvalRecord& x) { r.trace.push_back(x); });
    ev.evaluate_start();
    opt->run(ev, 3);
    r.best = ev.best();
    return r;
}

std::vector<std::string> texts(const SearchRun& r) {
    std::vector<std::string> v;
    for (const EvalRecord& x : r.trace) {
        json j = record_to_json(x);
        j.erase("w");
        j.erase("c");
        v.push_back(j.dump());
    }
    return v;
}

TEST(Racing, TheRampSearchRacesItsRefinementOnlyWhenAsked) {
    const long budget = kCandidates == 8 ? 40 : 24;
    const SearchRun plain = ramp_search(0, 2, budget);
    const SearchRun race = ramp_search(2, 2, budget);
    ASSERT_EQ(plain.trace.size(), static_cast<std::size_t>(budget));
    ASSERT_EQ(race.trace.size(), static_cast<std::size_t>(budget));
    long raced = 0;
    const auto with = texts(race), without = texts(plain);
    for (std::size_t i = 0; i < race.trace.size(); ++i) {
        raced += race.trace[i].e.shortcut == "raced";
        // The samples (phase 1: the start and 8 samples) are not raced: the same as without.
        if (i <= 8) {
            EXPECT_EQ(with[i], without[i]) << i;
        }
    }
    EXPECT_GT(raced, 0);
    ASSERT_TRUE(race.best.has_value());
    EXPECT_TRUE(race.best->e.shortcut.empty()) << "a raced candidate is never the best";
    // The same on one thread, and resumed from the first half of its records.
    EXPECT_EQ(texts(ramp_search(2, 1, budget)), with);
    std::vector<EvalRecord> half(race.trace.begin(), race.trace.begin() + budget / 2);
    EXPECT_EQ(texts(ramp_search(2, 2, budget, half)), with);
}

TEST(Racing, SettingsOutOfRangeNameTheField) {
    for (const json& bad : {json{{"race", -1}}, json{{"race_margin", 1.0}}, json{{"race_margin", -0.1}}}) {
        try {
            make_optimizer("ramp-search", bad);
            ADD_FAILURE() << bad;
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(bad.begin().key()), std::string::npos) << e.what();
        }
    }
}

}  // namespace
}  // namespace droptort
