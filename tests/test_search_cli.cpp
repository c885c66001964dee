// droptort search end to end: determinism across threads, bit-exact replay of best.json,
// time budgets, Ctrl-C, kill and resume, bad configs.
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

namespace droptort {
namespace {

using nlohmann::json;
using test::CliRun;
namespace fs = std::filesystem;

class SearchCli : public test::CliTest {
protected:
    void SetUp() override {
        CliTest::SetUp();
        ASSERT_EQ(run("generate --porosity 0.8 --seed 2 --out " + path("m.json")).code, 0);
        write("b.json", R"({"optimizer": "local-search", "optimizer_settings": {"batch": 2},
                           "objective": {"starts": 8, "inlet_starts": 0}})");
    }
    std::string search(const std::string& out, const std::string& extra) const {
        return "search --quiet --medium " + path("m.json") + " --out " + path(out) + " " + extra;
    }
    // One field of every evaluation record in a search's checkpoint, in order (the header aside).
    std::vector<double> checkpoint_field(const std::string& out, const char* key) const {
        std::vector<double> v;
        std::istringstream lines(slurp(path(out + "/checkpoint.jsonl")));
        for (std::string line; std::getline(lines, line);) {
            const json j = json::parse(line);
            if (!j.contains("schema")) v.push_back(j.at(key).get<double>());
        }
        return v;
    }
    // The trace without its wall-clock column.
    std::vector<std::string> trace(const std::string& out) const {
        std::vector<std::string> rows;
        std::istringstream in(slurp(path(out + "/trace.csv")));
        std::string line;
        while (std::getline(in, line)) {
            std::vector<std::string> cols;
            std::string c;
            std::istringstream l(line);
            while (std::getline(l, c, ',')) cols.push_back(c);
            if (cols.size() > 2) cols.erase(cols.begin() + 2);
            std::string joined;
            for (const auto& s : cols) joined += s + ",";
            rows.push_back(joined);
        }
        return rows;
    }
    json best(const std::string& out) const { return json::parse(slurp(path(out + "/best.json"))); }
};

TEST_F(SearchCli, OneAndTwoThreadsGiveIdenticalResults) {
    const std::string opts = "--evaluations 30 --starts 4 --inlet-starts 0 --held-out-starts 5 --config " + path("cfg.json");
    write("cfg.json", R"({"optimizer": "local-search", "optimizer_settings": {"batch": 3}})");
    ASSERT_EQ(run(search("a", opts + " --threads 1")).code, 0) << slurp(path("stderr"));
    ASSERT_EQ(run(search("b", opts + " --threads 2")).code, 0);
    EXPECT_EQ(best("a")["tortuosity"].get<double>(), best("b")["tortuosity"].get<double>());
    EXPECT_EQ(best("a")["value"].get<double>(), best("b")["value"].get<double>());
    const auto ta = trace("a"), tb = trace("b");
    EXPECT_EQ(ta.size(), 31u);  // header + 30 evaluations
    EXPECT_EQ(ta, tb);
    EXPECT_TRUE(fs::exists(path("a/best.png")));
    const json b = best("a");
    EXPECT_EQ(b["schema"], "droptort.best/1");
    ASSERT_EQ(b["robustness"].size(), 4u);  // eps 1e-9, 1e-6, 1e-3 and the inlet level
    EXPECT_EQ(b["robustness"][2]["epsilon"].get<double>(), 1e-3);
    EXPECT_EQ(b["robustness"][3]["level"], "inlet");
    EXPECT_TRUE(b["robustness"][3]["epsilon"].is_null());
    EXPECT_EQ(b["robustness"][3]["starts"].get<int>(), 5);  // --held-out-starts
    EXPECT_EQ(b["evaluations"].get<long>(), 30);
    EXPECT_TRUE(fs::exists(path("a/accepted.png")));
}

TEST_F(SearchCli, BestJsonReplaysBitForBit) {
    ASSERT_EQ(run(search("s", "--evaluations 25 --starts 3 --inlet-starts 0")).code, 0);
    const json s = best("s");
    for (const json& level : s["robustness"]) EXPECT_EQ(level["starts"].get<int>(), 50);  // the default N
    const CliRun r = run("simulate --medium " + path("s/best.json") + " --replay");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("stored tortuosity"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("DIFFERENT"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("identical"), std::string::npos) << r.out;
    // And the JSON result equals the stored T exactly.
    ASSERT_EQ(run("simulate --medium " + path("s/best.json") + " --out " + path("r.json")).code, 0);
    EXPECT_EQ(json::parse(slurp(path("r.json")))["tortuosity"].get<double>(), best("s")["tortuosity"].get<double>());
}

// The inlet starts are stored with the objective, so a replay simulates all K + M starts.
TEST_F(SearchCli, BestJsonWithInletStartsReplaysBitForBit) {
    // A 3-start held-out report (its size is not what this test is about).
    write("i.json", R"({"objective": {"starts": 2, "inlet_starts": 3}, "optimizer": "local-search",
                        "robustness": {"starts": 3}})");
    ASSERT_EQ(run(search("i", "--evaluations 12 --config " + path("i.json"))).code, 0);
    const json o = best("i")["objective"]["settings"];
    ASSERT_EQ(o["inlet_offsets"].size(), 3u);
    const CliRun r = run("simulate --medium " + path("i/best.json") + " --replay");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("5 starts"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("identical"), std::string::npos) << r.out;
    // The same search from flags alone: the same objective, so the same result.
    ASSERT_EQ(run(search("f", "--evaluations 12 --optimizer local-search --starts 2 --inlet-starts 3 --held-out-starts 3")).code, 0);
    EXPECT_EQ(best("f")["objective"]["settings"], o);
    EXPECT_EQ(best("f")["value"], best("i")["value"]);
    // A flag overrides the config's M, with offsets drawn for the new M.
    ASSERT_EQ(run(search("g", "--evaluations 2 --config " + path("i.json") + " --inlet-starts 1")).code, 0);
    EXPECT_EQ(best("g")["objective"]["settings"]["inlet_offsets"].size(), 1u);
}

TEST_F(SearchCli, TimeBudgetStillWritesTheBestAndAResumeStopsWhereItStopped) {
    const CliRun r = run(search("t", "--objective single --evaluations 100000000 --time 1 --held-out-starts 2"));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(best("t")["stop_reason"], "time");
    const long n = best("t")["evaluations"].get<long>();
    EXPECT_GT(n, 1);
    // The budget is checked against the wall seconds stamped on the records: the last one
    // shows it spent, so the same budget resumed replays them and evaluates nothing more.
    const std::vector<double> w = checkpoint_field("t", "w");
    ASSERT_FALSE(w.empty());
    EXPECT_GE(w.back(), 1.0);
    ASSERT_EQ(run("search --quiet --out " + path("t") + " --resume").code, 0) << slurp(path("stderr"));
    EXPECT_EQ(best("t")["evaluations"].get<long>(), n);
    EXPECT_EQ(best("t")["stop_reason"], "time");
}

TEST_F(SearchCli, TimeAloneIsAWallTimeBudgetWithoutAnEvaluationLimit) {
    // --time alone: no evaluation budget (not the default 2000), so the time stops it.
    // 2-start held-out reports: the budgets are what this test is about.
    const CliRun r = run(search("t", "--objective single --time 1 --held-out-starts 2"));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(best("t")["stop_reason"], "time");
    const json saved = json::parse(slurp(path("t/config.json")));
    EXPECT_EQ(saved["budget"]["evaluations"].get<long>(), 1000000000L);
    EXPECT_EQ(saved["budget"]["seconds"].get<double>(), 1.0);
    // The same from a config's budget.seconds.
    write("time.json", R"({"budget": {"seconds": 1}, "objective": {"kind": "single"}, "robustness": {"starts": 2}})");
    ASSERT_EQ(run(search("tc", "--config " + path("time.json"))).code, 0) << slurp(path("stderr"));
    EXPECT_EQ(json::parse(slurp(path("tc/config.json")))["budget"]["evaluations"].get<long>(), 1000000000L);
    // Both given: whichever comes first (here the evaluations), from flags or a config.
    ASSERT_EQ(run(search("both", "--objective single --evaluations 4 --time 1000 --held-out-starts 2")).code, 0);
    EXPECT_EQ(best("both")["stop_reason"], "evaluations");
    EXPECT_EQ(best("both")["evaluations"].get<long>(), 4);
    write("both.json", R"({"budget": {"seconds": 1000, "evaluations": 3}, "objective": {"kind": "single"}, "robustness": {"starts": 2}})");
    ASSERT_EQ(run(search("bothc", "--config " + path("both.json"))).code, 0);
    EXPECT_EQ(best("bothc")["evaluations"].get<long>(), 3);
    write("evals.json", R"({"budget": {"evaluations": 3}, "objective": {"kind": "single"}, "robustness": {"starts": 2}})");
    ASSERT_EQ(run(search("mixed", "--config " + path("evals.json") + " --time 1000")).code, 0);
    EXPECT_EQ(best("mixed")["evaluations"].get<long>(), 3);
    // Without a time budget the default stays 2000.
    EXPECT_EQ(json::parse(slurp(path("both/config.json")))["budget"]["evaluations"].get<long>(), 4);
}

TEST_F(SearchCli, CpuTimeBudgetCountsTheProcesssCpuAndAResumeGoesOnFromTheSavedOne) {
    // --cpu-time alone: no evaluation limit, the CPU clock stops it, the config keeps it.
    ASSERT_EQ(run(search("c", "--objective single --cpu-time 1 --held-out-starts 2")).code, 0) << slurp(path("stderr"));
    EXPECT_EQ(best("c")["stop_reason"], "time");
    EXPECT_GT(best("c")["evaluations"].get<long>(), 1);
    const json saved = json::parse(slurp(path("c/config.json")));
    EXPECT_EQ(saved["budget"]["cpu_seconds"].get<double>(), 1.0);
    EXPECT_EQ(saved["budget"]["evaluations"].get<long>(), 1000000000L);
    // Each checkpoint line carries the CPU seconds so far, never decreasing, the last one past
    // the budget's second (the batch that crossed it is kept).
    const std::vector<double> c = checkpoint_field("c", "c");
    ASSERT_FALSE(c.empty());
    EXPECT_GE(c.front(), 0.0);
    for (std::size_t i = 1; i < c.size(); ++i) EXPECT_GE(c[i], c[i - 1]);
    EXPECT_GE(c.back(), 1.0);
    // Without a CPU budget the config has no cpu_seconds at all (older configs read the same).
    ASSERT_EQ(run(search("e", "--objective single --evaluations 5 --held-out-starts 2")).code, 0);
    EXPECT_FALSE(json::parse(slurp(path("e/config.json")))["budget"].contains("cpu_seconds"));
    // A resume counts from the CPU seconds the checkpoint saved: say 100 spent, then a 50-s
    // budget is over once the replay has served the saved records (the batch that held the
    // last of them is finished: a few evaluations, not the 50 CPU seconds' hundreds).
    std::istringstream in(slurp(path("e/checkpoint.jsonl")));
    std::string edited;
    for (std::string line; std::getline(in, line);) {
        json j = json::parse(line);
        if (!j.contains("schema")) j["c"] = 100.0;
        edited += j.dump() + "\n";
    }
    write("e/checkpoint.jsonl", edited);
    const CliRun r = run(search("e", "--objective single --evaluations 1000 --cpu-time 50 --held-out-starts 2 --resume"));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(best("e")["stop_reason"], "time");
    EXPECT_GE(best("e")["evaluations"].get<long>(), 5);
    EXPECT_LT(best("e")["evaluations"].get<long>(), 30);
}

TEST_F(SearchCli, ResumeAcceptsTheSearchsOwnFlagsRepeated) {
    write("few.json", R"({"robustness": {"starts": 3}, "optimizer": "local-search", "optimizer_settings": {"batch": 2}})");
    const std::string opts = "--objective single --seed 5 --optimizer local-search --config " + path("few.json");
    ASSERT_EQ(run(search("full", opts + " --evaluations 30")).code, 0) << slurp(path("stderr"));
    ASSERT_EQ(run(search("part", opts + " --evaluations 12")).code, 0);
    // The command that started it, with --resume and a larger budget; the medium by another
    // file name but the same content.
    fs::copy_file(path("m.json"), path("same.json"));
    const CliRun r = run("search --quiet --medium " + path("same.json") + " --out " + path("part") + " " + opts +
                         " --resume --evaluations 30");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(best("part")["evaluations"].get<long>(), 30);
    EXPECT_EQ(best("part")["value"], best("full")["value"]);
    EXPECT_EQ(trace("part"), trace("full"));
    EXPECT_EQ(best("part")["seed"].get<long>(), 5);
    // A different value is refused, naming the flag and both values.
    const std::string resume = " --out " + path("part") + " --resume";
    expect_one_line_error(run("search --seed 6" + resume), "--seed: differs from the saved search (saved 5, given 6)");
    expect_one_line_error(run("search --objective robust" + resume),
                          "--objective: differs from the saved search (saved \"single\", given \"robust\")");
    expect_one_line_error(run("search --optimizer random-search" + resume), "--optimizer: differs");
    // The saved search has the single objective: the robust objective's flags do not apply.
    expect_one_line_error(run("search --starts 3" + resume), "--starts: is not used with these settings");
    expect_one_line_error(run("search --jitter 0.01" + resume), "--jitter: is not used with these settings");
    expect_one_line_error(run("search --inlet-starts 2" + resume), "--inlet-starts: is not used with these settings");
    expect_one_line_error(run("search --held-out-starts 4" + resume),
                          "--held-out-starts: differs from the saved search (saved 3, given 4)");
    ASSERT_EQ(run("generate --porosity 0.8 --seed 3 --out " + path("other.json")).code, 0);
    expect_one_line_error(run("search --medium " + path("other.json") + resume), "--medium: gives another medium");
    write("batch3.json", R"({"robustness": {"starts": 3}, "optimizer": "local-search", "optimizer_settings": {"batch": 3},
                             "objective": {"kind": "single"}, "seed": 5})");
    write("kind.json", R"({"robustness": {"starts": 3}, "optimizer": "local-search", "optimizer_settings": {"batch": 2},
                           "objective": {"kind": "robust"}})");
    expect_one_line_error(run("search --medium " + path("m.json") + " --config " + path("batch3.json") + resume),
                          "--config: differs from the saved search at optimizer_settings.batch (saved 2, given 3)");
    // A config is compared as it resolves with the flags given: the original command's flags
    // are repeated too.
    expect_one_line_error(run("search --config " + path("kind.json") + " --medium " + path("m.json") + resume),
                          "--config: differs from the saved search at objective.kind (saved \"single\", given \"robust\")");
    expect_one_line_error(run("search --config " + path("few.json") + resume), "--config: gives another medium");
    expect_one_line_error(run("search --config " + path("few.json") + " --medium " + path("m.json") + resume),
                          "--config: differs from the saved search at objective.kind");
    ASSERT_EQ(run("search --quiet --medium " + path("m.json") + " " + opts + resume).code, 0) << slurp(path("stderr"));
    // Equal values pass, budget flags extend (the search is complete at 30: nothing to add).
    ASSERT_EQ(run("search --quiet --seed 5 --objective single --held-out-starts 3" + resume).code, 0)
        << slurp(path("stderr"));
    EXPECT_EQ(best("part")["value"], best("full")["value"]);
    // --held-out-starts is the config's robustness.starts: the same search from the flag gives
    // the same best.json, held-out report included.
    write("few_flag.json", R"({"optimizer": "local-search", "optimizer_settings": {"batch": 2}})");
    ASSERT_EQ(run(search("flag", "--objective single --seed 5 --optimizer local-search --held-out-starts 3 --evaluations 30 "
                                 "--config " + path("few_flag.json"))).code, 0) << slurp(path("stderr"));
    EXPECT_EQ(best("flag")["robustness"], best("full")["robustness"]);
    EXPECT_EQ(best("flag")["robustness"][0]["starts"], 3);
    EXPECT_EQ(best("flag")["value"], best("full")["value"]);
}

TEST_F(SearchCli, CtrlCInTheRobustSearchExitsPromptlyWithAValidBest) {
    // Interrupted once 20 evaluations are checkpointed, with 8-start batches in flight.
    const std::string ckpt = path("i/checkpoint.jsonl");
    const CliRun r = run_and_signal_when(search("i", "--evaluations 100000000 --config " + path("b.json")),
                                         [&] { return lines_in(ckpt) >= 21; }, SIGINT);
    EXPECT_EQ(r.code, 130) << r.err;
    EXPECT_LT(r.seconds_after_signal, 10.0) << "hang guard: Ctrl-C must end the search";
    ASSERT_TRUE(fs::exists(path("i/best.json"))) << r.err;
    const json b = best("i");
    EXPECT_EQ(b["schema"], "droptort.best/1");
    EXPECT_EQ(b["stop_reason"], "interrupted");
    EXPECT_GE(b["evaluations"].get<long>(), 20);
    EXPECT_TRUE(b["value"].is_number());
    EXPECT_EQ(b["robustness"].size(), 4u);
    EXPECT_EQ(trace("i").size(), static_cast<std::size_t>(b["evaluations"].get<long>()) + 1);
    for (const auto& e : fs::directory_iterator(path("i")))
        EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
}

TEST_F(SearchCli, CtrlCStopsAndKeepsTheBest) {
    const CliRun r = run_and_signal(search("c", "--objective single --evaluations 100000000"),
                                    std::chrono::milliseconds(1500), SIGINT);
    EXPECT_EQ(r.code, 130) << r.err;
    ASSERT_TRUE(fs::exists(path("c/best.json"))) << r.err;
    EXPECT_EQ(best("c")["stop_reason"], "interrupted");
    EXPECT_TRUE(fs::exists(path("c/trace.csv")));
}

TEST_F(SearchCli, ResumedSearchEqualsAnUninterruptedOne) {
    // A small held-out report: this test runs nine searches, also under the sanitizers. The
    // path-guided search (the evaluator's resume is the same for every optimizer; the default
    // ramp search's layouts carry droplets 3 times as far, so they cost 3 times as much here,
    // and its own kill test is in test_structure_search.cpp).
    write("few.json", R"({"optimizer": "path-guided", "robustness": {"starts": 5}})");
    // The sanitizer suite kills and resumes a 120-evaluation search at the same fractions.
#ifdef DROPTORT_SANITIZED
    constexpr long N = 120;
#else
    constexpr long N = 300;
#endif
    const std::string opts = "--objective single --evaluations " + std::to_string(N) + " --config " + path("few.json");
    ASSERT_EQ(run(search("full", opts)).code, 0);
    // Stopped by its budget, then continued.
    ASSERT_EQ(run(search("part", "--objective single --evaluations 50 --config " + path("few.json"))).code, 0);
    ASSERT_EQ(run("search --quiet --out " + path("part") + " --resume --evaluations " + std::to_string(N)).code, 0)
        << slurp(path("stderr"));
    EXPECT_EQ(best("part")["value"], best("full")["value"]);
    EXPECT_EQ(best("part")["best_evaluation"], best("full")["best_evaluation"]);
    EXPECT_EQ(trace("part"), trace("full"));
    // Killed outright at several moments, then continued: once 1, N/8, N/3, 2N/3 and N - 20
    // evaluations are checkpointed (header line + records), and once all N are, while the
    // held-out report and the outputs are being written (best.json may or may not exist
    // then, but is never half-written).
    for (long at : {2L, N / 8 + 1, N / 3 + 1, 2 * N / 3 + 1, N - 19, N + 1}) {
        const std::string out = "kill" + std::to_string(at);
        const std::string ckpt = path(out + "/checkpoint.jsonl");
        const CliRun killed = run_and_signal_when(search(out, opts), [&] { return lines_in(ckpt) >= at; }, SIGKILL);
        ASSERT_EQ(killed.code, 128 + SIGKILL);
        if (at < N + 1) {
            ASSERT_FALSE(fs::exists(path(out + "/best.json"))) << "the run finished before the kill";
        } else if (fs::exists(path(out + "/best.json"))) {
            EXPECT_EQ(best(out)["value"], best("full")["value"]);  // complete if it is there at all
        }
        ASSERT_TRUE(fs::exists(path(out + "/checkpoint.jsonl")));
        const CliRun r = run("search --quiet --out " + path(out) + " --resume");
        ASSERT_EQ(r.code, 0) << r.err;
        EXPECT_EQ(best(out)["value"], best("full")["value"]) << at;
        EXPECT_EQ(trace(out), trace("full")) << at;
    }
}

TEST_F(SearchCli, KilledMultiStartNloptResumesToTheSameResult) {
    // Multi-start runs checkpoint each evaluation as it happens, from their own threads.
    write("ms.json", R"({"optimizer": "nlopt:LN_SBPLX", "optimizer_settings": {"starts": 2},
                         "objective": {"kind": "single"}, "budget": {"evaluations": 400}, "robustness": {"starts": 5}})");
    ASSERT_EQ(run(search("full", "--config " + path("ms.json"))).code, 0);
    const std::string ckpt = path("k/checkpoint.jsonl");
    const CliRun killed =
        run_and_signal_when(search("k", "--config " + path("ms.json")), [&] { return lines_in(ckpt) >= 150; }, SIGKILL);
    ASSERT_EQ(killed.code, 128 + SIGKILL);
    ASSERT_FALSE(fs::exists(path("k/best.json")));
    ASSERT_EQ(run("search --quiet --out " + path("k") + " --resume").code, 0) << slurp(path("stderr"));
    EXPECT_EQ(best("k")["value"], best("full")["value"]);
    EXPECT_EQ(trace("k"), trace("full"));
}

TEST_F(SearchCli, BadConfigsExit2NamingTheField) {
    write("unknown.json", R"({"optimizer": "local-search", "colour": 1})");
    write("setting.json", R"({"optimizer": "local-search", "optimizer_settings": {"step": -1}})");
    write("budget.json", R"({"budget": {"evaluations": "many"}})");
    write("broken.json", R"({"optimizer": )");
    expect_one_line_error(run(search("x", "--config " + path("unknown.json"))), "colour: unknown key");
    expect_one_line_error(run(search("x", "--config " + path("setting.json"))), "optimizer_settings.step: must be");
    expect_one_line_error(run(search("x", "--config " + path("budget.json"))), "budget.evaluations: must be");
    expect_one_line_error(run(search("x", "--config " + path("broken.json"))), "not valid JSON");
    expect_one_line_error(run(search("x", "--optimizer nlopt:LN_NOPE")),
                          "--optimizer: unknown optimizer \"nlopt:LN_NOPE\" (did you mean \"nlopt:");
    expect_one_line_error(run(search("x", "--objective double")), "--objective: must be");
    expect_one_line_error(run("search --out " + path("empty") + " --resume"), "no search to resume");
    EXPECT_FALSE(fs::exists(path("x/best.json")));
    ASSERT_EQ(run(search("y", "--objective single --evaluations 3")).code, 0);
    expect_one_line_error(run(search("y", "--objective single --evaluations 3")), "already holds a search");
}

TEST_F(SearchCli, HandEditedCheckpointLinesAreInputErrors) {
    ASSERT_EQ(run(search("h", "--objective single --evaluations 3")).code, 0);
    const std::string ckpt = path("h/checkpoint.jsonl");
    std::istringstream in(slurp(ckpt));
    std::string header, record;
    std::getline(in, header);
    std::getline(in, record);
    auto with_key = [&](const std::string& key, const std::string& value) {
        json j = json::parse(record);
        j[key] = json::parse(value);
        return header + "\n" + j.dump() + "\n";
    };
    const std::pair<std::string, std::string> cases[] = {
        {"[1]\n" + record + "\n", "is not a droptort checkpoint"},  // was an uncaught type error (exit 1)
        {with_key("v", "\"high\""), "checkpoint.jsonl:2.v: must be a number"},
        {with_key("tg", "[-1]"), "checkpoint.jsonl:2.tg[0]: must be an integer in [0"},
        {with_key("tg", "{}"), "checkpoint.jsonl:2.tg: must be an array"},  // was an uncaught type error
        {with_key("i", "1.5"), "checkpoint.jsonl:2.i: must be an integer"},
        {with_key("colour", "1"), "checkpoint.jsonl:2.colour: unknown key"},
    };
    for (const auto& [text, needle] : cases) {
        write("h/checkpoint.jsonl", text);
        expect_one_line_error(run("search --quiet --out " + path("h") + " --resume --evaluations 5"), needle);
    }
}

TEST_F(SearchCli, FailedEvaluationsAreCountedAndTheSearchGoesOn) {
    // A time step 50 times the default blows droplets up (area or NaN); a gas constant of
    // nearly nothing with the clamp at 99% of pi R0^2 keeps the pressure clamped on every
    // step. Each such evaluation is infeasible and counted, and the search spends its budget.
  for (const char* params : {R"({"dt": 1e-3})", R"({"nRT": 1e-3, "area_clamp": 0.99})"}) {
    SCOPED_TRACE(params);
    std::filesystem::remove_all(path("u"));
    write("unstable.json", std::string(R"({"optimizer": "random-search", "objective": {"kind": "single"},
                               "budget": {"evaluations": 16}, "params": )") + params + "}");
    const CliRun r = run("search --medium " + path("m.json") + " --out " + path("u") + " --config " + path("unstable.json"));
    std::vector<std::string> rows = trace("u");
    ASSERT_EQ(rows.size(), 17u) << r.err;  // header + every evaluation of the budget
    long failed = 0;
    for (std::size_t k = 1; k < rows.size(); ++k) failed += rows[k].find(",failed,") != std::string::npos;
    EXPECT_GT(failed, 0);
    if (r.code == 0) {
        EXPECT_EQ(best("u")["failed_evaluations"].get<long>(), failed);
        EXPECT_NE(r.out.find(std::to_string(failed) + " failed"), std::string::npos) << r.out;
    } else {
        // Nothing feasible: a runtime failure that says how many evaluations failed.
        EXPECT_EQ(r.code, 1);
        EXPECT_NE(r.err.find(std::to_string(failed) + " of 16 failed"), std::string::npos) << r.err;
    }
    EXPECT_NE(r.err.find("failed)"), std::string::npos) << "the progress line counts failures: " << r.err;
  }
}

TEST_F(SearchCli, OptimizersListsEveryName) {
    const CliRun r = run("optimizers");
    ASSERT_EQ(r.code, 0);
    for (const char* n : {"local-search", "random-search", "nlopt:LN_COBYLA", "nlopt:LN_BOBYQA",
                          "nlopt:LN_NEWUOA_BOUND", "nlopt:LN_PRAXIS", "nlopt:LN_NELDERMEAD", "nlopt:LN_SBPLX",
                          "nlopt:GN_DIRECT_L", "nlopt:GN_CRS2_LM", "nlopt:GN_ISRES", "nlopt:GN_ESCH",
                          "nlopt:GN_MLSL_LDS", "nlopt:AUGLAG"})
        EXPECT_NE(r.out.find(n), std::string::npos) << n;
}

}  // namespace
}  // namespace droptort
