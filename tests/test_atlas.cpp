// droptort atlas end to end: a small grid's table and files, resume after a kill to the
// uninterrupted result, the minimum-gap constraint on every exported layout, T_chain, and bad
// grid specifications named in one line.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "cli_runner.hpp"
#include "core/json_io.hpp"
#include "core/medium.hpp"
#include "experiments/atlas/atlas.hpp"

namespace droptort {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// A cheap search: few starts, a short ramp search, a small held-out report.
constexpr const char* kSearch =
    R"("search": {"objective": {"starts": 2, "inlet_starts": 2},
                  "optimizer_settings": {"samples": 6, "elites": 1, "refine": 6, "batch": 2}},
       "held_out": {"starts": 3}, "reference": {"media": 2, "droplets": 3})";

class AtlasCli : public test::CliTest {
protected:
    std::string atlas(const std::string& cfg, const std::string& out) const {
        return "atlas --quiet --config " + path(cfg) + " --out " + path(out);
    }
    // atlas.csv without its wall-clock column.
    std::vector<std::string> table(const std::string& out) const {
        std::vector<std::string> rows;
        std::istringstream in(slurp(path(out + "/atlas.csv")));
        for (std::string line; std::getline(in, line);) {
            std::vector<std::string> cols;
            std::istringstream l(line);
            for (std::string c; std::getline(l, c, ',');) cols.push_back(c);
            if (cols.size() > 10) cols.erase(cols.begin() + 10);  // wall_seconds
            std::string joined;
            for (const auto& c : cols) joined += c + ",";
            rows.push_back(joined);
        }
        return rows;
    }
};

TEST_F(AtlasCli, ASmallGridWritesEveryCellsBestLayoutAndTheTable) {
    write("a.json", std::string(R"({"porosities": [0.85], "radii": [0.08], "boundaries": ["periodic", "walls"],
                                   "budget": {"evaluations": 14}, )") + kSearch + "}");
    const test::CliRun r = run(atlas("a.json", "a"));
    ASSERT_EQ(r.code, 0) << r.err;
    const auto rows = table("a");
    ASSERT_EQ(rows.size(), 3u);  // header + 2 cells x 1 seed
    for (const char* cell : {"phi0.85-r0.080-periodic", "phi0.85-r0.080-walls"}) {
        const std::string dir = std::string("a/cells/") + cell;
        ASSERT_TRUE(fs::exists(path(dir + "/seed-1/best.json"))) << cell;
        EXPECT_TRUE(fs::exists(path(dir + "/seed-1/best.png"))) << cell;
        const json best = json::parse(slurp(path(dir + "/seed-1/best.json")));
        EXPECT_EQ(best["evaluations"], 14);
        EXPECT_EQ(best["robustness"].size(), 2u);  // eps 1e-3 and the inlet
        // T_chain of the cell's start medium, as the yardstick defines it.
        const Medium m = medium_from_json(json::parse(slurp(path(dir + "/medium.json"))), "m");
        const json summary = json::parse(slurp(path("a/summary.json")));
        for (const json& s : summary["cells"])
            if (s["cell"] == cell) {
                EXPECT_DOUBLE_EQ(s["t_chain"].get<double>(), t_chain(m, 0.02, 0.0));
                EXPECT_TRUE(s["random_mean_t"].is_number()) << s;
                EXPECT_GT(s["heldout_median"].get<double>(), 0.0);
            }
    }
    EXPECT_NE(slurp(path("a/atlas.md")).find("| phi0.85-r0.080-walls |"), std::string::npos);
    // The same command again finds everything done and writes the same table.
    ASSERT_EQ(run(atlas("a.json", "a")).code, 0);
    EXPECT_EQ(table("a"), rows);
}

TEST_F(AtlasCli, AKilledAtlasResumesToTheUninterruptedResult) {
    write("k.json", std::string(R"({"cells": [{"porosity": 0.85, "radius": 0.08, "seeds": [1, 2]},
                                              {"porosity": 0.9, "radius": 0.08, "boundary": "walls"}],
                                   "budget": {"evaluations": 12}, )") + kSearch + "}");
    ASSERT_EQ(run(atlas("k.json", "whole")).code, 0) << slurp(path("stderr"));
    const std::string ckpt = path("killed/checkpoint.jsonl");
    const test::CliRun k = run_and_signal_when(atlas("k.json", "killed"), [&] { return lines_in(ckpt) >= 3; }, SIGKILL);
    EXPECT_EQ(k.code, 128 + SIGKILL);
    // The killed atlas's tables hold its finished runs, each row as the whole atlas has it: each
    // table all the checkpoint's runs, or all but the last if the kill came between its line and
    // that table's rewrite.
    const auto partial = table("killed"), whole = table("whole");
    std::size_t checkpointed = 0;
    {
        std::istringstream in(slurp(ckpt));
        for (std::string line; std::getline(in, line);)
            if (line.find("\"kind\":\"run\"") != std::string::npos) ++checkpointed;
    }
    const auto current = [&](std::size_t n) { return n == checkpointed || n + 1 == checkpointed; };
    ASSERT_GE(partial.size(), 1u);
    EXPECT_TRUE(current(partial.size() - 1)) << partial.size() - 1 << " rows, " << checkpointed << " runs";
    for (const std::string& row : partial) EXPECT_NE(std::find(whole.begin(), whole.end(), row), whole.end()) << row;
    const json s = json::parse(slurp(path("killed/summary.json")));
    EXPECT_TRUE(current(s["runs_finished"].get<std::size_t>())) << s["runs_finished"];
    EXPECT_EQ(s["runs_planned"], 3);
    const std::string md = slurp(path("killed/atlas.md"));
    const std::size_t of = md.find(" of 3 runs finished");
    ASSERT_NE(of, std::string::npos) << md;
    EXPECT_TRUE(current(std::stoul(md.substr(md.rfind('*', of) + 1)))) << md;
    const test::CliRun r = run("atlas --quiet --resume --out " + path("killed"));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(table("killed"), table("whole"));
    EXPECT_EQ(slurp(path("killed/atlas.md")), slurp(path("whole/atlas.md")));
    EXPECT_EQ(json::parse(slurp(path("killed/cells/phi0.85-r0.080-periodic/seed-2/best.json")))["medium"],
              json::parse(slurp(path("whole/cells/phi0.85-r0.080-periodic/seed-2/best.json")))["medium"]);
    // Another config for the same folder is refused.
    write("other.json", R"({"cells": [{"porosity": 0.8, "radius": 0.08}], "budget": {"evaluations": 5}})");
    expect_one_line_error(run(atlas("other.json", "killed")), "holds an atlas with another config");
}

TEST_F(AtlasCli, TheMinimumGapHoldsOnEveryExportedLayout) {
    write("g.json", std::string(R"({"cells": [{"porosity": 0.85, "radius": 0.05, "gap": 0.13, "seeds": [1, 2]},
                                              {"porosity": 0.85, "radius": 0.05, "gap": 0.13, "boundary": "walls"}],
                                   "budget": {"evaluations": 20}, )") + kSearch + "}");
    ASSERT_EQ(run(atlas("g.json", "g")).code, 0) << slurp(path("stderr"));
    int checked = 0;
    for (const auto& e : fs::recursive_directory_iterator(path("g/cells"))) {
        if (e.path().filename() != "best.json" && e.path().filename() != "medium.json") continue;
        json j = json::parse(slurp(e.path().string()));
        if (j.contains("medium")) {
            EXPECT_EQ(j["objective"]["settings"]["min_gap"].get<double>(), 0.13 * 0.05);
            j = j["medium"];
        }
        const Medium m = medium_from_json(j, e.path().string());
        EXPECT_GE(min_surface_gap(m), 0.13 * 0.05 * (1.0 - 1e-9)) << e.path();
        ++checked;
    }
    EXPECT_EQ(checked, 5);  // 2 start media, 3 best layouts
}

TEST_F(AtlasCli, BadGridSpecificationsNameTheField) {
    int n = 0;
    auto bad = [&](const std::string& text, const std::string& needle) {
        write("bad.json", text);
        const std::string out = "bad" + std::to_string(n++);
        expect_one_line_error(run(atlas("bad.json", out)), needle);
        EXPECT_FALSE(fs::exists(path(out))) << needle;  // nothing written
    };
    bad(R"({"porosities": [1.2], "radii": [0.05]})", "porosities[0]: must be in (0, 0.99] (got 1.2)");
    bad(R"({"porosities": [0.7]})", "radii: the grid needs both porosities and radii");
    bad(R"({"porosities": [0.7], "radii": [0.05], "boundaries": ["wall"]})",
        "boundaries[0]: must be \"periodic\" or \"walls\" (got \"wall\")");
    bad(R"({"cells": [{"radius": 0.05}]})", "cells[0].porosity: is required");
    bad(R"({"cells": [{"porosity": 0.7, "radius": 0.05, "boundry": "walls"}]})",
        "cells[0].boundry: unknown key (did you mean \"boundary\"?)");
    bad(R"({"cells": [{"porosity": 0.7, "radius": 0.05}], "budget": {}})",
        "budget: needs evaluations, seconds or cpu_seconds");
    bad(R"({"cells": [{"porosity": 0.7, "radius": 0.05}], "budget": {"cpu_seconds": -1}})",
        "budget.cpu_seconds: must be in [0, 1e8] (0: none)");
    bad(R"({"cells": [{"porosity": 0.7, "radius": 0.05}], "search": {"seed": 3}})", "search.seed: is set by the atlas");
    bad(R"({"cells": [{"porosity": 0.7, "radius": 0.05}], "search": {"optimizer": "ramp-serch"}})",
        "did you mean \"ramp-search\"?");
    bad(R"({"cells": [{"porosity": 0.7, "radius": 0.05, "seeds": [1, 1]}]})", "cells[0].seeds: lists a seed twice");
    bad(R"({"cells": [{"porosity": 0.3, "radius": 0.05, "gap": 0.13}]})", "cell phi0.30-r0.050-periodic-gap0.13:");
    bad(R"({"porosities": [0.7], "radii": [0.05], "sedes": 2})", "sedes: unknown key (did you mean \"seeds\"?)");
}

}  // namespace
}  // namespace droptort
