// droptort sweep end to end: outputs, thread-count independence, resume after a kill.
#include <nlohmann/json.hpp>

#include <sstream>

#include "cli_runner.hpp"

namespace droptort {
namespace {

using nlohmann::json;
using test::CliRun;
namespace fs = std::filesystem;

class SweepCli : public test::CliTest {
protected:
    void SetUp() override {
        CliTest::SetUp();
        write("tiny.json", R"({"porosities": [0.6, 0.8], "media": 3, "droplets": 4, "averaging_chunk": 2,
            "fig3": {"droplets": 5}, "fig5": {"porosity": 0.8},
            "sensitivity": {"media": 1, "droplets": 3, "dt": [2e-5, 4e-5], "path_sample_interval": [1, 10]}})");
        write("medium.json", R"({"porosities": [0.6, 0.75, 0.9], "media": 20, "droplets": 6,
            "fig3": {"droplets": 0}, "fig5": {"porosity": 0}, "sensitivity": {"media": 0}})");
    }
    json summary(const std::string& out) const { return json::parse(slurp(path(out + "/summary.json"))); }
};

TEST_F(SweepCli, TinySweepWritesEveryOutput) {
    const CliRun r = run("sweep --quiet --config " + path("tiny.json") + " --out " + path("s"));
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* f : {"summary.json", "fig4/droplets.csv", "fig4/media.csv", "fig7/averages.csv",
                          "fig3/occupancy.png", "fig5/area.csv", "sensitivity/paired.csv"})
        EXPECT_TRUE(fs::exists(path(std::string("s/") + f))) << f;
    const json s = summary("s");
    ASSERT_EQ(s["per_porosity"].size(), 2u);
    for (const auto& p : s["per_porosity"]) {
        EXPECT_EQ(p["media"], 3);
        EXPECT_EQ(p["droplets"], 12);
        EXPECT_EQ(p["exited"].get<long>() + p["stuck"].get<long>() + p["failed"].get<long>(), 12);
    }
    EXPECT_GT(s["bond"]["equilibrium"].get<double>(), 0.0);
    EXPECT_EQ(s["sensitivity"]["variants"].size(), 4u);
    // The reference variant pairs with itself exactly.
    EXPECT_EQ(s["sensitivity"]["variants"][0]["mean_difference"].get<double>(), 0.0);
    // 2 porosities x 3 media x 4 droplets + header.
    const std::string csv = slurp(path("s/fig4/droplets.csv"));
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 25);
}

TEST_F(SweepCli, OneAndTwoThreadsGiveIdenticalOutput) {
    ASSERT_EQ(run("sweep --quiet --threads 1 --config " + path("tiny.json") + " --out " + path("a")).code, 0);
    ASSERT_EQ(run("sweep --quiet --threads 2 --config " + path("tiny.json") + " --out " + path("b")).code, 0);
    for (const char* f : {"fig4/droplets.csv", "fig4/media.csv", "fig7/averages.csv", "fig5/area.csv",
                          "sensitivity/paired.csv"})
        EXPECT_EQ(slurp(path(std::string("a/") + f)), slurp(path(std::string("b/") + f))) << f;
    json sa = summary("a"), sb = summary("b");
    sa.erase("sweep_seconds_this_run");
    sb.erase("sweep_seconds_this_run");
    EXPECT_EQ(sa, sb);
}

TEST_F(SweepCli, ResumedSweepEqualsAnUninterruptedOne) {
    ASSERT_EQ(run("sweep --quiet --config " + path("medium.json") + " --out " + path("full")).code, 0);
    // Killed once 1, 10, 20, 35 and 50 of the 60 media are checkpointed; the first part is
    // killed twice (at 10, then again at 35 while resuming).
    for (const std::vector<long>& kills : std::vector<std::vector<long>>{{1}, {10, 35}, {20}, {50}}) {
        const std::string out = "part" + std::to_string(kills.front());
        const std::string ckpt = path(out + "/checkpoint.jsonl");
        const std::string cmd = "sweep --quiet --config " + path("medium.json") + " --out " + path(out);
        for (long at : kills) {
            const CliRun killed = run_and_signal_when(cmd, [&] { return lines_in(ckpt) >= at; }, SIGKILL);
            ASSERT_EQ(killed.code, 128 + SIGKILL);
            ASSERT_FALSE(fs::exists(path(out + "/summary.json"))) << "the sweep finished before the kill at " << at;
        }
        const CliRun r = run(cmd);
        ASSERT_EQ(r.code, 0) << r.err;
        EXPECT_EQ(slurp(path(out + "/fig4/droplets.csv")), slurp(path("full/fig4/droplets.csv"))) << out;
        EXPECT_EQ(summary(out)["per_porosity"], summary("full")["per_porosity"]) << out;
        EXPECT_EQ(summary(out)["fits"], summary("full")["fits"]) << out;
    }
}

TEST_F(SweepCli, HandEditedCheckpointLinesAreInputErrors) {
    const std::string cmd = "sweep --quiet --config " + path("tiny.json") + " --out " + path("h");
    ASSERT_EQ(run(cmd).code, 0);
    const std::string ckpt = path("h/checkpoint.jsonl");
    const std::string good = slurp(ckpt);
    const std::string first = good.substr(0, good.find('\n'));
    auto edited = [&](const std::string& from, const std::string& to) {
        std::string line = first;
        const auto p = line.find(from);
        EXPECT_NE(p, std::string::npos) << from;
        return line.replace(p, from.size(), to) + "\n";
    };
    auto with_key = [&](const std::string& key, const std::string& value) {
        json j = json::parse(first);
        j[key] = json::parse(value);
        return j.dump() + "\n";
    };
    // A porosity index outside the config (was an out-of-bounds write), a medium index, a
    // repeated medium, a droplet row of the wrong shape or type.
    const std::pair<std::string, std::string> cases[] = {
        {with_key("i", "99"), ".i: must be a porosity index in [0, 1]"},
        {with_key("j", "-7"), ".j: must be a medium index in [0, 2]"},
        {with_key("i", "\"0\""), ".i: must be an integer"},
        {first + "\n" + first + "\n", "repeats medium"},
        {edited("[\"", "[7,\""), "droplets[0]: must be an array of 9 values"},
        {edited("\"droplets\":[", "\"droplets\":[[1,2,3,4,5,6,7,8,9],"), "droplets[0][0]: must be \"exited\""},
    };
    for (const auto& [text, needle] : cases) {
        write("h/checkpoint.jsonl", text);
        expect_one_line_error(run(cmd), needle);
    }
}

TEST_F(SweepCli, UnstableParametersGiveFailedDropletsNotNaN) {
    // Damping far beyond the explicit integrator's stability limit: the ring blows up in a few steps.
    write("unstable.json", R"({"porosities": [0.8], "media": 2, "droplets": 3, "params": {"kd": 1e7},
        "fig3": {"droplets": 0}, "fig5": {"porosity": 0}, "sensitivity": {"media": 0}})");
    const CliRun r = run("sweep --quiet --config " + path("unstable.json") + " --out " + path("u"));
    ASSERT_EQ(r.code, 0) << r.err;
    const json p = summary("u")["per_porosity"][0];
    EXPECT_EQ(p["droplets"], 6);
    EXPECT_EQ(p["failed"].get<long>(), 6);
    EXPECT_EQ(p["exited"].get<long>() + p["stuck"].get<long>() + p["failed"].get<long>(), 6);
    // No NaN reaches the summary: a porosity without exited droplets has a null mean.
    EXPECT_TRUE(p["mean_tortuosity"].is_null());
    EXPECT_EQ(slurp(path("u/summary.json")).find("NaN"), std::string::npos);
}

TEST_F(SweepCli, BadConfigsAndAnotherSweepInTheFolder) {
    write("bad.json", R"({"porosities": [0.5, 1.2]})");
    write("unknown.json", R"({"media": 2, "colour": 1})");
    expect_one_line_error(run("sweep --config " + path("bad.json") + " --out " + path("x")), "porosities[1]: must be in (0, 1)");
    expect_one_line_error(run("sweep --config " + path("unknown.json") + " --out " + path("x")), "colour: unknown key");
    ASSERT_EQ(run("sweep --quiet --config " + path("tiny.json") + " --out " + path("y")).code, 0);
    expect_one_line_error(run("sweep --config " + path("medium.json") + " --out " + path("y")), "another config");
}

// Paired variants (issue 15): every variant on the same media and starts as the reference.
class SweepVariants : public SweepCli {
protected:
    void SetUp() override {
        SweepCli::SetUp();
        const std::string common = R"("porosities": [0.7, 0.9], "media": 3, "droplets": 4,
            "fig3": {"droplets": 0}, "fig5": {"porosity": 0}, "sensitivity": {"media": 0})";
        write("plain.json", "{" + common + "}");
        write("coarse.json", "{" + common + R"(, "params": {"dt": 4e-5}})");
        write("paired.json", "{" + common + R"(, "variants": [{"name": "same", "params": {}},
            {"name": "dt=4e-5", "params": {"dt": 4e-5}}, {"name": "dt=1e-5", "params": {"dt": 1e-5}}]})");
    }
    // mean_tortuosity per medium of one variant in a media table (variant column first or absent)
    std::vector<std::string> means(const std::string& file, const std::string& variant) const {
        std::vector<std::string> out;
        std::istringstream in(slurp(path(file)));
        std::string line;
        std::getline(in, line);
        while (std::getline(in, line)) {
            std::vector<std::string> cells;
            std::stringstream ls(line);
            for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
            if (!variant.empty() && cells[0] != variant) continue;
            out.push_back(std::to_string(std::stod(cells[variant.empty() ? 10 : 9])));
        }
        return out;
    }
};

TEST_F(SweepVariants, VariantsRunOnTheReferencesMediaAndStarts) {
    ASSERT_EQ(run("sweep --quiet --config " + path("plain.json") + " --out " + path("plain")).code, 0);
    ASSERT_EQ(run("sweep --quiet --config " + path("coarse.json") + " --out " + path("coarse")).code, 0);
    const CliRun r = run("sweep --quiet --config " + path("paired.json") + " --out " + path("paired"));
    ASSERT_EQ(r.code, 0) << r.err;
    // Adding variants leaves the reference's outputs as they were.
    EXPECT_EQ(slurp(path("paired/fig4/droplets.csv")), slurp(path("plain/fig4/droplets.csv")));
    EXPECT_EQ(summary("paired")["per_porosity"], summary("plain")["per_porosity"]);
    // A variant is the sweep one would run with its params: same media, same starts.
    EXPECT_EQ(means("paired/variants/media.csv", "dt=4e-5"), means("coarse/fig4/media.csv", ""));
    EXPECT_EQ(means("paired/variants/media.csv", "reference"), means("plain/fig4/media.csv", ""));
    const json v = summary("paired")["variants"];
    ASSERT_EQ(v["list"].size(), 4u);
    for (const auto& p : v["list"][1]["per_porosity"]) {  // "same": the reference's params
        EXPECT_EQ(p["difference"].get<double>(), 0.0);
        EXPECT_EQ(p["se_difference"].get<double>(), 0.0);
        EXPECT_EQ(p["exited_only_in_variant"].get<long>() + p["exited_only_in_reference"].get<long>(), 0);
    }
    for (const auto& p : v["list"][2]["per_porosity"]) {
        EXPECT_EQ(p["droplets"], 12);
        EXPECT_LE(p["both_exited_pairs"].get<long>(), p["exited"].get<long>());
    }
    // dt 4e-5, 2e-5, 1e-5: a ladder of ratio 2, extrapolated at each porosity.
    ASSERT_EQ(v["richardson"].size(), 2u);
    for (const auto& rr : v["richardson"]) {
        EXPECT_EQ(rr["ratio"].get<double>(), 2.0);
        EXPECT_EQ(rr["levels"].size(), 3u);
        EXPECT_TRUE(rr["limit_first_order"].is_number());
    }
    const std::string csv = slurp(path("paired/variants/richardson.csv"));
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 2 * 3);
    const std::string table = slurp(path("paired/variants/table.csv"));
    EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 1 + 4 * 2);
}

TEST_F(SweepVariants, ResumedAndTwoThreadVariantSweepsEqualAnUninterruptedOne) {
    const std::string cfg = " --config " + path("paired.json");
    ASSERT_EQ(run("sweep --quiet --threads 1" + cfg + " --out " + path("full")).code, 0);
    const std::string cmd = "sweep --quiet --threads 2" + cfg + " --out " + path("part");
    const CliRun killed = run_and_signal_when(cmd, [&] { return lines_in(path("part/checkpoint.jsonl")) >= 9; }, SIGKILL);
    ASSERT_EQ(killed.code, 128 + SIGKILL);
    ASSERT_FALSE(fs::exists(path("part/summary.json")));
    ASSERT_EQ(run(cmd).code, 0);
    for (const char* f : {"variants/table.csv", "variants/media.csv", "variants/richardson.csv", "fig4/droplets.csv"})
        EXPECT_EQ(slurp(path(std::string("part/") + f)), slurp(path(std::string("full/") + f))) << f;
    EXPECT_EQ(summary("part")["variants"], summary("full")["variants"]);
}

TEST_F(SweepVariants, BadVariantsAndCheckpointLinesAreOneLineErrors) {
    auto config_with = [&](const std::string& variants) {
        write("v.json", R"({"porosities": [0.9], "media": 1, "droplets": 1, "fig3": {"droplets": 0},
            "fig5": {"porosity": 0}, "sensitivity": {"media": 0}, "variants": )" + variants + "}");
        return run("sweep --config " + path("v.json") + " --out " + path("vo"));
    };
    expect_one_line_error(config_with(R"({"name": "a"})"), "variants: must be an array");
    expect_one_line_error(config_with(R"([{"params": {}}])"), "variants[0].name: must be a unique name");
    expect_one_line_error(config_with(R"([{"name": "a", "params": {}}, {"name": "a", "params": {}}])"),
                          "variants[1].name: must be a unique name");
    expect_one_line_error(config_with(R"([{"name": "reference", "params": {}}])"), "not \"reference\"");
    expect_one_line_error(config_with(R"([{"name": "a,b", "params": {}}])"), "without comma");
    expect_one_line_error(config_with(R"([{"name": "a"}])"), "variants[0].params");
    expect_one_line_error(config_with(R"([{"name": "a", "params": 3}])"), "must be an object of parameters or a preset file name");
    expect_one_line_error(config_with(R"([{"name": "a", "params": {"dt": -1}}])"), "variants[0].params.dt: must be in (0, 0.01]");
    expect_one_line_error(config_with(R"([{"name": "a", "params": {"colour": 1}}])"), "variants[0].params.colour: unknown key");
    expect_one_line_error(config_with(R"([{"name": "a", "params": {}, "colour": 1}])"), "variants[0].colour: unknown key");
    expect_one_line_error(config_with(R"([{"name": "a", "params": "missing.json"}])"), "missing.json");
    // A checkpoint line of a variant the config does not have.
    const std::string cmd = "sweep --quiet --config " + path("paired.json") + " --out " + path("h");
    ASSERT_EQ(run(cmd).code, 0);
    json line = json::parse(slurp(path("h/checkpoint.jsonl")).substr(0, slurp(path("h/checkpoint.jsonl")).find('\n')));
    line["v"] = 4;
    write("h/checkpoint.jsonl", line.dump() + "\n");
    expect_one_line_error(run(cmd), ".v: must be a variant index in [0, 3]");
}

}  // namespace
}  // namespace droptort
