// The structure-finding searches (issue 12): path-guided local search, MAP-Elites, the
// constructive beam search, the ramp search, and the chain encoding under NLopt and pagmo. Each spends exactly its budget, is deterministic for 1
// and 2 threads, resumes after SIGKILL to the uninterrupted result, exports a best.json that
// replays bit for bit, and improves the held-out T of a small medium.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <set>

#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "core/input_error.hpp"
#include "core/media_generators.hpp"
#include "core/union_area.hpp"
#include "objectives/chain_encoding.hpp"
#include "search/path_guided.hpp"

namespace droptort {
namespace {

using nlohmann::json;
using test::CliRun;
namespace fs = std::filesystem;

// The sanitizer suite runs every test below with a third of the budgets and of the held-out
// starts (the same code paths, at about a tenth of the speed).
#ifdef DROPTORT_SANITIZED
constexpr long kShrink = 3;
#else
constexpr long kShrink = 1;
#endif

// Each method as a search config (settings small enough for a 28-grain medium and short runs).
struct Method {
    std::string name, config;
};
const std::vector<Method>& methods() {
    static const std::vector<Method> m = {
        {"path-guided", R"("optimizer": "path-guided", "optimizer_settings": {"batch": 3})"},
        {"map-elites", R"("optimizer": "map-elites", "optimizer_settings": {"batch": 3, "bins": 5})"},
        {"beam", R"("optimizer": "beam", "optimizer_settings": {"beam": 2, "children": 3, "batch": 3})"},
        // 12 samples, 2 elites refined with 9 evaluations each, then the polish: all three phases.
        {"ramp-search", R"("optimizer": "ramp-search", "optimizer_settings": {"batch": 3, "samples": 12, "elites": 2, "refine": 9})"},
        {"chains-cmaes", R"("optimizer": "pagmo:cmaes", "optimizer_settings": {"population": 6, "sigma0": 0.2},
                            "encoding": {"kind": "chains", "chains": 2})"},
        {"chains-sbplx", R"("optimizer": "nlopt:LN_SBPLX", "encoding": {"kind": "chains", "chains": 2})"},
    };
    return m;
}

class StructureSearch : public test::CliTest {
protected:
    void SetUp() override {
        CliTest::SetUp();
        ASSERT_EQ(run("generate --porosity 0.8 --seed 2 --out " + path("m.json")).code, 0);
    }
    // A config file for method m with a budget and a small held-out report.
    std::string config(const Method& m, long evaluations, const std::string& extra = "") const {
        const std::string file = m.name + "-" + std::to_string(evaluations) + ".json";
        write(file, "{" + m.config + R"(, "objective": {"starts": 4, "inlet_starts": 0}, "robustness": {"starts": )" + std::to_string(10 / kShrink) +
                          R"(}, "budget": {"evaluations": )" + std::to_string(evaluations) + "}" + extra + "}");
        return path(file);
    }
    std::string search(const std::string& out, const std::string& cfg, const std::string& extra = "") const {
        return "search --quiet --medium " + path("m.json") + " --config " + cfg + " --out " + path(out) + " " + extra;
    }
    // The same over another medium of the test's folder, on 'threads' threads.
    std::string search_on(const std::string& medium, const std::string& out, const std::string& cfg,
                          const std::string& threads) const {
        return "search --quiet --medium " + path(medium) + " --config " + cfg + " --out " + path(out) + " --threads " +
               threads;
    }
    // trace.csv without its wall-clock column.
    std::vector<std::string> trace(const std::string& out) const {
        std::vector<std::string> rows;
        std::istringstream in(slurp(path(out + "/trace.csv")));
        std::string line;
        while (std::getline(in, line)) {
            const auto a = line.find(','), b = line.find(',', line.find(',', a + 1) + 1);
            rows.push_back(a == std::string::npos ? line : line.substr(0, line.find(',', a + 1)) + line.substr(b));
        }
        return rows;
    }
    json best(const std::string& out) const { return json::parse(slurp(path(out + "/best.json"))); }
};

TEST_F(StructureSearch, EachMethodSpendsExactlyItsBudgetOnOneOrTwoThreads) {
    for (const Method& m : methods()) {
        SCOPED_TRACE(m.name);
        const long budget = 40 / kShrink;
        const std::string cfg = config(m, budget);
        ASSERT_EQ(run(search(m.name + "1", cfg, "--threads 1")).code, 0) << slurp(path("stderr"));
        ASSERT_EQ(run(search(m.name + "2", cfg, "--threads 2")).code, 0) << slurp(path("stderr"));
        const json b = best(m.name + "1");
        EXPECT_EQ(b["evaluations"].get<long>(), budget);
        EXPECT_EQ(b["stop_reason"], "evaluations");
        const auto t1 = trace(m.name + "1");
        EXPECT_EQ(static_cast<long>(t1.size()), budget + 1);  // header + the evaluations
        EXPECT_EQ(t1, trace(m.name + "2"));
        EXPECT_EQ(b["value"], best(m.name + "2")["value"]);
        EXPECT_EQ(b["medium"], best(m.name + "2")["medium"]);
        // The exported layout is the decoded grain layout: the medium's grains, radii unchanged.
        const json start = json::parse(slurp(path("m.json")));
        ASSERT_EQ(b["medium"]["grains"].size(), start["grains"].size());
        for (std::size_t i = 0; i < start["grains"].size(); ++i)
            EXPECT_EQ(b["medium"]["grains"][i]["r"], start["grains"][i]["r"]);
    }
}

TEST_F(StructureSearch, EachMethodRunsOnEveryKindOfMedium) {
    // Non-overlapping polydisperse grains between side walls, and fine grains (r = 0.02).
    ASSERT_EQ(run("generate --porosity 0.8 --radius 0.03 --radius-max 0.06 --non-overlapping --walls --seed 3 --out " +
                  path("poly.json")).code, 0);
    ASSERT_EQ(run("generate --porosity 0.85 --radius 0.02 --seed 4 --out " + path("fine.json")).code, 0);
    for (const char* medium : {"poly.json", "fine.json"}) {
        const json start = json::parse(slurp(path(medium)));
        for (const Method& m : methods()) {
            SCOPED_TRACE(m.name + " on " + medium);
            const std::string out = m.name + "-" + medium;
            const CliRun r =
                run("search --quiet --medium " + path(medium) + " --config " + config(m, 20 / kShrink) + " --out " + path(out));
            ASSERT_EQ(r.code, 0) << r.err;
            const json b = best(out);
            EXPECT_EQ(b["evaluations"].get<long>(), 20 / kShrink);
            ASSERT_EQ(b["medium"]["grains"].size(), start["grains"].size());
            EXPECT_EQ(b["medium"]["domain"], start["domain"]);
            for (std::size_t i = 0; i < start["grains"].size(); ++i) {
                EXPECT_EQ(b["medium"]["grains"][i]["r"], start["grains"][i]["r"]);
                const double x = b["medium"]["grains"][i]["x"].get<double>(), y = b["medium"]["grains"][i]["y"].get<double>();
                EXPECT_TRUE(x >= 0.0 && x <= 1.0 && y >= 0.0 && y <= 1.0) << i;
            }
        }
    }
}

TEST_F(StructureSearch, BestJsonReplaysBitForBit) {
    for (const Method& m : methods()) {
        SCOPED_TRACE(m.name);
        ASSERT_EQ(run(search(m.name, config(m, 30 / kShrink))).code, 0) << slurp(path("stderr"));
        const CliRun r = run("simulate --medium " + path(m.name + "/best.json") + " --replay");
        EXPECT_EQ(r.code, 0) << r.err;
        EXPECT_EQ(r.out.find("DIFFERENT"), std::string::npos) << r.out;
        EXPECT_NE(r.out.find("identical"), std::string::npos) << r.out;
    }
}

TEST_F(StructureSearch, KilledRunsResumeToTheUninterruptedResult) {
    for (const Method& m : methods()) {
#ifdef DROPTORT_SANITIZED
        // Under the sanitizers the default method and an encoded pagmo one: a resume replays the
        // checkpoint through the same evaluator for every method, and every method's own code
        // runs under them in the tests above.
        if (m.name != "ramp-search" && m.name != "chains-cmaes") continue;
#endif
        SCOPED_TRACE(m.name);
        const long budget = 80 / kShrink;
        const std::string cfg = config(m, budget);
        ASSERT_EQ(run(search(m.name + "-full", cfg)).code, 0) << slurp(path("stderr"));
        const std::string out = m.name + "-kill", ckpt = path(out + "/checkpoint.jsonl");
        // Killed once half the evaluations are checkpointed (header line + records).
        const CliRun killed =
            run_and_signal_when(search(out, cfg), [&] { return lines_in(ckpt) >= budget / 2 + 1; }, SIGKILL);
        ASSERT_EQ(killed.code, 128 + SIGKILL);
        ASSERT_FALSE(fs::exists(path(out + "/best.json"))) << "the run finished before the kill";
        ASSERT_EQ(run("search --quiet --out " + path(out) + " --resume").code, 0) << slurp(path("stderr"));
        EXPECT_EQ(best(out)["value"], best(m.name + "-full")["value"]);
        EXPECT_EQ(best(out)["medium"], best(m.name + "-full")["medium"]);
        EXPECT_EQ(trace(out), trace(m.name + "-full"));
    }
}

// Held-out mean T at eps = 1e-3 (stuck starts as 0) of a best.json.
double held_out(const json& b) {
    for (const json& l : b["robustness"])
        if (l["epsilon"] == 1e-3) return l["mean"].get<double>();
    return NAN;
}

TEST_F(StructureSearch, PathGuidedMapElitesBeamAndRampSearchImproveTheHeldOutTOfASmallMedium) {
    // Budgets stated: 160 evaluations of 4 starts for the path-guided search, 240 for MAP-Elites
    // (its parents spread over the archive), 360 for the beam search (one construction of about
    // 170 evaluations, then its polish), 200 for the ramp search (60 samples, 2 x 30 refining,
    // then its polish). The start layout's own held-out report is the bar (a
    // 1-evaluation search exports the start). Over seeds 1 ... 5 the median held-out T of each
    // method's best must beat it, and at least 3 of the 5 must (the dynamics are chaotic and
    // the held-out report has 10 starts, so single runs may land below).
#ifdef DROPTORT_SANITIZED
    GTEST_SKIP() << "20 searches: measured in the release suite (the sanitizer suite covers the same code above)";
#endif
    const Method start_only = {"start", R"("optimizer": "random-search")"};
    ASSERT_EQ(run(search("start", config(start_only, 1))).code, 0);
    const double bar = held_out(best("start"));
    ASSERT_TRUE(std::isfinite(bar));
    const std::vector<std::pair<Method, long>> runs = {
        {methods()[0], 160},
        {methods()[1], 240},
        {{"beam", R"("optimizer": "beam", "optimizer_settings": {"beam": 2, "children": 3, "constructions": 1, "batch": 3})"},
         360},
        {{"ramp-search", R"("optimizer": "ramp-search", "optimizer_settings": {"batch": 3, "samples": 60, "elites": 2, "refine": 30})"},
         200}};
    for (const auto& [m, budget] : runs) {
        SCOPED_TRACE(m.name);
        std::vector<double> h;
        for (int seed = 1; seed <= 5; ++seed) {
            const std::string out = m.name + "-s" + std::to_string(seed);
            ASSERT_EQ(run(search(out, config(m, budget), "--seed " + std::to_string(seed) + " --threads 1")).code, 0);
            h.push_back(held_out(best(out)));
        }
        const long better = std::count_if(h.begin(), h.end(), [&](double v) { return v > bar; });
        std::vector<double> sorted = h;
        std::sort(sorted.begin(), sorted.end());
        EXPECT_GE(better, 3) << "start " << bar;
        EXPECT_GT(sorted[2], bar) << "median of 5; start " << bar;
    }
}

// The ramp search with phases small enough for 24 evaluations and one sample share set.
Method ramp_search_with(const std::string& share_name, double share) {
    return Method{"ramps-" + share_name + std::to_string(static_cast<int>(share * 10)),
                  R"("optimizer": "ramp-search", "optimizer_settings": {"batch": 3, "samples": 12, "elites": 2, "refine": 6, ")" +
                      share_name + R"(": )" + std::to_string(share) + "}"};
}

TEST_F(StructureSearch, RampSearchSamplesSwitchbacksOnlyBetweenWalls) {
    const auto ramps = [](double share) { return ramp_search_with("switchbacks", share); };
    const long budget = 24 / kShrink;  // 8 under the sanitizers: samples only
    // Periodic sides: the share changes nothing.
    ASSERT_EQ(run(search("p0", config(ramps(0.0), budget))).code, 0);
    ASSERT_EQ(run(search("p5", config(ramps(0.5), budget))).code, 0);
    EXPECT_EQ(trace("p0"), trace("p5"));
    // Side walls: half the samples are switchbacks, the same on 1 and 2 threads.
    ASSERT_EQ(run("generate --porosity 0.8 --walls --seed 2 --out " + path("w.json")).code, 0);
    const auto walls = [&](const std::string& out, double share, const std::string& threads) {
        return search_on("w.json", out, config(ramps(share), budget), threads);
    };
    ASSERT_EQ(run(walls("w0", 0.0, "2")).code, 0);
    ASSERT_EQ(run(walls("w5", 0.5, "1")).code, 0);
    ASSERT_EQ(run(walls("w5b", 0.5, "2")).code, 0);
    EXPECT_NE(trace("w0"), trace("w5"));
    EXPECT_EQ(trace("w5"), trace("w5b"));
    EXPECT_EQ(best("w5")["medium"], best("w5b")["medium"]);
}

TEST_F(StructureSearch, RampSearchSamplesThickRampsOnlyWhereOneRowWindsTooTightly) {
    const auto ramps = [](double share) { return ramp_search_with("thick", share); };
    const long budget = 24 / kShrink;
    // Porosity 0.8: one row of the grains winds with channels 2.7 grains wide; the share
    // changes nothing.
    ASSERT_EQ(run(search("p0", config(ramps(0.0), budget))).code, 0);
    ASSERT_EQ(run(search("p5", config(ramps(0.5), budget))).code, 0);
    EXPECT_EQ(trace("p0"), trace("p5"));
    // Porosity 0.6: under 1 grain wide; half the samples are thick ramps, the same on 1 and 2
    // threads. (Seed 1: its start layout is feasible, so that every run, however short, has a best.)
    ASSERT_EQ(run("generate --porosity 0.6 --seed 1 --out " + path("d.json")).code, 0);
    const auto dense = [&](const std::string& out, double share, const std::string& threads) {
        return search_on("d.json", out, config(ramps(share), budget), threads);
    };
    ASSERT_EQ(run(dense("d0", 0.0, "2")).code, 0);
    ASSERT_EQ(run(dense("d5", 0.5, "1")).code, 0);
    ASSERT_EQ(run(dense("d5b", 0.5, "2")).code, 0);
    EXPECT_NE(trace("d0"), trace("d5"));
    EXPECT_EQ(trace("d5"), trace("d5b"));
    EXPECT_EQ(best("d5")["medium"], best("d5b")["medium"]);
    // Between walls at that porosity the switchbacks are thick: the same on 1 and 2 threads.
    ASSERT_EQ(run("generate --porosity 0.6 --walls --seed 1 --out " + path("dw.json")).code, 0);
    ASSERT_EQ(run(search_on("dw.json", "w1", config(ramps(0.0), budget), "1")).code, 0);
    ASSERT_EQ(run(search_on("dw.json", "w2", config(ramps(0.0), budget), "2")).code, 0);
    EXPECT_EQ(trace("w1"), trace("w2"));
    // ... all of them, whatever the share.
    ASSERT_EQ(run(search_on("dw.json", "w5", config(ramps(0.5), budget), "1")).code, 0);
    EXPECT_EQ(trace("w1"), trace("w5"));
}

TEST_F(StructureSearch, RampSearchSamplesAShareOfThickSwitchbacksWhereOneRowFits) {
    // Porosity 0.8 between walls: one row of the grains would zigzag with channels wide enough,
    // yet each leg's opening and slope can still leave none a droplet passes; a share `thick` of
    // the switchbacks are thick ones, the same on 1 and 2 threads.
    const auto ramps = [](double share) { return ramp_search_with("thick", share); };
    const long budget = 24 / kShrink;
    ASSERT_EQ(run("generate --porosity 0.8 --walls --seed 2 --out " + path("w.json")).code, 0);
    const auto walls = [&](const std::string& out, double share, const std::string& threads) {
        return search_on("w.json", out, config(ramps(share), budget), threads);
    };
    ASSERT_EQ(run(walls("t0", 0.0, "2")).code, 0);
    ASSERT_EQ(run(walls("t1", 1.0, "2")).code, 0);
    ASSERT_EQ(run(walls("t5", 0.5, "1")).code, 0);
    ASSERT_EQ(run(walls("t5b", 0.5, "2")).code, 0);
    EXPECT_NE(trace("t0"), trace("t1"));
    EXPECT_NE(trace("t0"), trace("t5"));
    EXPECT_EQ(trace("t5"), trace("t5b"));
}

TEST_F(StructureSearch, MapElitesExportsItsArchive) {
    const Method& m = methods()[1];
    ASSERT_EQ(run(search("me", config(m, 80))).code, 0) << slurp(path("stderr"));
    const json a = json::parse(slurp(path("me/archive.json")));
    EXPECT_EQ(a["schema"], "droptort.archive/1");
    ASSERT_EQ(a["axes"].size(), 2u);
    EXPECT_EQ(a["axes"][0]["name"], "touched");
    EXPECT_EQ(a["axes"][1]["name"], "porosity");
    ASSERT_GE(a["elites"].size(), 2u);  // the start and at least one other cell
    std::set<int> cells;
    double top = -1e300;
    for (const json& e : a["elites"]) {
        EXPECT_TRUE(cells.insert(e["cell"].get<int>()).second) << "one elite per cell";
        EXPECT_LT(e["cell"].get<int>(), 25);
        EXPECT_EQ(e["medium"]["schema"], "droptort.medium/1");
        // The descriptors are the elite's own: its porosity axis value is its medium's.
        EXPECT_NEAR(e["porosity"].get<double>(), e["medium"]["porosity"].get<double>(), 1e-12);
        top = std::max(top, e["value"].get<double>());
    }
    // The best feasible layout always holds its cell: the archive's top is the search's best.
    EXPECT_EQ(top, best("me")["value"].get<double>());
    EXPECT_EQ(a["elites"][a["best"].get<std::size_t>()]["value"].get<double>(), top);
    EXPECT_TRUE(fs::exists(path("me/archive.png")));
}

TEST_F(StructureSearch, BadSettingsNameTheField) {
    write("r.json", R"({"optimizer": "path-guided", "optimizer_settings": {"relocate": 2}})");
    expect_one_line_error(run(search("x", path("r.json"))), "optimizer_settings.relocate: must be in [0, 1]");
    write("b.json", R"({"optimizer": "map-elites", "optimizer_settings": {"bins": 0}})");
    expect_one_line_error(run(search("x", path("b.json"))), "optimizer_settings.bins: must be");
    write("s.json", R"({"optimizer": "ramp-search", "optimizer_settings": {"max_ramps": 0}})");
    expect_one_line_error(run(search("x", path("s.json"))), "optimizer_settings.max_ramps: must be an integer in [1, 64]");
    write("t.json", R"({"optimizer": "ramp-search", "optimizer_settings": {"ramp_step": 2}})");
    expect_one_line_error(run(search("x", path("t.json"))), "optimizer_settings.ramp_step: must be in (0, 1]");
    write("w.json", R"({"optimizer": "ramp-search", "optimizer_settings": {"switchbacks": 1.5}})");
    expect_one_line_error(run(search("x", path("w.json"))), "optimizer_settings.switchbacks: must be in [0, 1]");
    write("h.json", R"({"optimizer": "ramp-search", "optimizer_settings": {"thick": -0.5}})");
    expect_one_line_error(run(search("x", path("h.json"))), "optimizer_settings.thick: must be in [0, 1]");
    write("e.json", R"({"encoding": {"kind": "spiral"}})");
    expect_one_line_error(run(search("x", path("e.json"))), "encoding.kind: must be \"none\", \"chains\" or \"ramps\"");
    write("c.json", R"({"encoding": {"kind": "chains", "chains": 500}})");
    expect_one_line_error(run(search("x", path("c.json"))), "encoding.chains: must be");
    write("k.json", R"({"encoding": {"kind": "chains", "links": 2}})");
    expect_one_line_error(run(search("x", path("k.json"))), "encoding.links");
    write("x.json", R"({"encoding": {"kind": "chains"}, "restrict": {"distance": 0.1}})");
    expect_one_line_error(run(search("x", path("x.json"))), "encoding: cannot be combined");
    EXPECT_FALSE(fs::exists(path("x/best.json")));
}

TEST(PathGuided, RelocationGoesUnderThePathAheadOfTheMotion) {
    PathGuidedSettings s;
    s.droplet_radius = 0.04;
    s.ahead = 1.0;
    std::vector<double> x = {0.0, 0.0, 0.9, 0.9};
    // Rolling along +x at y = 0.5: the grain goes below the path (u4 = 0: half the reach deep,
    // u3 = 0.5: half the reach ahead), its other coordinates untouched.
    const std::vector<std::vector<PathPoint>> rolling = {{{0.0, 0.2, 0.5}, {0.1, 0.3, 0.5}}};
    ASSERT_TRUE(relocate_under_path(x, 0, 1, 0.05, rolling, 1.0, s, 0.0, 0.0, 0.5, 0.0));
    EXPECT_NEAR(x[0], 0.2 + 0.5 * 0.09, 1e-12);
    EXPECT_NEAR(x[1], 0.5 - 0.5 * 0.09, 1e-12);
    EXPECT_EQ(x[2], 0.9);
    EXPECT_EQ(x[3], 0.9);
    // Falling: beside and below, to the side u2 picks.
    const std::vector<std::vector<PathPoint>> falling = {{{0.0, 0.5, 0.6}, {0.1, 0.5, 0.4}}};
    ASSERT_TRUE(relocate_under_path(x, 0, 1, 0.05, falling, 1.0, s, 0.0, 0.2, 0.0, 1.0));
    EXPECT_NEAR(std::abs(x[0] - 0.5), 0.09, 1e-12);
    EXPECT_NEAR(x[1], 0.6, 1e-12);
    // A run of one point (no motion to read) counts as falling; no point inside: no move.
    const std::vector<std::vector<PathPoint>> one = {{{0.0, 0.3, 0.7}}};
    ASSERT_TRUE(relocate_under_path(x, 0, 1, 0.05, one, 1.0, s, 0.0, 0.9, 1.0, 1.0));
    EXPECT_NEAR(x[1], 0.7 - 0.09, 1e-12);
    const std::vector<std::vector<PathPoint>> above = {{{0.0, 0.3, 1.5}, {0.1, 0.3, 1.2}}};
    EXPECT_FALSE(relocate_under_path(x, 0, 1, 0.05, above, 1.0, s, 0.0, 0.0, 0.0, 0.0));
}

Medium two_radii_medium(bool periodic) {
    Medium m;
    m.domain.periodic_x = periodic;
    for (int i = 0; i < 10; ++i) m.grains.push_back({0.5, 0.5, i % 2 ? 0.03 : 0.05});
    return m;
}

TEST(ChainEncoding, DecodesChainsOfTheGivenGrains) {
    const Medium m = two_radii_medium(true);
    // Two chains, weights 0.75 and 0.75: the sum is above 1, so they take 5 grains each.
    const std::vector<double> p = {0.1, 0.9, 0.0, 1.0, 0.0, 0.75,    // along +x, touching
                                   0.5, 0.5, -1.5707963267948966, 0.5, 0.0, 0.75};  // straight down, overlapping
    const std::vector<double> x = decode_chains(m, 2, p);
    ASSERT_EQ(x.size(), 20u);
    EXPECT_DOUBLE_EQ(x[0], 0.1);
    EXPECT_DOUBLE_EQ(x[1], 0.9);
    double cx = 0.1;
    for (int g = 1; g < 5; ++g) {
        cx += m.grains[g - 1].r + m.grains[g].r;  // spacing 1: touching
        const double wrapped = cx - std::floor(cx);
        EXPECT_NEAR(x[2 * g], wrapped, 1e-12) << g;  // periodic x wraps
        EXPECT_NEAR(x[2 * g + 1], 0.9, 1e-12) << g;
    }
    EXPECT_DOUBLE_EQ(x[10], 0.5);  // chain 2 starts at its own (x, y)
    EXPECT_NEAR(x[13], 0.5 - 0.5 * (m.grains[5].r + m.grains[6].r), 1e-12);
    EXPECT_NEAR(x[12], 0.5, 1e-12);
    // Weights 0.375 and 0.125: shares 3.75 and 1.25 -> 4 and 1 (largest remainder), and the
    // other 5 grains stay where the medium has them.
    std::vector<double> q = p;
    q[5] = 0.375;
    q[11] = 0.125;
    const std::vector<double> e = decode_chains(m, 2, q);
    EXPECT_DOUBLE_EQ(e[8], 0.5);  // 4 grains in chain 1, then chain 2's one grain
    EXPECT_DOUBLE_EQ(e[9], 0.5);
    for (int g = 5; g < 10; ++g) {  // grains no chain takes keep the given medium's place
        EXPECT_EQ(e[2 * g], m.grains[g].x) << g;
        EXPECT_EQ(e[2 * g + 1], m.grains[g].y) << g;
    }
    // All weights 0: the given medium itself.
    q[5] = q[11] = 0.0;
    const std::vector<double> z = decode_chains(m, 2, q);
    for (int g = 0; g < 10; ++g) EXPECT_EQ(z[2 * g], m.grains[g].x);
}

TEST(ChainEncoding, ReflectsAtWallsAndAtTheBottom) {
    const Medium m = two_radii_medium(false);
    // One chain along +x from x = 0.9 with spacing 1.5: it reaches the wall and comes back.
    const std::vector<double> p = {0.9, 0.02, -0.3, 1.5, 0.0, 1.0};
    const std::vector<double> x = decode_chains(m, 1, p);
    for (int g = 0; g < 10; ++g) {
        EXPECT_GE(x[2 * g], 0.0);
        EXPECT_LE(x[2 * g], 1.0);
        EXPECT_GE(x[2 * g + 1], 0.0);  // reflected at y = 0
        EXPECT_LE(x[2 * g + 1], 1.0);
    }
    EXPECT_LT(x[2 * 9], 0.9);  // came back from the wall
}

TEST(ChainEncoding, StartPointIsDrawnInTheBoxFromTheSeed) {
    const Medium m = two_radii_medium(true);
    struct Flat final : Objective {
        SearchSpace s;
        Evaluation evaluate(std::span<const double>) const override { return {}; }
        const SearchSpace& space() const override { return s; }
        std::string name() const override { return "flat"; }
        nlohmann::json settings() const override { return json::object(); }
        double constraint(std::span<const double>) const override { return 0.0; }
    } flat;
    EncodingSettings s;
    s.kind = "chains";
    s.chains = 3;
    const EncodedObjective a(flat, m, s, 1), b(flat, m, s, 1), c(flat, m, s, 2);
    ASSERT_EQ(a.space().size(), 18u);
    EXPECT_EQ(a.space().start, b.space().start);
    EXPECT_NE(a.space().start, c.space().start);
    for (std::size_t k = 0; k < 18; ++k) {
        EXPECT_GE(a.space().start[k], a.space().lower[k]);
        EXPECT_LE(a.space().start[k], a.space().upper[k]);
    }
    s.chains = 11;  // more chains than grains
    EXPECT_THROW(EncodedObjective(flat, m, s, 1), InputError);
    s.kind = "ramps";
    s.chains = 2;
    const EncodedObjective r(flat, m, s, 1);
    ASSERT_EQ(r.space().size(), 10u);  // five parameters per ramp
    for (std::size_t k = 0; k < 10; ++k) {
        EXPECT_GE(r.space().start[k], r.space().lower[k]);
        EXPECT_LE(r.space().start[k], r.space().upper[k]);
    }
    EXPECT_EQ(r.space().upper[2], 0.0);  // downhill only
    EXPECT_EQ(r.space().start[4], 0.0);  // weights 0: the given medium
}

// 20 grains of r = 0.05 in a 1 x 1 periodic box, heavily overlapping (a few clumps), so that
// a ramp of touching grains covers more than they do.
Medium clumped_medium() {
    Medium m;
    for (int i = 0; i < 20; ++i) m.grains.push_back({0.2 + 0.15 * (i % 4), 0.3 + 0.01 * (i / 4), 0.05});
    return m;
}

TEST(RampEncoding, RepairsThePorosityByHidingTheRampsTailUnderItsHead) {
    Medium m = clumped_medium();
    const double phi0 = measured_porosity(m);
    // One ramp, every grain, touching grains 0.2 rad below the horizontal from (0.1, 0.9).
    const std::vector<double> p = {0.1, 0.9, -0.2, 1.0, 1.0};
    const std::vector<double> x = decode_ramps(m, 1, p, phi0);
    Medium d = m;
    for (std::size_t g = 0; g < m.grains.size(); ++g) d.grains[g] = {x[2 * g], x[2 * g + 1], 0.05};
    EXPECT_GE(measured_porosity(d), phi0);
    // The visible grains follow the ramp; the hidden ones, at its end, sit on its first grain.
    std::size_t visible = 1;
    while (visible < m.grains.size() && !(x[2 * visible] == x[0] && x[2 * visible + 1] == x[1])) ++visible;
    ASSERT_GT(visible, 2u);
    ASSERT_LT(visible, m.grains.size()) << "nothing hidden: the test medium covers too little";
    for (std::size_t g = 1; g < visible; ++g) {
        const double cx = 0.1 + 0.1 * static_cast<double>(g) * std::cos(-0.2);
        EXPECT_NEAR(x[2 * g], cx - std::floor(cx), 1e-12) << g;
        EXPECT_NEAR(x[2 * g + 1], 0.9 + 0.1 * static_cast<double>(g) * std::sin(-0.2), 1e-12) << g;
    }
    for (std::size_t g = visible; g < m.grains.size(); ++g) {
        EXPECT_EQ(x[2 * g], x[0]) << g;
        EXPECT_EQ(x[2 * g + 1], x[1]) << g;
    }
    // Minimal: with one grain fewer hidden the layout would cover more than the given medium.
    const double cx = 0.1 + 0.1 * static_cast<double>(visible) * std::cos(-0.2);
    d.grains[visible] = {cx - std::floor(cx), 0.9 + 0.1 * static_cast<double>(visible) * std::sin(-0.2), 0.05};
    EXPECT_LT(measured_porosity(d), phi0);
    // Weights 0: the given medium itself; a floor of 0 hides nothing.
    const std::vector<double> none = {0.1, 0.9, -0.2, 1.0, 0.0};
    const std::vector<double> z = decode_ramps(m, 1, none, phi0);
    for (std::size_t g = 0; g < m.grains.size(); ++g) EXPECT_EQ(z[2 * g], m.grains[g].x);
    const std::vector<double> all = decode_ramps(m, 1, p, 0.0);
    for (std::size_t g = 1; g < m.grains.size(); ++g) EXPECT_FALSE(all[2 * g] == all[0] && all[2 * g + 1] == all[1]) << g;
}

TEST(RampEncoding, UnequalGrainsHaveTheirTopsOnTheRampsLine) {
    // Radii 0.03 to 0.07 in turn: centres on one line would leave a dip at every small grain.
    Medium m;
    const double radii[] = {0.07, 0.03, 0.05, 0.04, 0.06};
    for (int i = 0; i < 10; ++i) m.grains.push_back({0.5, 0.5, radii[i % 5]});
    const std::vector<double> p = {0.1, 0.8, -0.2, 1.0, 1.0};
    const std::vector<double> x = decode_ramps(m, 1, p, 0.0);
    // The tops y + r on the line through the first grain's top, 0.2 rad downhill (x unwrapped).
    double along = 0.0;
    for (std::size_t g = 0; g < 10; ++g) {
        if (g > 0) along += m.grains[g - 1].r + m.grains[g].r;
        EXPECT_NEAR(x[2 * g + 1] + m.grains[g].r, 0.8 + 0.07 + along * std::sin(-0.2), 1e-12) << g;
        const double cx = 0.1 + along * std::cos(-0.2);
        EXPECT_NEAR(x[2 * g], cx - std::floor(cx), 1e-12) << g;
    }
    // Between walls the switchbacks' legs lay their tops the same way: along a leg (no turn in
    // the first grains here) the tops fall by the slope over the grains' sum of radii.
    m.domain.periodic_x = false;
    const std::vector<double> w = decode_switchbacks(m, std::vector<double>{0.9, 0.1, 1.0, 0.1, 0.0, 0.0}, 0.0);
    for (std::size_t g = 1; g < 4; ++g) {
        const double d = m.grains[g - 1].r + m.grains[g].r;
        EXPECT_NEAR((w[2 * g + 1] + m.grains[g].r) - (w[2 * g - 1] + m.grains[g - 1].r), -d * std::sin(0.1), 1e-12) << g;
        EXPECT_NEAR(w[2 * g] - w[2 * g - 2], d * std::cos(0.1), 1e-12) << g;
    }
    // Thick switchbacks and thick ramps (two rows here: grains 0, 2, 4 ... on top): the top row
    // raised by the largest radius less its own, the second row where equal radii put it.
    Medium equal = m;
    for (Grain& g : equal.grains) g.r = 0.05;  // the same mean radius, so the same packing
    const std::vector<double> sp = {0.9, 0.1, 1.0, 0.1, 1.0, 0.0, 1.0};
    const std::vector<double> ts = decode_thick_switchbacks(m, sp, 0.0), te = decode_thick_switchbacks(equal, sp, 0.0);
    for (std::size_t g = 0; g < 10; ++g) {
        EXPECT_NEAR(ts[2 * g], te[2 * g], 1e-12) << g;
        EXPECT_NEAR(ts[2 * g + 1], te[2 * g + 1] + (g % 2 == 0 ? 0.07 - m.grains[g].r : 0.0), 1e-12) << g;
    }
    m.domain.periodic_x = equal.domain.periodic_x = true;
    const std::vector<double> rp = {0.1, 0.9, 0.0, 1.0, 2.0, 1.0};  // to the right, two rows
    const std::vector<double> tr = decode_thick_ramp(m, rp, 0.0), tq = decode_thick_ramp(equal, rp, 0.0);
    const double across = 0.1 * std::sqrt(3.0) / 2.0, slope = std::atan2(across + 0.1 + 0.1, 1.0);
    for (std::size_t g = 0; g < 10; ++g) {
        const double lift = g % 2 == 0 ? 0.07 - m.grains[g].r : 0.0;  // across the ramp, upwards
        EXPECT_NEAR(tr[2 * g], tq[2 * g] + lift * std::sin(slope), 1e-12) << g;
        EXPECT_NEAR(tr[2 * g + 1], tq[2 * g + 1] + lift * std::cos(slope), 1e-12) << g;
    }
}

// n equal grains of radius r in the unit box with side walls.
Medium walls_medium(int n, double r) {
    Medium m;
    m.domain.periodic_x = false;
    for (int i = 0; i < n; ++i) m.grains.push_back({0.5, 0.5, r});
    return m;
}

TEST(SwitchbackEncoding, LaysLegsFromWallToWallThatAlternateAndUseTheFreeHeight) {
    const Medium m = walls_medium(30, 0.05);
    // From the left wall at y = 0.9, 0.1 rad downhill, touching grains, a leg ending 0.2 short of
    // the far wall; drop share 1: the legs spread over the whole free height.
    const std::vector<double> p = {0.9, 0.1, 1.0, 0.2, 1.0, 0.0};
    const std::vector<double> x = decode_switchbacks(m, p, 0.0);
    ASSERT_EQ(x.size(), 60u);
    EXPECT_DOUBLE_EQ(x[0], 0.05);
    EXPECT_DOUBLE_EQ(x[1], 0.9);
    int legs = 1;
    bool right = true;
    for (std::size_t g = 1; g < 30; ++g) {
        const double dx = x[2 * g] - x[2 * g - 2], dy = x[2 * g + 1] - x[2 * g - 1];
        if (dy < -0.05) {  // a new leg: against the wall the last one ran towards, and below it
            ++legs;
            right = !right;
            EXPECT_DOUBLE_EQ(x[2 * g], right ? 0.05 : 0.95) << g;
            EXPECT_LT(dy, -0.1) << g;  // by more than a grain's diameter: the drop share is 1
        } else {  // along the leg: touching, 0.1 rad downhill, toward the far wall
            EXPECT_NEAR(std::hypot(dx, dy), 0.1, 1e-12) << g;
            EXPECT_NEAR(dy / std::abs(dx), -std::tan(0.1), 1e-12) << g;
            EXPECT_EQ(dx > 0.0, right) << g;
        }
        // A leg ends 'gap' short of the wall it runs towards: the droplet falls through there.
        if (right) EXPECT_LE(x[2 * g] + 0.05, 1.0 - 0.2 + 1e-12) << g;
        else EXPECT_GE(x[2 * g] - 0.05, 0.2 - 1e-12) << g;
        EXPECT_GE(x[2 * g + 1], 0.05 - 1e-12) << g;  // nothing hidden: every grain above the bottom
    }
    EXPECT_GE(legs, 3);
    EXPECT_NEAR(x[59], 0.05, 1e-9);  // the last grain on the bottom: all the free height used
    // Side 1 mirrors the layout; drop share 0 stacks the legs a grain's diameter apart.
    std::vector<double> q = p;
    q[5] = 1.0;
    const std::vector<double> mirrored = decode_switchbacks(m, q, 0.0);
    for (std::size_t g = 0; g < 30; ++g) {
        EXPECT_NEAR(mirrored[2 * g], 1.0 - x[2 * g], 1e-12) << g;
        EXPECT_EQ(mirrored[2 * g + 1], x[2 * g + 1]) << g;
    }
    q[4] = 0.0;
    EXPECT_GT(decode_switchbacks(m, q, 0.0)[59], 0.3);
}

TEST(SwitchbackEncoding, HidesWhatDoesNotFitAndKeepsTheMinimumGap) {
    const Medium m = walls_medium(30, 0.05);
    // Steep legs from low down: the layout runs below the bottom, and those grains (and the
    // ones after them) sit on the first grain.
    const std::vector<double> p = {0.5, 0.3, 1.0, 0.2, 0.0, 0.0};
    const std::vector<double> x = decode_switchbacks(m, p, 0.0);
    std::size_t visible = 1;
    while (visible < 30 && !(x[2 * visible] == x[0] && x[2 * visible + 1] == x[1])) ++visible;
    ASSERT_LT(visible, 30u);
    ASSERT_GT(visible, 5u);
    for (std::size_t g = 0; g < visible; ++g) EXPECT_GE(x[2 * g + 1], 0.05) << g;
    for (std::size_t g = visible; g < 30; ++g) {
        EXPECT_EQ(x[2 * g], x[0]) << g;
        EXPECT_EQ(x[2 * g + 1], x[1]) << g;
    }
    // A minimum gap: overlapping spacing raised to it, legs kept apart by it; nothing hidden.
    const double gap = 0.0065;
    const std::vector<double> g = decode_switchbacks(m, std::vector<double>{0.95, 0.05, 0.8, 0.15, 0.0, 0.0}, 0.0, gap);
    for (std::size_t a = 0; a < 30; ++a)
        for (std::size_t b = a + 1; b < 30; ++b)
            EXPECT_GE(std::hypot(g[2 * a] - g[2 * b], g[2 * a + 1] - g[2 * b + 1]) - 0.1, gap - 1e-12) << a << " " << b;
}

Medium periodic_medium(int n, double r) {
    Medium m;
    for (int i = 0; i < n; ++i) m.grains.push_back({0.5, 0.5, r});
    return m;
}

TEST(ThickRampEncoding, LaysPackedRowsThatWindOncePerWidth) {
    const Medium m = periodic_medium(60, 0.02);
    // From (0.1, 0.95) to the right, touching grains, 3 rows (the floor of 3.5), channels two
    // grain diameters high.
    const std::vector<double> p = {0.1, 0.95, 0.2, 1.0, 3.5, 2.0};
    const std::vector<double> x = decode_thick_ramp(m, p, 0.0);
    ASSERT_EQ(x.size(), 120u);
    EXPECT_DOUBLE_EQ(x[0], 0.1);
    EXPECT_DOUBLE_EQ(x[1], 0.95);
    const double across = 0.04 * std::sqrt(3.0) / 2.0;
    const double pitch = 2.0 * across + 0.04 + 2.0 * 0.04;  // the rows, a grain, the channel
    const auto at = [&](std::size_t g) { return std::array<double, 2>{x[2 * g], x[2 * g + 1]}; };
    for (std::size_t g = 0; g < 60; ++g) {
        const auto [gx, gy] = at(g);
        EXPECT_GE(gy, 0.02) << g;  // everything fits: nothing hidden
        if (g >= 3) {  // along its row: touching, one winding's descent per width
            const auto [px, py] = at(g - 3);
            EXPECT_NEAR(std::hypot(gx - px, gy - py), 0.04, 1e-12) << g;
            EXPECT_NEAR((gy - py) / (gx - px), -pitch, 1e-12) << g;
        }
        if (g % 3 > 0) {  // below the row above, half a grain along: touching it, packed
            const auto [px, py] = at(g - 1);
            EXPECT_NEAR(std::hypot(gx - px, gy - py), 0.04, 1e-12) << g;
            EXPECT_LT(gy, py) << g;
        }
    }
    // Side above 0.5 mirrors the ramp about its start.
    std::vector<double> q = p;
    q[2] = 0.8;
    const std::vector<double> mirrored = decode_thick_ramp(m, q, 0.0);
    for (std::size_t g = 0; g < 60; ++g) {
        EXPECT_NEAR(mirrored[2 * g] - 0.1, -(x[2 * g] - 0.1), 1e-12) << g;
        EXPECT_NEAR(mirrored[2 * g + 1], x[2 * g + 1], 1e-12) << g;
    }
}

TEST(ThickRampEncoding, HidesWhatGoesBelowTheBottomAndKeepsTheMinimumGap) {
    const Medium m = periodic_medium(60, 0.02);
    // From low down with wide channels: the ramp runs below the bottom, and those grains (and
    // the ones after them) sit on the first grain.
    const std::vector<double> x = decode_thick_ramp(m, std::vector<double>{0.3, 0.3, 0.0, 1.0, 2.0, 4.0}, 0.0);
    std::size_t visible = 1;
    while (visible < 60 && !(x[2 * visible] == x[0] && x[2 * visible + 1] == x[1])) ++visible;
    ASSERT_LT(visible, 60u);
    ASSERT_GT(visible, 5u);
    for (std::size_t g = 0; g < visible; ++g) EXPECT_GE(x[2 * g + 1], 0.02) << g;
    for (std::size_t g = visible; g < 60; ++g) {
        EXPECT_EQ(x[2 * g], x[0]) << g;
        EXPECT_EQ(x[2 * g + 1], x[1]) << g;
    }
    // A minimum gap: the overlapping spacing raised to it, in rows and across them.
    const double gap = 0.005;
    const std::vector<double> g = decode_thick_ramp(m, std::vector<double>{0.05, 0.95, 0.0, 0.8, 3.0, 1.0}, 0.0, gap);
    for (std::size_t a = 0; a < 60; ++a)
        for (std::size_t b = a + 1; b < 60; ++b) {
            double dx = std::abs(g[2 * a] - g[2 * b]);
            dx = std::min(dx, std::abs(dx - 1.0));  // periodic
            EXPECT_GE(std::hypot(dx, g[2 * a + 1] - g[2 * b + 1]) - 0.04, gap - 1e-12) << a << " " << b;
        }
}

TEST(SwitchbackEncoding, ThickLegsSpanTheWidthInPackedRowsAndClearTheLegBelow) {
    const Medium m = walls_medium(90, 0.02);
    // 3 horizontal legs (the floor of 3.5) of 30 grains from the left wall at y = 0.9, touching
    // grains, ending 0.2 short of the far wall, channels of two grain diameters.
    const std::vector<double> p = {0.9, 0.0, 1.0, 0.2, 3.5, 0.0, 2.0};
    const std::vector<double> x = decode_thick_switchbacks(m, p, 0.0);
    ASSERT_EQ(x.size(), 180u);
    EXPECT_DOUBLE_EQ(x[0], 0.02);
    EXPECT_DOUBLE_EQ(x[1], 0.9);
    // Columns 0.04 apart across 1 - 0.2 - 0.04 - 0.02 of width: 19, so 30 grains need 2 rows.
    const double across = 0.04 * std::sqrt(3.0) / 2.0;
    for (std::size_t g = 0; g < 90; ++g) {
        const std::size_t leg = g / 30, i = g % 30;
        const bool right = leg % 2 == 0;
        const double gx = x[2 * g], gy = x[2 * g + 1];
        // The leg ends short of the wall it runs towards: the droplet falls through there.
        if (right) EXPECT_LE(gx + 0.02, 0.8 + 1e-12) << g;
        else EXPECT_GE(gx - 0.02, 0.2 - 1e-12) << g;
        EXPECT_DOUBLE_EQ(gy, 0.9 - static_cast<double>(leg) * (across + 0.04 + 0.08) - static_cast<double>(i % 2) * across)
            << g;
        if (i % 2 == 1) {  // the second row: half a grain along, touching the grain above
            EXPECT_NEAR(std::hypot(gx - x[2 * g - 2], gy - x[2 * g - 1]), 0.04, 1e-12) << g;
        }
        if (i == 0) {  // each leg against its wall
            EXPECT_DOUBLE_EQ(gx, right ? 0.02 : 0.98) << g;
        }
    }
    // Legs that do not fit: what goes below the bottom sits on the first grain.
    std::vector<double> q = p;
    q[0] = 0.3;
    const std::vector<double> low = decode_thick_switchbacks(m, q, 0.0);
    std::size_t visible = 1;
    while (visible < 90 && !(low[2 * visible] == low[0] && low[2 * visible + 1] == low[1])) ++visible;
    ASSERT_LT(visible, 90u);
    for (std::size_t g = 0; g < visible; ++g) EXPECT_GE(low[2 * g + 1], 0.02) << g;
    for (std::size_t g = visible; g < 90; ++g) EXPECT_EQ(low[2 * g + 1], low[1]) << g;
}

TEST(ThickRampEncoding, OneRowChannelDependsOnThePorosityNotTheGrainSize) {
    // 45 grains of radius 0.05 kept visible at porosity 0.7: one row is 4.5 widths long, so the
    // windings are 1/4.5 apart, 1.22 grain diameters of channel between them.
    Medium m = periodic_medium(45, 0.05);
    const double visible_floor = 1.0 - 45 * std::numbers::pi * 0.0025;  // every grain visible
    EXPECT_NEAR(one_row_channel(m, visible_floor), (1.0 / 4.5 - 0.1) / 0.1, 1e-12);
    // Half the radius, four times the grains at the same floor: the same ratio.
    Medium fine = periodic_medium(180, 0.025);
    EXPECT_NEAR(one_row_channel(fine, visible_floor), (1.0 / 4.5 - 0.1) / 0.1, 1e-12);
    // A floor that keeps fewer visible than there are: only those count.
    EXPECT_NEAR(one_row_channel(m, 1.0 - 30 * std::numbers::pi * 0.0025), (1.0 / 3.0 - 0.1) / 0.1, 1e-12);
}

}  // namespace
}  // namespace droptort
