// droptort compare: the statistics on known values, then the command end to end (outputs,
// consistency of the summary with runs.csv, thread-count independence, resume, bad configs).
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "cli_runner.hpp"
#include "experiments/compare/statistics.hpp"

namespace droptort {
namespace {

using nlohmann::json;
using test::CliRun;
namespace fs = std::filesystem;

// --- statistics --------------------------------------------------------------------------

TEST(CompareStatistics, MannWhitneyTextbookExample) {
    // scipy.stats.mannwhitneyu documentation example (ages of male and female students):
    // U = 17, exact two-sided p = 0.1111111111111111, asymptotic (continuity-corrected)
    // p = 0.11134688653314041. Checked independently by enumerating all C(9, 4) = 126 splits.
    const std::vector<double> males = {19, 22, 16, 29, 24}, females = {20, 11, 17, 12};
    const stats::MannWhitney exact = stats::mann_whitney_u(males, females);
    EXPECT_EQ(exact.u, 17.0);
    EXPECT_TRUE(exact.exact);
    EXPECT_NEAR(exact.p, 1.0 / 9.0, 1e-15);
    const stats::MannWhitney normal = stats::mann_whitney_u(males, females, 0);
    EXPECT_FALSE(normal.exact);
    EXPECT_NEAR(normal.p, 0.11134688653314041, 1e-12);
    EXPECT_GT(normal.z, 0.0);
    // Swapping the samples gives U2 = n1 n2 - U1 and the same two-sided p.
    const stats::MannWhitney swapped = stats::mann_whitney_u(females, males);
    EXPECT_EQ(swapped.u, 3.0);
    EXPECT_NEAR(swapped.p, exact.p, 1e-15);
}

TEST(CompareStatistics, MannWhitneyWithTies) {
    // a = {1, 2, 2, 3, 7}, b = {2, 3, 4, 5, 6, 8}: counting pairs by hand, U = 7.5; tie groups
    // {2, 2, 2} and {3, 3}: sum(t^3 - t) = 30, variance 5*6/12 * (12 - 30/110) = 29.318181...;
    // z = (|7.5 - 15| - 0.5) / sqrt(var) = 1.2927945813, p = erfc(z / sqrt 2) = 0.19608211502511325
    // (evaluated in plain Python from these formulas, scipy's asymptotic method).
    const stats::MannWhitney m = stats::mann_whitney_u({1, 2, 2, 3, 7}, {2, 3, 4, 5, 6, 8});
    EXPECT_EQ(m.u, 7.5);
    EXPECT_FALSE(m.exact);  // ties: no exact p
    EXPECT_NEAR(m.z, -1.292794581307241, 1e-12);
    EXPECT_NEAR(m.p, 0.19608211502511325, 1e-12);
    // Identical samples: no evidence at all.
    EXPECT_EQ(stats::mann_whitney_u({1, 1, 1}, {1, 1, 1}).p, 1.0);
}

TEST(CompareStatistics, HolmBonferroni) {
    // R: p.adjust(c(0.01, 0.04, 0.03, 0.005), "holm") = 0.03 0.06 0.06 0.02 (by hand: sorted
    // 0.005*4, 0.01*3, 0.03*2, max(0.04*1, 0.06)).
    const std::vector<double> adj = stats::holm({0.01, 0.04, 0.03, 0.005});
    ASSERT_EQ(adj.size(), 4u);
    EXPECT_NEAR(adj[0], 0.03, 1e-15);
    EXPECT_NEAR(adj[1], 0.06, 1e-15);
    EXPECT_NEAR(adj[2], 0.06, 1e-15);
    EXPECT_NEAR(adj[3], 0.02, 1e-15);
    EXPECT_EQ(stats::holm({0.5, 0.9})[1], 1.0);  // capped at 1
    EXPECT_TRUE(stats::holm({}).empty());
}

TEST(CompareStatistics, ErtAndEcdfOnSyntheticTraces) {
    // Traces (evaluation, best so far): the first evaluation reaching each target.
    const std::vector<long> ev = {1, 4, 9};
    const std::vector<double> best = {NAN, 1.2, 1.5};
    EXPECT_EQ(stats::first_hit(ev, best, 1.0), 4);
    EXPECT_EQ(stats::first_hit(ev, best, 1.3), 9);
    EXPECT_EQ(stats::first_hit(ev, best, 1.5), 9);
    EXPECT_EQ(stats::first_hit(ev, best, 2.0), 0);
    // Four runs of budget 100: hits at 10 and 30, two failures: (10 + 30 + 100 + 100) / 2.
    EXPECT_EQ(stats::ert({{10, 100}, {30, 100}, {0, 100}, {0, 100}}), 120.0);
    EXPECT_EQ(stats::ert({{0, 100}, {0, 50}}), std::numeric_limits<double>::infinity());
    EXPECT_EQ(stats::ert({{7, 100}}), 7.0);
    // ECDF of (run, target) pairs: hits 5, 10, 20 and one miss.
    const std::vector<double> f = stats::ecdf({5, 0, 20, 10}, {1, 5, 10, 19, 20, 100});
    EXPECT_EQ(f, (std::vector<double>{0.0, 0.25, 0.5, 0.5, 0.75, 0.75}));
}

TEST(CompareStatistics, QuantilesAndDescribe) {
    EXPECT_EQ(stats::quantile({4, 1, 3, 2}, 0.25), 1.75);  // numpy.quantile([1,2,3,4], 0.25)
    EXPECT_EQ(stats::quantile({4, 1, 3, 2}, 0.5), 2.5);
    const stats::Describe d = stats::describe({1, NAN, 2, 3, 4});
    EXPECT_EQ(d.n, 4u);
    EXPECT_EQ(d.mean, 2.5);
    EXPECT_NEAR(d.se, std::sqrt(5.0 / 3.0 / 4.0), 1e-15);
    EXPECT_EQ(d.q3, 3.25);
}

// --- the command -------------------------------------------------------------------------

std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
    std::vector<std::vector<std::string>> rows;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::vector<std::string> cols;
        std::string cur;
        bool quoted = false;
        for (char ch : line) {
            if (ch == '"')
                quoted = !quoted;
            else if (ch == ',' && !quoted) {
                cols.push_back(cur);
                cur.clear();
            } else
                cur += ch;
        }
        cols.push_back(cur);
        rows.push_back(cols);
    }
    return rows;
}

// A CSV without the columns whose name starts with "wall".
std::vector<std::vector<std::string>> rows_without_wall(const std::string& text) {
    auto rows = csv_rows(text);
    if (rows.empty()) return rows;
    std::vector<std::size_t> keep;
    for (std::size_t i = 0; i < rows[0].size(); ++i)
        if (rows[0][i].rfind("wall", 0) != 0) keep.push_back(i);
    for (auto& r : rows) {
        std::vector<std::string> k;
        for (std::size_t i : keep) k.push_back(r.at(i));
        r = k;
    }
    return rows;
}

void erase_wall(json& j) {
    if (j.is_object()) {
        for (auto it = j.begin(); it != j.end();) {
            if (it.key().rfind("wall", 0) == 0)
                it = j.erase(it);
            else
                erase_wall(*it++);
        }
    } else if (j.is_array()) {
        for (auto& v : j) erase_wall(v);
    }
}

class CompareCli : public test::CliTest {
  protected:
    void SetUp() override {
        CliTest::SetUp();
        // 2 optimizers x 1 objective x 2 instances x 2 seeds = 8 runs of 12 evaluations.
        write("tiny.json", R"({"schema": "droptort.compare/1",
            "optimizers": [{"name": "local-search", "settings": {"batch": 2}},
                           {"name": "random-search", "label": "random", "settings": {"batch": 3}}],
            "objectives": [{"label": "robust3", "kind": "robust", "starts": 3, "inlet_starts": 0}],
            "instances": {"count": 2}, "seeds": 2, "budget": {"evaluations": 12},
            "held_out": {"starts": 5}})");
    }
    json summary(const std::string& out) const {
        return json::parse(slurp(path(out + "/summary.json")));
    }
    CliRun compare(const std::string& out, const std::string& extra = "") const {
        return run("compare --quiet --config " + path("tiny.json") + " --out " + path(out) + " " +
                   extra);
    }
    void expect_same_outputs(const std::string& a, const std::string& b) const {
        for (const char* f : {"traces.csv", "runs.csv"})
            EXPECT_EQ(rows_without_wall(slurp(path(a + "/" + f))),
                      rows_without_wall(slurp(path(b + "/" + f))))
                << f;
        for (const char* f : {"curves.csv", "ecdf.csv"})
            EXPECT_EQ(slurp(path(a + "/" + f)), slurp(path(b + "/" + f))) << f;
        json sa = summary(a), sb = summary(b);
        erase_wall(sa);
        erase_wall(sb);
        EXPECT_EQ(sa, sb);
    }
};

TEST_F(CompareCli, TinyComparisonWritesConsistentOutputs) {
    const CliRun r = compare("c");
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* f :
         {"config.json", "checkpoint.jsonl", "traces.csv", "runs.csv", "curves.csv", "ecdf.csv",
          "summary.json", "summary.md", "instances/instance-0.json", "instances/instance-1.json"})
        EXPECT_TRUE(fs::exists(path(std::string("c/") + f))) << f;
    EXPECT_EQ(lines_in(path("c/checkpoint.jsonl")), 9);  // header + 8 runs
    const auto runs = csv_rows(slurp(path("c/runs.csv")));
    ASSERT_EQ(runs.size(), 9u);
    const auto& h = runs[0];
    auto col = [&](const char* name) {
        return static_cast<std::size_t>(std::find(h.begin(), h.end(), name) - h.begin());
    };
    ASSERT_LT(col("heldout"), h.size());
    ASSERT_LT(col("heldout_mean_0.001"), h.size());
    // The inlet level (on by default): its mean and stuck fraction, after the epsilons.
    ASSERT_LT(col("heldout_mean_inlet"), h.size());
    ASSERT_EQ(col("heldout_stuck_inlet"), col("heldout_mean_inlet") + 1);
    EXPECT_EQ(col("heldout_mean_inlet"), col("heldout_stuck_0.001") + 1);
    EXPECT_EQ(col("wall_seconds"), col("heldout_stuck_inlet") + 1);
    for (std::size_t i = 1; i < runs.size(); ++i) {
        ASSERT_EQ(runs[i].size(), h.size());
        const double stuck = std::stod(runs[i][col("heldout_stuck_inlet")]);
        EXPECT_GE(stuck, 0.0);
        EXPECT_LE(stuck, 1.0);
        EXPECT_GE(std::stod(runs[i][col("heldout_mean_inlet")]), 0.0);
    }
    {  // the checkpoint's runs carry the inlet level, as best.json does
        std::istringstream ck(slurp(path("c/checkpoint.jsonl")));
        std::string line;
        std::getline(ck, line);
        ASSERT_TRUE(std::getline(ck, line));
        const json run = json::parse(line);
        ASSERT_EQ(run["held_out"].size(), 4u);
        EXPECT_EQ(run["held_out"][3]["level"], "inlet");
        EXPECT_TRUE(run["held_out"][3]["epsilon"].is_null());
        EXPECT_EQ(run["held_out"][3]["starts"], 5);
    }
    EXPECT_EQ(json::parse(slurp(path("c/config.json")))["held_out"]["inlet"], true);
    const json s = summary("c");
    ASSERT_EQ(s["runs"], 8);
    ASSERT_EQ(s["objectives"].size(), 1u);
    const json& ob = s["objectives"][0];
    for (const json& row : ob["optimizers"]) {
        ASSERT_EQ(row["held_out_by_epsilon"].size(), 4u);
        EXPECT_EQ(row["held_out_by_epsilon"][3]["level"], "inlet");
        EXPECT_EQ(row["held_out_by_epsilon"][3]["mean_t"]["n"], 4) << row["held_out_by_epsilon"][3];
    }
    EXPECT_EQ(ob["reference"], "local-search");
    EXPECT_TRUE(ob["targets_derived"].get<bool>());
    EXPECT_EQ(ob["ranking"].size(), 2u);
    for (const json& row : ob["optimizers"]) {
        const std::string label = row["optimizer"];
        std::vector<double> held, best;
        for (std::size_t i = 1; i < runs.size(); ++i)
            if (runs[i][col("optimizer")] == label) {
                EXPECT_EQ(runs[i][col("evaluations")], "12");  // every run spends the same budget
                EXPECT_EQ(runs[i][col("heldout")], runs[i][col("heldout_mean_0.001")]);
                held.push_back(std::stod(runs[i][col("heldout")]));
                best.push_back(std::stod(runs[i][col("best_value")]));
            }
        ASSERT_EQ(held.size(), 4u) << label;
        EXPECT_EQ(row["runs"], 4);
        std::sort(held.begin(), held.end());
        std::sort(best.begin(), best.end());
        EXPECT_DOUBLE_EQ(row["held_out"]["median"].get<double>(), 0.5 * (held[1] + held[2]))
            << label;
        EXPECT_DOUBLE_EQ(row["final_best"]["median"].get<double>(), 0.5 * (best[1] + best[2]))
            << label;
        EXPECT_DOUBLE_EQ(row["final_best"]["max"].get<double>(), best[3]) << label;
        // The lowest derived target (the 10% decile of all finals) is reached by every run
        // whose final best is at least as high, and success counts match runs.csv.
        const double t0 = ob["targets"][0].get<double>();
        const long reach =
            std::count_if(best.begin(), best.end(), [&](double b) { return b >= t0; });
        EXPECT_EQ(row["targets"][0]["successes"].get<long>(), reach) << label;
        if (label == "random") {
            ASSERT_TRUE(row.contains("versus_reference"));
            EXPECT_GE(row["versus_reference"]["p"].get<double>(), 0.0);
            EXPECT_LE(row["versus_reference"]["p"].get<double>(), 1.0);
        } else {
            EXPECT_FALSE(row.contains("versus_reference"));
        }
    }
    // Every run of an optimizer has its own random stream (not shared across instances).
    std::set<std::string> streams;
    for (std::size_t i = 1; i < runs.size(); ++i)
        streams.insert(runs[i][col("optimizer")] + "/" + runs[i][col("search_seed")]);
    EXPECT_EQ(streams.size(), 8u);
    // Traces: every run starts at evaluation 1 and ends at its last evaluation; best never falls.
    const auto tr = csv_rows(slurp(path("c/traces.csv")));
    std::map<std::string, std::vector<long>> evals;
    for (std::size_t i = 1; i < tr.size(); ++i) evals[tr[i][0]].push_back(std::stol(tr[i][7]));
    ASSERT_EQ(evals.size(), 8u);
    for (const auto& [run, e] : evals) {
        EXPECT_EQ(e.front(), 1) << run;
        EXPECT_EQ(e.back(), 12) << run;
        EXPECT_TRUE(std::is_sorted(e.begin(), e.end())) << run;
    }
    // Curves: one row per optimizer and evaluation 1..12; ECDF fractions within [0, 1].
    EXPECT_EQ(csv_rows(slurp(path("c/curves.csv"))).size(), 1u + 2 * 12);
    for (const auto& row : csv_rows(slurp(path("c/ecdf.csv"))))
        if (row[0] != "objective") {
            EXPECT_GE(std::stod(row[3]), 0.0);
            EXPECT_LE(std::stod(row[3]), 1.0);
        }
    EXPECT_NE(slurp(path("c/summary.md")).find("| random |"), std::string::npos);
}

TEST_F(CompareCli, InletLevelCanBeSwitchedOff) {
    write("no_inlet.json", R"({"optimizers": [{"name": "random-search"}], "objectives": [{"kind": "single"}],
        "instances": {"count": 1}, "seeds": 2, "budget": {"evaluations": 3},
        "held_out": {"starts": 3, "epsilons": [1e-3], "inlet": false}})");
    ASSERT_EQ(run("compare --quiet --config " + path("no_inlet.json") + " --out " + path("n")).code, 0)
        << slurp(path("stderr"));
    const auto runs = csv_rows(slurp(path("n/runs.csv")));
    ASSERT_EQ(runs.size(), 3u);
    EXPECT_EQ(std::find(runs[0].begin(), runs[0].end(), "heldout_mean_inlet"), runs[0].end());
    EXPECT_NE(std::find(runs[0].begin(), runs[0].end(), "heldout_mean_0.001"), runs[0].end());
    EXPECT_EQ(runs[1].size(), runs[0].size());
    EXPECT_EQ(summary("n")["objectives"][0]["optimizers"][0]["held_out_by_epsilon"].size(), 1u);
    // The switch is part of the config: the same folder with the inlet level on is another
    // comparison.
    write("inlet.json", R"({"optimizers": [{"name": "random-search"}], "objectives": [{"kind": "single"}],
        "instances": {"count": 1}, "seeds": 2, "budget": {"evaluations": 3},
        "held_out": {"starts": 3, "epsilons": [1e-3]}})");
    expect_one_line_error(run("compare --config " + path("inlet.json") + " --out " + path("n")), "another config");
    // The headline stays the epsilon level.
    ASSERT_EQ(run("compare --quiet --config " + path("inlet.json") + " --out " + path("i")).code, 0);
    const auto with = csv_rows(slurp(path("i/runs.csv")));
    const std::size_t held = static_cast<std::size_t>(std::find(runs[0].begin(), runs[0].end(), "heldout") - runs[0].begin());
    ASSERT_LT(held, runs[0].size());
    ASSERT_EQ(with.size(), runs.size());
    for (std::size_t i = 1; i < with.size(); ++i) EXPECT_EQ(with[i][held], runs[i][held]);  // same runs, same headline
}

TEST_F(CompareCli, OneAndTwoThreadsGiveIdenticalOutputs) {
    ASSERT_EQ(compare("a", "--threads 1").code, 0);
    ASSERT_EQ(compare("b", "--threads 2").code, 0);
    expect_same_outputs("a", "b");
}

TEST_F(CompareCli, HandEditedCheckpointLinesAreInputErrors) {
    ASSERT_EQ(compare("h").code, 0);
    std::istringstream in(slurp(path("h/checkpoint.jsonl")));
    std::string header, first;
    std::getline(in, header);
    std::getline(in, first);
    auto with = [&](const char* key, const char* value) {
        json j = json::parse(first);
        j[key] = json::parse(value);
        return header + "\n" + j.dump() + "\n";
    };
    // Mistyped values deep inside a record (found by fuzz_compare_checkpoint: they ended the
    // program with an uncaught library exception), a foreign header, a run id out of range.
    const std::pair<std::string, std::string> cases[] = {
        {with("trace", R"([["one", 0, 1, 1, true, "ok"]])"), "not a compare run record"},
        {with("trace", "[[]]"), "not a compare run record"},
        {with("layout", R"("x")"), ".layout: must be"},
        {with("held_out", "7"), ".held_out: must be an array"},
        {with("run", "99"), "run id out of range"},
        {R"({"schema": 5})" "\n", "is not a droptort compare checkpoint"},
    };
    for (const auto& [text, needle] : cases) {
        write("h/checkpoint.jsonl", text);
        expect_one_line_error(compare("h"), needle);
    }
}

TEST_F(CompareCli, ResumeRunsOnlyTheMissingRuns) {
    ASSERT_EQ(compare("full").code, 0);
    // A stopped comparison: its config, the header and the first three runs, a torn line.
    fs::create_directories(path("part"));
    fs::copy_file(path("full/config.json"), path("part/config.json"));
    std::istringstream in(slurp(path("full/checkpoint.jsonl")));
    std::string line, kept, marked;
    for (int n = 0; n < 4 && std::getline(in, line); ++n) {
        if (n == 1) {  // mark a finished run: a resume must reuse it, not run it again
            json j = json::parse(line);
            marked = std::to_string(j["run"].get<int>());  // runs finish, and are logged, in any order
            j["wall_seconds"] = 12345.5;
            line = j.dump();
        }
        kept += line + "\n";
    }
    std::getline(in, line);
    write("part/checkpoint.jsonl", kept + line.substr(0, line.size() / 2));
    const CliRun r = run("compare --config " + path("tiny.json") + " --out " + path("part"));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("resuming, 3/8 runs done"), std::string::npos) << r.err;
    // The three kept lines are untouched and five new runs follow.
    EXPECT_EQ(lines_in(path("part/checkpoint.jsonl")), 9);
    EXPECT_EQ(slurp(path("part/checkpoint.jsonl")).substr(0, kept.size()), kept);
    const auto runs = csv_rows(slurp(path("part/runs.csv")));
    const auto row = std::find_if(runs.begin(), runs.end(), [&](const auto& r) { return r[0] == marked; });
    ASSERT_NE(row, runs.end()) << "run " << marked;
    EXPECT_EQ(row->back(), "12345.500");
    expect_same_outputs("part", "full");
    // --resume alone continues from the saved config (nothing left to run).
    const CliRun again = run("compare --resume --out " + path("part"));
    EXPECT_EQ(again.code, 0) << again.err;
    EXPECT_NE(again.err.find("resuming, 8/8 runs done"), std::string::npos) << again.err;
}

TEST_F(CompareCli, CtrlCKeepsFinishedRunsAndTheRerunCompletes) {
    ASSERT_EQ(compare("full").code, 0);
    const std::string ckpt = path("c/checkpoint.jsonl");
    const CliRun stopped = run_and_signal_when(
        "compare --threads 1 --config " + path("tiny.json") + " --out " + path("c"),
        [&] { return lines_in(ckpt) >= 2; }, SIGINT);
    ASSERT_EQ(stopped.code, 130) << stopped.err;
    EXPECT_FALSE(fs::exists(path("c/summary.json")));
    const long kept = lines_in(ckpt) - 1;
    EXPECT_GE(kept, 1);
    EXPECT_LT(kept, 8);
    const CliRun r = compare("c");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(lines_in(ckpt), 9);
    expect_same_outputs("c", "full");
}

TEST_F(CompareCli, BadConfigsExitTwoNamingTheField) {
    auto bad = [&](const std::string& name, const std::string& text, const std::string& needle) {
        write(name, text);
        expect_one_line_error(run("compare --config " + path(name) + " --out " + path("x_" + name)),
                              needle);
    };
    bad("name.json", R"({"optimizers": [{"name": "local-search"}, {"name": "nlopt:XX_NOPE"}]})",
        "optimizers[1].name");
    bad("unknown_opt.json", R"({"optimizers": [{"name": "hill-climb"}]})",
        "optimizers[0].name: unknown optimizer");
    bad("setting.json", R"({"optimizers": [{"name": "local-search", "settings": {"batch": 0}}]})",
        "optimizers[0].settings.batch: must be an integer in [1, 4096]");
    bad("setting_key.json",
        R"({"optimizers": [{"name": "random-search", "settings": {"step": 1}}]})",
        "optimizers[0].settings.step");
    bad("dup.json", R"({"optimizers": [{"name": "local-search"}, {"name": "local-search"}]})",
        "optimizers[1].label: must be unique");
    bad("key.json", R"({"colour": 1})", "colour");
    bad("objective.json", R"({"objectives": [{"kind": "robust", "starts": 0}]})",
        "objectives[0].starts");
    bad("kind.json", R"({"objectives": [{"kind": "fancy"}]})", "objectives[0].kind");
    bad("budget.json", R"({"budget": {"evaluations": 1}})",
        "budget.evaluations: must be an integer in [2, 10000000]");
    bad("seconds.json", R"({"budget": {"seconds": 10}})", "budget.seconds");
    bad("seeds.json", R"({"seeds": 0})", "seeds");
    bad("instances.json", R"({"instances": {"count": 2, "porosity": 1.5}})",
        "instances.porosity: must be in (0, 1)");
    bad("headline.json", R"({"held_out": {"headline_epsilon": 0.01}})",
        "held_out.headline_epsilon: must be one of");
    bad("held_out.json", R"({"held_out": {"starts": 0}})", "held_out.starts");
    bad("inlet.json", R"({"held_out": {"inlet": 1}})", "held_out.inlet: must be true or false");
    bad("reference.json", R"({"reference": "nobody"})", "reference: must be the label");
    bad("schema.json", R"({"schema": "droptort.sweep/1"})", "schema");
    expect_one_line_error(run("compare --out " + path("y")), "--config");
    expect_one_line_error(run("compare --resume --out " + path("nothing")), "--resume");
    // Another config in a folder that holds a comparison.
    ASSERT_EQ(compare("z").code, 0);
    write("other.json",
          R"({"optimizers": [{"name": "random-search"}], "objectives": [{"kind": "single"}],
        "instances": {"count": 1}, "seeds": 1, "budget": {"evaluations": 3}, "held_out": {"starts": 2}})");
    expect_one_line_error(run("compare --config " + path("other.json") + " --out " + path("z")),
                          "another config");
}

}  // namespace
}  // namespace droptort
