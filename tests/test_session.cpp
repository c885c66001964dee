// The library's search session and what it stands on: the same best.json as the command line,
// every optimizer's settings table round-tripping through best.json, composites made of registered
// optimizers, the one evaluation-record schema, the one default, and the errors that name the
// nearest valid name.
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "core/json_io.hpp"
#include "core/media_generators.hpp"
#include "core/nearest_name.hpp"
#include "search/eval_record.hpp"
#include "search/registry.hpp"
#include "search/search_config.hpp"
#include "search/search_session.hpp"
#include "test_helpers.hpp"

namespace droptort {
namespace {

using nlohmann::json;

class Session : public test::CliTest {
protected:
    void SetUp() override {
        CliTest::SetUp();
        ASSERT_EQ(run("generate --porosity 0.8 --seed 2 --out " + path("m.json")).code, 0);
    }
    Medium medium() const { return medium_from_json(json::parse(slurp(path("m.json"))), "m.json"); }
    static json without_wall(json j) {
        j.erase("wall_seconds");
        return j;
    }
};

// A few starts and a small held-out report: what the session returns, not how good it is.
SearchConfig small_config(const std::string& optimizer, long evaluations) {
    SearchConfig c;
    c.optimizer = optimizer;
    c.objective = test::robust_objective(3, 2);
    c.robustness.starts = 3;
    c.evaluations = evaluations;
    c.seed = 4;
    return c;
}

TEST_F(Session, GivesTheBestJsonOfTheCommandLine) {
    for (const char* optimizer : {"ramp-search", "pagmo:cmaes"}) {
        SearchConfig c = small_config(optimizer, 41);  // the start, then 2 islands x 20
        if (c.optimizer == "ramp-search") c.optimizer_settings = {{"samples", 12}, {"elites", 2}, {"refine", 9}, {"batch", 3}};
        else c.optimizer_settings = {{"islands", 2}, {"population", 6}};  // multi-start children too
        write("c.json", search_config_to_json(c).dump());
        const std::string out = std::string("cli-") + (c.optimizer == "ramp-search" ? "ramp" : "cmaes");
        ASSERT_EQ(run("search --quiet --medium " + path("m.json") + " --config " + path("c.json") + " --out " + path(out)).code, 0)
            << slurp(path("stderr"));
        SearchSession s(c, medium());
        std::vector<EvalRecord> trace;
        s.set_hooks({[&](const EvalRecord& r) { trace.push_back(r); }, nullptr});
        const SearchOutcome o = s.run();
        EXPECT_EQ(without_wall(s.best_json(o)), without_wall(json::parse(slurp(path(out + "/best.json"))))) << optimizer;
        ASSERT_EQ(trace.size(), 41u);
        std::string csv = trace_csv_header();
        for (const EvalRecord& r : trace) csv += trace_csv_row(r);
        // The trace the CLI wrote is the session's, row by row (wall-clock column aside).
        std::istringstream a(csv), b(slurp(path(out + "/trace.csv")));
        for (std::string la, lb; std::getline(a, la) && std::getline(b, lb);) {
            auto drop_wall = [](const std::string& l) {
                const auto p = l.find(',', l.find(',') + 1);
                return l.substr(0, p) + l.substr(l.find(',', p + 1));
            };
            EXPECT_EQ(drop_wall(la), drop_wall(lb));
        }
        EXPECT_EQ(o.level("1e-3")->mean, s.best_json(o)["robustness"][2]["mean"].get<double>());
        EXPECT_TRUE(o.level("inlet")->inlet);
        EXPECT_EQ(o.level("1e-2"), nullptr);
    }
}

TEST_F(Session, StopRequestAndResumeGiveTheUninterruptedOutcome) {
    SearchConfig c = small_config("path-guided", 30);
    SearchSession whole(c, medium());
    const SearchOutcome w = whole.run();
    // A run stopped from another thread after some evaluations, resumed from its records.
    SearchSession first(c, medium());
    std::vector<EvalRecord> records;
    first.set_hooks({nullptr, [&](const EvalRecord& r) {
                         records.push_back(r);
                         if (records.size() == 11) first.request_stop();
                     }});
    const SearchOutcome f = first.run();
    EXPECT_EQ(f.stop_reason, "interrupted");
    EXPECT_LT(f.evaluations, 30);
    EXPECT_EQ(first.progress().evaluations, f.evaluations);
    SearchSession second(c, medium());
    second.resume(records);
    const SearchOutcome s = second.run();
    EXPECT_EQ(second.progress().resumed, static_cast<long>(records.size()));
    EXPECT_EQ(without_wall(second.best_json(s)), without_wall(whole.best_json(w)));
}

// The table drives parsing, validation and the settings written back: every optimizer's
// settings read back from a best.json make the same optimizer, and its listed defaults are the
// settings it runs with.
TEST(Registry, EverySettingsTableRoundTripsThroughBestJson) {
    const Medium m = test::random_medium(0.85, 3);
    for (const OptimizerSpec& spec : optimizer_specs()) {
        SearchConfig c;
        c.optimizer = spec.name;
        c.objective = test::single_objective();
        c.robustness.starts = 1;
        c.robustness.epsilons = {1e-3};
        c.robustness.inlet = false;
        c.evaluations = 2;
        SearchSession s(c, m);
        const json written = s.best_json(s.run())["optimizer"];
        ASSERT_EQ(written["name"], spec.name);
        const json settings = written["settings"];
        EXPECT_EQ(make_optimizer(spec.name, settings)->settings(), settings) << spec.name;
        json defaults = json::object();
        for (const SettingInfo& i : spec.settings()) {
            defaults[i.name] = i.default_value;
            EXPECT_FALSE(i.doc.empty()) << spec.name << "." << i.name;
            EXPECT_FALSE(i.range.empty()) << spec.name << "." << i.name;
        }
        for (auto it = settings.begin(); it != settings.end(); ++it)
            EXPECT_EQ(defaults.value(it.key(), json()), it.value()) << spec.name << "." << it.key();
        EXPECT_FALSE(spec.summary.empty() || spec.description.empty() || spec.family.empty()) << spec.name;
    }
}

// Composite methods are compositions of registered optimizers: the ramp search with empty
// phases 1 and 2 is its polish, the registered path-guided search, evaluation for evaluation.
TEST(Registry, TheRampSearchsPolishIsTheRegisteredPathGuidedSearch) {
    const TortuosityObjective obj(test::random_medium(0.8, 2), SimParams{}, test::robust_objective(3), 5);
    auto trace_of = [&](const std::string& name, const json& settings) {
        Budget b;
        b.max_evaluations = 25;
        Evaluator ev(obj, b);
        std::vector<std::string> rows;
        ev.set_sink([&](const EvalRecord& r) { rows.push_back(std::to_string(r.hash) + " " + std::to_string(r.e.value)); });
        ev.evaluate_start();
        make_optimizer(name, settings)->run(ev, 5);
        return rows;
    };
    const auto polish = trace_of("path-guided", {{"batch", 3}, {"relocate", 0.5}});
    EXPECT_EQ(trace_of("ramp-search", {{"batch", 3}, {"relocate", 0.5}, {"samples", 0}, {"elites", 1}}), polish);
    EXPECT_EQ(polish.size(), 25u);
}

TEST(Registry, SettingsThatDoNotApplyAreErrorsNamingThem) {
    EXPECT_THROW(make_optimizer("nlopt:LN_COBYLA", {{"population", 10}}), InputError);
    EXPECT_NO_THROW(make_optimizer("nlopt:GN_ISRES", {{"population", 10}}));
    try {
        make_optimizer("nlopt:LN_BOBYQA", {{"local_algorithm", "LN_COBYLA"}});
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(e.field(), "optimizer_settings.local_algorithm");
        EXPECT_NE(std::string(e.what()).find("applies only with an algorithm with a subsidiary"), std::string::npos) << e.what();
    }
    try {
        objective_settings_from_json({{"kind", "single"}, {"starts", 16}}, "objective");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(e.field(), "objective.starts");
    }
    try {
        make_optimizer("map-elites", {{"stepp", 0.1}});
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(e.field(), "optimizer_settings.stepp");
        EXPECT_NE(std::string(e.what()).find("did you mean \"step\"?"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("valid: batch, bins"), std::string::npos) << e.what();
    }
    EXPECT_EQ(nearest_name("cmaes", {"local-search", "pagmo:cmaes", "pagmo:xnes"}), "pagmo:cmaes");
    EXPECT_EQ(nearest_name("serch", {"generate", "search", "sweep"}), "search");
    EXPECT_EQ(nearest_name("zzzzzz", {"generate", "search", "sweep"}), "");
}

// One schema for the record: the checkpoint's JSON, the spill's bytes and the trace's columns
// all follow from search/eval_record_fields.inl.
TEST(EvalRecordSchema, JsonSpillAndCsvCarryTheSameRecord) {
    EvalRecord r;
    r.index = 7;
    r.stream = 2;
    r.local = 3;
    r.wall = 1.25;
    r.hash = 0xfedcba9876543210ull;
    r.best = NAN;
    r.e.value = 1.0 / 3.0;
    r.e.fitness = 0.0;
    r.e.feasible = false;
    r.e.status = "stuck";
    r.e.tortuosity = 2.5;
    r.e.porosity = 0.7;
    r.e.violation = 0.01;
    r.e.stuck_fraction = 0.5;
    r.e.failed = 1;
    r.e.steps = 123456;
    r.e.touched_grains = {1, 4, 9};
    r.e.shortcut = "stopped";
    const EvalRecord j = record_from_json(json::parse(record_to_json(r).dump()), "r");
    std::FILE* f = std::tmpfile();
    write_record(f, r);
    std::rewind(f);
    EvalRecord b;
    ASSERT_TRUE(read_record(f, b));
    EvalRecord none;
    EXPECT_FALSE(read_record(f, none));
    std::fclose(f);
    for (const EvalRecord* x : {static_cast<const EvalRecord*>(&j), static_cast<const EvalRecord*>(&b)}) {
        EXPECT_EQ(record_to_json(*x), record_to_json(r));
        EXPECT_EQ(trace_csv_row(*x), trace_csv_row(r));
        EXPECT_EQ(x->e.touched_grains, r.e.touched_grains);
    }
    EXPECT_FALSE(j.replayed);  // not a checkpoint field
    EXPECT_EQ(trace_csv_header(),
              "evaluation,stream,wall_seconds,value,best_so_far,fitness,feasible,status,porosity,tortuosity,"
              "stuck_fraction,steps,shortcut\n");
    EXPECT_EQ(trace_csv_row(r), "7,2,1.250,0.33333333333333331,nan,0,0,stuck,0.69999999999999996,2.5,0.5,123456,stopped\n");
    std::size_t columns = 0;
    for (const RecordField& field : record_fields()) columns += field.csv;
    EXPECT_EQ(columns, 13u);
}

TEST_F(Session, TheDefaultSearchIsOneConfig) {
    const test::CliRun r = run("search --print-config");
    ASSERT_EQ(r.code, 0) << r.err;
    SearchConfig d;
    resolve_optimizer_settings(d);
    EXPECT_EQ(json::parse(r.out), search_config_to_json(d));
    EXPECT_EQ(json::parse(slurp(std::string(DROPTORT_SOURCE_DIR) + "/experiments/configs/search-default.json")),
              json::parse(r.out))
        << "the main job's config is the printed default";
    // Flags resolve into the printed config, so it shows what a run would do.
    const test::CliRun f = run("search --print-config --optimizer path-guided --starts 4 --time 60");
    ASSERT_EQ(f.code, 0) << f.err;
    const json p = json::parse(f.out);
    EXPECT_EQ(p["optimizer_settings"]["ahead"], 0.5);
    EXPECT_EQ(p["objective"]["starts"], 4);
    EXPECT_EQ(p["budget"]["evaluations"], kUnlimitedEvaluations);  // a time budget alone
}

TEST_F(Session, UnknownNamesGetTheNearestValidOne) {
    expect_one_line_error(run("serch --porosity 0.7"), "unknown command \"serch\" (did you mean \"search\"?)");
    expect_one_line_error(run("search --startz 4"), "unknown flag --startz for search (did you mean \"--starts\"?)");
    expect_one_line_error(run("search --optimizer cmaes --out " + path("x")),
                                "--optimizer: unknown optimizer \"cmaes\" (did you mean \"pagmo:cmaes\"?)");
    write("k.json", R"({"budgett": {"evaluations": 3}})");
    expect_one_line_error(run("search --config " + path("k.json") + " --out " + path("x")),
                                "budgett: unknown key (did you mean \"budget\"?)");
    write("s.json", R"({"optimizer_settings": {"sampels": 3}})");
    expect_one_line_error(run("search --config " + path("s.json") + " --out " + path("x")),
                                "optimizer_settings.sampels: unknown setting (did you mean \"samples\"?)");
    expect_one_line_error(run("search --objective single --starts 16 --out " + path("x")),
                                "--starts: is not used with these settings (it applies only with kind robust)");
    expect_one_line_error(run("optimizers ramp-serch"), "unknown optimizer \"ramp-serch\" (did you mean \"ramp-search\"?)");
    EXPECT_FALSE(std::filesystem::exists(path("x")));
    const test::CliRun o = run("optimizers ramp-search");
    ASSERT_EQ(o.code, 0) << o.err;
    for (const char* s : {"samples", "interleave", "relocate", "an integer in [1, 4096]", "Settings"})
        EXPECT_NE(o.out.find(s), std::string::npos) << s;
    const test::CliRun j = run("optimizers path-guided --json");
    ASSERT_EQ(j.code, 0) << j.err;
    EXPECT_EQ(json::parse(j.out)["settings"].size(), 9u);
}

}  // namespace
}  // namespace droptort
