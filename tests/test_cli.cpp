// The droptort command line as a user runs it: exit codes, one-line errors, no partial files.
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

#include "core/json_io.hpp"
#include "core/simulation.hpp"
#include "experiments/cli/progress_line.hpp"

namespace droptort {
namespace {

namespace fs = std::filesystem;

using test::CliRun;

class Cli : public test::CliTest {
protected:
    // Bad input: exit 2, exactly one line on stderr naming 'needle', and no output file.
    void expect_rejected(const std::string& args, const std::string& needle) const {
        expect_one_line_error(run(args + " --out " + path("out.json")), needle);
        EXPECT_FALSE(fs::exists(path("out.json"))) << args;
        for (const auto& e : fs::directory_iterator(dir_))
            EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
    }
};

TEST_F(Cli, GenerateThenSimulateReproducesTheLibrary) {
    CliRun g = run("generate --porosity 0.7 --seed 3 --out " + path("m.json") + " --png " + path("m.png"));
    ASSERT_EQ(g.code, 0) << g.err;
    EXPECT_TRUE(fs::exists(path("m.png")));
    const Medium m = medium_from_json(nlohmann::json::parse(slurp(path("m.json"))));
    EXPECT_EQ(m.generator.seed, 3u);

    CliRun s = run("simulate --medium " + path("m.json") + " --x0 0.4 --threads 1 --out " + path("r.json") +
                " --png " + path("r.png") + " --path");
    ASSERT_EQ(s.code, 0) << s.err;
    EXPECT_TRUE(fs::exists(path("r.png")));
    const auto j = nlohmann::json::parse(slurp(path("r.json")));
    const double x0[] = {0.4};
    const DropletResult direct = simulate_droplets(m, SimParams{}, x0)[0];
    EXPECT_EQ(j["tortuosity"].get<double>(), direct.tortuosity);  // bit for bit through the file
    EXPECT_EQ(j["steps"].get<long>(), direct.steps);
    EXPECT_FALSE(j["path"].empty());
}

TEST_F(Cli, SimulateByPorosityAndGlobalFlagsAfterTheSubcommand) {
    CliRun s = run("simulate --porosity 0.8 --seed 2 --quiet --threads 2 --out " + path("r.json"));
    ASSERT_EQ(s.code, 0) << s.err;
    EXPECT_TRUE(s.out.empty());
    EXPECT_EQ(nlohmann::json::parse(slurp(path("r.json")))["schema"], "droptort.result/1");
}

TEST_F(Cli, NonOverlappingUnreachableIsAnInputError) {
    expect_rejected("generate --porosity 0.2 --non-overlapping", "cannot reach porosity");
}

TEST_F(Cli, BadInputsExit2AndWriteNothing) {
    write("malformed.json", "{\"schema\": \"droptort.medium/1\", \"grains\": [");
    write("unknown.json", R"({"schema": "droptort.medium/1", "domain": {"width": 1, "height": 1},
                           "grains": [], "colour": "red"})");
    write("negative.json", R"({"schema": "droptort.medium/1", "domain": {"width": 1, "height": 1},
                            "grains": [{"x": 0.5, "y": 0.5, "r": -0.1}]})");
    write("np2.json", R"({"np": 2})");
    write("dt0.json", R"({"dt": 0})");
    expect_rejected("simulate --medium " + path("malformed.json"), "not valid JSON");
    expect_rejected("simulate --medium " + path("unknown.json"), "colour: unknown key");
    expect_rejected("simulate --medium " + path("negative.json"), "grains[0].r: must be in (0");
    expect_rejected("simulate --porosity 0.7 --params " + path("np2.json"), "np: must be an integer in [3");
    expect_rejected("simulate --porosity 0.7 --params " + path("dt0.json"), "dt: must be in (0");
    expect_rejected("simulate --medium " + path("missing.json"), "cannot read");
    expect_rejected("generate --porosity 1.5", "--porosity: must be in (0, 1)");
    expect_rejected("generate --porosity 0", "--porosity: must be in (0, 1)");
    expect_rejected("generate --porosity 0.7 --radius -0.05", "--radius: must be in (0");
    expect_rejected("generate --radius 0.05", "--porosity: is required");
    expect_rejected("simulate --porosity 0.7 --x0 3", "--x0: must be in [0, width]");
    expect_rejected("generate --porosity 0.7 --bogus", "bogus");
    expect_rejected("generate --porosity abc", "porosity");
}

std::string progress_text(bool terminal, const std::vector<double>& times) {
    std::FILE* f = std::tmpfile();
    ProgressLine line(f, terminal, 10.0);
    for (double t : times) line.update("status at " + std::to_string(static_cast<int>(t)), t);
    line.finish();
    std::rewind(f);
    std::string s;
    for (int c; (c = std::fgetc(f)) != EOF;) s += static_cast<char>(c);
    std::fclose(f);
    return s;
}

TEST(ProgressLine, NotATerminalGetsWholeLinesEveryIntervalAndTheLast) {
    std::vector<double> times;
    for (int t = 0; t <= 25; ++t) times.push_back(t);
    EXPECT_EQ(progress_text(false, times), "status at 0\nstatus at 10\nstatus at 20\nstatus at 25\n");
    // The last status is not repeated when it was just printed.
    EXPECT_EQ(progress_text(false, {0, 5, 10}), "status at 0\nstatus at 10\n");
    EXPECT_EQ(progress_text(false, {}), "");
}

TEST(ProgressLine, ATerminalGetsOneLineRedrawnInPlace) {
    const std::string s = progress_text(true, {0, 1, 12});
    EXPECT_EQ(s, "\rstatus at 0\rstatus at 1\rstatus at 12\n");
    // A shorter status blanks what is left of the longer one before it.
    std::FILE* f = std::tmpfile();
    ProgressLine line(f, true);
    line.update("abcdef", 0);
    line.update("xy", 1);
    line.finish();
    std::rewind(f);
    char buf[64] = {};
    std::fread(buf, 1, sizeof buf - 1, f);
    std::fclose(f);
    EXPECT_EQ(std::string(buf), "\rabcdef\rxy    \n");
}

TEST_F(Cli, ProgressInALogFileIsWholeLines) {
    // stderr is a file here: every progress line of search, sweep and compare is a whole line,
    // no carriage return, the last one with the totals.
    ASSERT_EQ(run("generate --porosity 0.8 --seed 2 --out " + path("m.json")).code, 0);
    const CliRun s = run("search --objective single --evaluations 7 --medium " + path("m.json") + " --out " + path("s"));
    ASSERT_EQ(s.code, 0) << s.err;
    write("sweep.json", R"({"porosities": [0.8], "media": 2, "droplets": 2, "fig3": {"droplets": 0},
        "fig5": {"porosity": 0}, "sensitivity": {"media": 0}})");
    const CliRun w = run("sweep --config " + path("sweep.json") + " --out " + path("w"));
    ASSERT_EQ(w.code, 0) << w.err;
    write("compare.json", R"({"optimizers": [{"name": "random-search"}], "objectives": [{"kind": "single"}],
        "instances": {"count": 1}, "seeds": 2, "budget": {"evaluations": 3}, "held_out": {"starts": 2}})");
    const CliRun c = run("compare --config " + path("compare.json") + " --out " + path("c"));
    ASSERT_EQ(c.code, 0) << c.err;
    for (const auto& [err, last] : {std::pair{s.err, std::string("search: 7/7 evaluations")},
                                    std::pair{w.err, std::string("sweep: 2/2 media")},
                                    std::pair{c.err, std::string("compare: 2/2 runs, 6/6 evaluations")}}) {
        EXPECT_EQ(err.find('\r'), std::string::npos) << err;
        ASSERT_FALSE(err.empty());
        EXPECT_EQ(err.back(), '\n') << err;
        EXPECT_NE(err.find(last), std::string::npos) << err;
        // At least one progress line; no line is empty.
        EXPECT_EQ(err.find("\n\n"), std::string::npos) << err;
    }
}

TEST_F(Cli, VersionAndHelpExitZero) {
    EXPECT_EQ(run("--version").code, 0);
    const CliRun h = run("simulate --help");
    EXPECT_EQ(h.code, 0);
    EXPECT_NE(h.out.find("--medium"), std::string::npos);
    EXPECT_EQ(run("").code, 2);  // a subcommand is required
}

}  // namespace
}  // namespace droptort
