// pagmo2 optimizers behind the registry: every algorithm within its budget, determinism across
// thread counts, the initial population setting, and the traps (a flat population stopping
// CMA-ES, sigma0 as a fraction of the box, samples outside the box, simulated annealing's
// fixed evaluations per call, settings pagmo refuses). best.json replay is in the CLI test.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <mutex>

#include "cli_runner.hpp"
#include "core/input_error.hpp"
#include "core/media_generators.hpp"
#include "objectives/tortuosity_objective.hpp"
#include "search/evaluator.hpp"
#include "search/registry.hpp"
#include "search/pagmo_optimizer.hpp"
#include "test_helpers.hpp"

namespace droptort {
namespace {

// 12 grains, 24 coordinates, the fast single objective.
Medium small_medium() {
    MediumSpec spec;
    spec.grain_count = 12;
    spec.seed = 4;
    return generate_medium(spec);
}

// Wraps an objective, records every layout it is asked for (in call order when run on one
// thread) and optionally answers a constant: a perfectly flat landscape.
class Recording final : public Objective {
public:
    Recording(const Objective& inner, bool flat) : inner_(inner), flat_(flat) {}
    Evaluation evaluate(std::span<const double> layout) const override {
        {
            std::lock_guard<std::mutex> l(m_);
            seen_.emplace_back(layout.begin(), layout.end());
        }
        if (!flat_) return inner_.evaluate(layout);
        Evaluation e;
        e.value = e.fitness = 1.5;
        e.feasible = true;
        e.status = "ok";
        return e;
    }
    const SearchSpace& space() const override { return inner_.space(); }
    std::string name() const override { return inner_.name(); }
    nlohmann::json settings() const override { return inner_.settings(); }
    double constraint(std::span<const double> layout) const override { return inner_.constraint(layout); }
    const std::vector<std::vector<double>>& seen() const { return seen_; }

private:
    const Objective& inner_;
    bool flat_;
    mutable std::mutex m_;
    mutable std::vector<std::vector<double>> seen_;
};

struct PagmoRun {
    long count = 0;
    std::vector<EvalRecord> trace;
    std::optional<Improvement> best;
};

PagmoRun run_pagmo(const Objective& obj, const std::string& name, long evaluations, const nlohmann::json& settings = nlohmann::json::object(),
              std::uint64_t seed = 1) {
    Budget b;
    b.max_evaluations = evaluations;
    Evaluator ev(obj, b);
    PagmoRun r;
    ev.set_sink([&](const EvalRecord& rec) { r.trace.push_back(rec); });
    make_optimizer(name, settings)->run(ev, seed);
    r.count = ev.count();
    r.best = ev.best();
    return r;
}

TEST(Pagmo, EveryAlgorithmSpendsExactlyItsBudgetAndKeepsTheBest) {
    const TortuosityObjective obj(small_medium(), SimParams{}, test::single_objective(), 1);
    const auto names = optimizer_specs();
    int listed = 0;
    for (const OptimizerSpec& o : names) listed += o.name.rfind("pagmo:", 0) == 0;
    EXPECT_EQ(listed, static_cast<int>(pagmo_algorithms().size()));
    for (const char* required : {"cmaes", "xnes", "sade", "de", "de1220", "pso", "pso_gen", "sga", "simulated_annealing", "gaco", "bee_colony"})
        EXPECT_TRUE(std::any_of(pagmo_algorithms().begin(), pagmo_algorithms().end(),
                                [&](const PagmoAlgorithmInfo& a) { return a.name == required; })) << required;
    for (const PagmoAlgorithmInfo& a : pagmo_algorithms()) {
        const PagmoRun r = run_pagmo(obj, "pagmo:" + a.name, 70);
        EXPECT_EQ(r.count, 70) << a.name;
        ASSERT_EQ(r.trace.size(), 70u) << a.name;
        EXPECT_EQ(r.trace.front().hash, hash_candidate(obj.space().start)) << a.name << ": evaluation 1 is the start";
        double best = -INFINITY;
        for (std::size_t i = 0; i < r.trace.size(); ++i) {
            EXPECT_EQ(r.trace[i].index, static_cast<long>(i + 1));
            if (r.trace[i].e.feasible) best = std::max(best, r.trace[i].e.value);
        }
        ASSERT_TRUE(r.best) << a.name;
        EXPECT_EQ(r.best->e.value, best) << a.name << ": the evaluator's best is the best of the trace";
    }
}

TEST(Pagmo, SeedsGiveIdenticalResultsForOneAndTwoThreads) {
    const TortuosityObjective obj(small_medium(), SimParams{}, test::single_objective(), 1);
    std::vector<std::pair<std::string, nlohmann::json>> cases;
    for (const PagmoAlgorithmInfo& a : pagmo_algorithms()) cases.push_back({"pagmo:" + a.name, nlohmann::json::object()});
    cases.push_back({"pagmo:sade", {{"islands", 3}}});
    cases.push_back({"pagmo:cmaes", {{"init", "uniform"}, {"islands", 2}}});
    for (const auto& [name, settings] : cases) {
        PagmoRun one, two, other_seed;
        {
            tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
            one = run_pagmo(obj, name, 60, settings, 7);
        }
        {
            tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
            two = run_pagmo(obj, name, 60, settings, 7);
            other_seed = run_pagmo(obj, name, 60, settings, 8);
        }
        ASSERT_EQ(one.trace.size(), two.trace.size()) << name;
        bool differs = false;
        for (std::size_t i = 0; i < one.trace.size(); ++i) {
            EXPECT_EQ(one.trace[i].hash, two.trace[i].hash) << name << " evaluation " << i + 1;
            EXPECT_EQ(one.trace[i].e.value, two.trace[i].e.value) << name;
            differs |= one.trace[i].hash != other_seed.trace[i].hash;
        }
        EXPECT_TRUE(differs) << name << ": the seed must matter";
        ASSERT_TRUE(one.best && two.best);
        EXPECT_EQ(one.best->layout, two.best->layout) << name;
    }
}

TEST(Pagmo, FlatPopulationDoesNotEndTheRunAndEveryCandidateIsNew) {
    // All droplets stuck gives a flat population: pagmo's default tolerances (1e-6) would
    // stop CMA-ES, xNES and DE at generation 1. Ours default to 0, and a run that stops
    // anyway (explicit tolerances, or annealing's fixed count) restarts: the budget is spent
    // on distinct candidates, never by re-evaluating one point.
    const TortuosityObjective inner(small_medium(), SimParams{}, test::single_objective(), 1);
    const std::vector<std::pair<std::string, nlohmann::json>> cases = {
        {"pagmo:cmaes", {}}, {"pagmo:xnes", {}}, {"pagmo:de", {}}, {"pagmo:sade", {}},
        {"pagmo:cmaes", {{"ftol", 1e-6}, {"xtol", 1e-6}}}, {"pagmo:de", {{"ftol", 1e-6}}},
        {"pagmo:simulated_annealing", {{"n_T_adj", 1}}}};
    for (const auto& [name, settings] : cases) {
        const Recording flat(inner, true);
        const PagmoRun r = run_pagmo(flat, name, 150, settings.is_null() ? nlohmann::json::object() : settings);
        EXPECT_EQ(r.count, 150) << name << " " << settings;
        std::vector<std::uint64_t> hashes;
        for (const EvalRecord& rec : r.trace) hashes.push_back(rec.hash);
        std::sort(hashes.begin(), hashes.end());
        EXPECT_GE(std::unique(hashes.begin(), hashes.end()) - hashes.begin(), 140) << name << " " << settings;
    }
}

TEST(Pagmo, CmaesSigma0IsAFractionOfTheBoxWidth) {
    const TortuosityObjective inner(small_medium(), SimParams{}, test::single_objective(), 1);
    const SearchSpace& sp = inner.space();
    for (double sigma0 : {0.005, 0.05}) {
        const Recording flat(inner, true);
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
        // On a flat landscape pagmo takes the first individual, the start, as the mean: the
        // first generation is start + sigma0 * width * N(0, 1) per coordinate.
        run_pagmo(flat, "pagmo:cmaes", 32, {{"sigma0", sigma0}, {"population", 16}, {"force_bounds", 0}});
        ASSERT_EQ(flat.seen().size(), 32u);
        double sum2 = 0.0;
        int n = 0;
        for (std::size_t k = 16; k < 32; ++k)
            for (std::size_t c = 0; c < sp.size(); ++c) {
                const double d = (flat.seen()[k][c] - sp.start[c]) / (sp.upper[c] - sp.lower[c]);
                sum2 += d * d;
                ++n;
            }
        const double sd = std::sqrt(sum2 / n);  // 384 samples: within 10% of sigma0
        EXPECT_NEAR(sd, sigma0, 0.1 * sigma0) << sigma0;
    }
}

TEST(Pagmo, SamplesOutsideTheBoxAreClippedOrLeftToTheObjective) {
    const TortuosityObjective inner(small_medium(), SimParams{}, test::single_objective(), 1);
    const SearchSpace& sp = inner.space();
    auto outside = [&](const Recording& r) {
        int n = 0;
        for (const auto& x : r.seen())
            for (std::size_t c = 0; c < sp.size(); ++c) n += x[c] < sp.lower[c] || x[c] > sp.upper[c];
        return n;
    };
    const Recording clipped(inner, false), free(inner, false);
    const PagmoRun a = run_pagmo(clipped, "pagmo:cmaes", 60, {{"sigma0", 0.5}});
    const PagmoRun b = run_pagmo(free, "pagmo:cmaes", 60, {{"sigma0", 0.5}, {"force_bounds", 0}});
    EXPECT_EQ(outside(clipped), 0);
    EXPECT_GT(outside(free), 0);  // the trap is exercised...
    EXPECT_EQ(b.count, 60);       // ...and the objective (x wrapped, y reflected) copes
    for (const EvalRecord& rec : b.trace) EXPECT_TRUE(std::isfinite(rec.e.value));
    EXPECT_EQ(a.count, 60);
}

TEST(Pagmo, InitialPopulationIsTheStartPerturbedOrUniform) {
    const TortuosityObjective inner(small_medium(), SimParams{}, test::single_objective(), 1);
    const SearchSpace& sp = inner.space();
    auto max_dev = [&](const Recording& r, std::size_t from, std::size_t to) {
        double m = 0.0;
        for (std::size_t k = from; k < to; ++k)
            for (std::size_t c = 0; c < sp.size(); ++c)
                m = std::max(m, std::abs(r.seen()[k][c] - sp.start[c]) / (sp.upper[c] - sp.lower[c]));
        return m;
    };
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    const Recording near(inner, false), uniform(inner, false);
    run_pagmo(near, "pagmo:pso", 20, {{"population", 20}, {"init_spread", 0.01}});
    run_pagmo(uniform, "pagmo:pso", 21, {{"population", 20}, {"init", "uniform"}});
    ASSERT_EQ(near.seen().size(), 20u);
    EXPECT_EQ(near.seen()[0], sp.start);
    EXPECT_LE(max_dev(near, 1, 20), 0.01);
    EXPECT_GT(max_dev(near, 1, 20), 0.005);
    EXPECT_EQ(uniform.seen()[0], sp.start);  // evaluation 1 is always the start, for reference
    EXPECT_GT(max_dev(uniform, 1, 21), 0.5);
}

TEST(Pagmo, BadSettingsNameTheField) {
    auto field_of = [](const std::string& name, const nlohmann::json& s) {
        try {
            make_optimizer(name, s);
        } catch (const InputError& e) {
            return e.field();
        }
        return std::string("(accepted)");
    };
    EXPECT_EQ(field_of("pagmo:nope", nlohmann::json::object()), "optimizer");
    EXPECT_EQ(field_of("pagmo:cmaes", {{"sigma0", 2.0}}), "optimizer_settings.sigma0");
    EXPECT_EQ(field_of("pagmo:cmaes", {{"sigmaO", 0.1}}), "optimizer_settings.sigmaO");
    EXPECT_EQ(field_of("pagmo:cmaes", {{"population", 3}}), "optimizer_settings.population");
    EXPECT_EQ(field_of("pagmo:de", {{"variant", 2.5}}), "optimizer_settings.variant");
    EXPECT_EQ(field_of("pagmo:sga", {{"mutation", "cauchy"}}), "optimizer_settings.mutation");
    EXPECT_EQ(field_of("pagmo:pso", {{"init", "random"}}), "optimizer_settings.init");
    // A combination only pagmo knows is wrong: Tf above Ts.
    EXPECT_EQ(field_of("pagmo:simulated_annealing", {{"Ts", 0.01}, {"Tf", 0.1}}), "optimizer_settings");
    EXPECT_EQ(field_of("pagmo:gaco", {{"ker", 50}}), "optimizer_settings.ker");  // above the population
    EXPECT_EQ(field_of("pagmo:cmaes", {{"sigma0", 0.1}, {"islands", 2}}), "(accepted)");
}

class PagmoCli : public test::CliTest {};

TEST_F(PagmoCli, BestJsonOfAPagmoRunReplaysBitForBit) {
    ASSERT_EQ(run("generate --porosity 0.8 --seed 3 --out " + path("m.json")).code, 0);
    write("cfg.json", R"({"optimizer": "pagmo:sade", "optimizer_settings": {"population": 8}, "robustness": {"starts": 5}})");
    const test::CliRun s = run("search --quiet --medium " + path("m.json") + " --config " + path("cfg.json") +
                               " --evaluations 40 --starts 3 --inlet-starts 0 --out " + path("s"));
    ASSERT_EQ(s.code, 0) << s.err;
    const auto best = nlohmann::json::parse(slurp(path("s/best.json")));
    EXPECT_EQ(best["optimizer"]["name"], "pagmo:sade");
    EXPECT_EQ(best["optimizer"]["settings"]["population"], 8);
    EXPECT_EQ(best["evaluations"], 40);
    const test::CliRun r = run("simulate --medium " + path("s/best.json") + " --replay");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.out.find("DIFFERENT"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("identical"), std::string::npos) << r.out;
}

TEST_F(PagmoCli, KilledRunsResumeToTheUninterruptedResult) {
    // Islands checkpoint from their own threads; pso_gen evaluates generations as batches.
    ASSERT_EQ(run("generate --porosity 0.8 --seed 3 --out " + path("m.json")).code, 0);
    for (const char* settings : {R"("pagmo:cmaes", "optimizer_settings": {"islands": 2})",
                                 R"("pagmo:pso_gen", "optimizer_settings": {})"}) {
        write("cfg.json", std::string(R"({"optimizer": )") + settings +
                              R"(, "objective": {"kind": "single"}, "budget": {"evaluations": 300}, "robustness": {"starts": 5}})");
        const std::string opts = "search --quiet --medium " + path("m.json") + " --config " + path("cfg.json") + " --out ";
        ASSERT_EQ(run(opts + path("full")).code, 0) << slurp(path("stderr"));
        const std::string ckpt = path("k/checkpoint.jsonl");
        const test::CliRun killed = run_and_signal_when(opts + path("k"), [&] { return lines_in(ckpt) >= 120; }, SIGKILL);
        ASSERT_EQ(killed.code, 128 + SIGKILL) << settings;
        ASSERT_FALSE(std::filesystem::exists(path("k/best.json"))) << "finished before the kill";
        const test::CliRun r = run("search --quiet --out " + path("k") + " --resume");
        ASSERT_EQ(r.code, 0) << r.err;
        const auto a = nlohmann::json::parse(slurp(path("full/best.json")));
        const auto b = nlohmann::json::parse(slurp(path("k/best.json")));
        EXPECT_EQ(a["value"], b["value"]) << settings;
        EXPECT_EQ(a["best_evaluation"], b["best_evaluation"]) << settings;
        EXPECT_EQ(a["medium"], b["medium"]) << settings;
        std::filesystem::remove_all(path("full"));
        std::filesystem::remove_all(path("k"));
    }
}

}  // namespace
}  // namespace droptort
