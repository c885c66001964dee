// droptort under mpirun: sweep, compare and search give the outputs of one process for 2 and
// 3 ranks (oversubscribed on this 2-core machine), a checkpoint resumes with another rank
// count, a killed rank ends the job without losing what was checkpointed, and a rank that
// cannot read its input fails the job with the one-line error. Registered in the release
// suite only (see tests/CMakeLists.txt).
#include <dirent.h>

#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

namespace droptort {
namespace {

using nlohmann::json;
using test::CliRun;
namespace fs = std::filesystem;

// CSV rows without the columns whose name starts with "wall" (timing fields aside); quoted
// fields may hold commas, '#' lines are comments.
std::vector<std::vector<std::string>> without_wall_columns(const std::string& text) {
    std::vector<std::vector<std::string>> rows;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
        if (line.empty() || line[0] == '#') continue;
        std::vector<std::string> cols(1);
        bool quoted = false;
        for (char ch : line) {
            if (ch == '"') quoted = !quoted;
            if (ch == ',' && !quoted)
                cols.emplace_back();
            else
                cols.back() += ch;
        }
        rows.push_back(cols);
    }
    if (rows.empty()) return rows;
    const std::vector<std::string> header = rows[0];
    for (auto& r : rows) {
        std::vector<std::string> kept;
        for (std::size_t i = 0; i < r.size(); ++i)
            if (i >= header.size() || header[i].rfind("wall", 0) != 0) kept.push_back(r[i]);
        r = kept;
    }
    return rows;
}

// A JSON document without the fields whose name starts with "wall" or names a run's seconds.
json without_wall_fields(json j) {
    if (j.is_object()) {
        json o = json::object();
        for (auto it = j.begin(); it != j.end(); ++it)
            if (it.key().rfind("wall", 0) != 0 && it.key() != "sweep_seconds_this_run")
                o[it.key()] = without_wall_fields(it.value());
        return o;
    }
    if (j.is_array())
        for (auto& v : j) v = without_wall_fields(v);
    return j;
}

// The checkpoint's records as a set of lines without wall times (ranks finish in any order):
// a search's record keeps it in "w" (its CPU time in "c"), a comparison's trace rows at [1].
std::multiset<std::string> checkpoint_records(const std::string& text) {
    std::multiset<std::string> s;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
        json j = without_wall_fields(json::parse(line));
        j.erase("w");
        j.erase("c");
        if (j.contains("trace"))
            for (auto& row : j["trace"]) row.erase(1);
        s.insert(j.dump());
    }
    return s;
}

class MpiCli : public test::CliTest {
  protected:
    // mpirun as root, more ranks than cores, and no MPI chatter on stderr but its own errors.
    static std::string mpirun(int ranks, const std::string& args) {
        return std::string(DROPTORT_MPIEXEC) + " --allow-run-as-root --oversubscribe -n " +
               std::to_string(ranks) + " " + DROPTORT_EXE + " " + args;
    }
    CliRun shell(const std::string& cmd) const {
        const int status =
            std::system((cmd + " >" + path("stdout") + " 2>" + path("stderr")).c_str());
        return {decode(status), slurp(path("stdout")), slurp(path("stderr")), 0.0};
    }
    CliRun run_mpi(int ranks, const std::string& args) const { return shell(mpirun(ranks, args)); }
    std::string file(const std::string& out, const std::string& name) const {
        return slurp(path(out + "/" + name));
    }
    json json_file(const std::string& out, const std::string& name) const {
        return without_wall_fields(json::parse(file(out, name)));
    }

    // The pid of rank 'rank' among the children of 'launcher' (0 if not found yet).
    static pid_t rank_pid(pid_t launcher, int rank) {
        DIR* d = ::opendir("/proc");
        pid_t found = 0;
        for (dirent* e; d && (e = ::readdir(d)) && !found;) {
            const pid_t pid = static_cast<pid_t>(std::atol(e->d_name));
            if (pid <= 0) continue;
            std::ifstream st("/proc/" + std::to_string(pid) + "/stat");
            std::string stat((std::istreambuf_iterator<char>(st)), {});
            const auto close = stat.rfind(')');
            if (close == std::string::npos) continue;
            std::istringstream rest(stat.substr(close + 2));
            char state;
            long ppid = 0;
            rest >> state >> ppid;
            if (ppid != launcher) continue;
            std::ifstream env("/proc/" + std::to_string(pid) + "/environ");
            const std::string environ((std::istreambuf_iterator<char>(env)), {});
            if (environ.find(std::string("OMPI_COMM_WORLD_RANK=") + std::to_string(rank) + '\0') !=
                std::string::npos)
                found = pid;
        }
        if (d) ::closedir(d);
        return found;
    }
    // Starts mpirun, SIGKILLs rank 'rank' once ready() holds, and waits for mpirun.
    template <class Ready>
    CliRun run_mpi_killing_rank(int ranks, const std::string& args, int rank, Ready ready) const {
        const pid_t pid = ::fork();
        if (pid == 0) {
            const std::string cmd =
                "exec " + mpirun(ranks, args) + " >" + path("stdout") + " 2>" + path("stderr");
            ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
            ::_exit(127);
        }
        const auto t0 = std::chrono::steady_clock::now();
        while (!ready() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        const pid_t victim = rank_pid(pid, rank);
        EXPECT_GT(victim, 0) << "rank " << rank << " not found";
        if (victim > 0) ::kill(victim, SIGKILL);
        int status = 0;
        ::waitpid(pid, &status, 0);
        return {decode(status), slurp(path("stdout")), slurp(path("stderr")), 0.0};
    }
};

class MpiSweep : public MpiCli {
  protected:
    void SetUp() override {
        MpiCli::SetUp();
        write("s.json",
              R"({"porosities": [0.6, 0.75, 0.9], "media": 6, "droplets": 3, "averaging_chunk": 3,
            "fig3": {"droplets": 0}, "fig5": {"porosity": 0}, "sensitivity": {"media": 0}})");
        // Long enough (a few seconds) to be killed half-way.
        write("long.json", R"({"porosities": [0.6, 0.75, 0.9], "media": 20, "droplets": 6,
            "fig3": {"droplets": 0}, "fig5": {"porosity": 0}, "sensitivity": {"media": 0}})");
    }
    std::string sweep(const std::string& out, const std::string& cfg = "s.json") const {
        return "sweep --quiet --config " + path(cfg) + " --out " + path(out);
    }
    void expect_same(const std::string& a, const std::string& b) const {
        for (const char* f : {"fig4/droplets.csv", "fig4/media.csv", "fig7/averages.csv"})
            EXPECT_EQ(file(a, f), file(b, f)) << f;
        EXPECT_EQ(json_file(a, "summary.json"), json_file(b, "summary.json"));
        EXPECT_EQ(checkpoint_records(file(a, "checkpoint.jsonl")),
                  checkpoint_records(file(b, "checkpoint.jsonl")));
    }
};

TEST_F(MpiSweep, TwoAndThreeRanksGiveTheOutputsOfOneProcess) {
    ASSERT_EQ(run(sweep("one")).code, 0);
    const CliRun two = run_mpi(2, "--threads 1 " + sweep("two"));
    ASSERT_EQ(two.code, 0) << two.err;
    expect_same("two", "one");
    const CliRun three = run_mpi(3, sweep("three"));  // 2 threads per rank
    ASSERT_EQ(three.code, 0) << three.err;
    expect_same("three", "one");
}

TEST_F(MpiSweep, KilledRankKeepsTheCheckpointAndTwoRanksResumeThree) {
    ASSERT_EQ(run(sweep("one", "long.json")).code, 0);
    const std::string ckpt = path("k/checkpoint.jsonl");
    const CliRun killed = run_mpi_killing_rank(3, "--threads 1 " + sweep("k", "long.json"), 1,
                                               [&] { return lines_in(ckpt) >= 3; });
    EXPECT_NE(killed.code, 0);
    EXPECT_NE(killed.err.find("rank 1"), std::string::npos)
        << killed.err;  // mpirun names the dead rank
    ASSERT_FALSE(fs::exists(path("k/summary.json"))) << "the sweep finished before the kill";
    const long kept = lines_in(ckpt);
    EXPECT_GE(kept, 3);
    const CliRun resumed = run_mpi(2, "--threads 1 " + sweep("k", "long.json"));
    ASSERT_EQ(resumed.code, 0) << resumed.err;
    expect_same("k", "one");
}

TEST_F(MpiSweep, RankThatCannotReadItsConfigFailsTheJobWithTheOneLineError) {
    // Two programs in one job (MPMD): rank 1 is given a config it cannot read.
    const CliRun r =
        shell(std::string(DROPTORT_MPIEXEC) + " --allow-run-as-root --oversubscribe -n 1 " +
              DROPTORT_EXE + " " + sweep("x") + " : -n 1 " + DROPTORT_EXE + " sweep --config " +
              path("missing.json") + " --out " + path("x"));
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("droptort: error: --config: cannot read"), std::string::npos) << r.err;
    std::istringstream in(r.err);
    int ours = 0;
    for (std::string line; std::getline(in, line);) ours += line.rfind("droptort:", 0) == 0;
    EXPECT_EQ(ours, 1) << r.err;
    EXPECT_FALSE(fs::exists(path("x/summary.json")));
}

class MpiCompare : public MpiCli {
  protected:
    void SetUp() override {
        MpiCli::SetUp();
        // 2 optimizers x 1 objective x 2 instances x 2 seeds = 8 runs of 12 evaluations.
        write("c.json", R"({"schema": "droptort.compare/1",
            "optimizers": [{"name": "local-search", "settings": {"batch": 2}},
                           {"name": "random-search", "label": "random", "settings": {"batch": 3}}],
            "objectives": [{"label": "robust3", "kind": "robust", "starts": 3, "inlet_starts": 0}],
            "instances": {"count": 2}, "seeds": 2, "budget": {"evaluations": 12},
            "held_out": {"starts": 5}})");
        // 20 runs: long enough to be killed half-way.
        json longer = json::parse(slurp(path("c.json")));
        longer["seeds"] = 5;
        write("long.json", longer.dump());
    }
    std::string compare(const std::string& out, const std::string& cfg = "c.json") const {
        return "compare --quiet --config " + path(cfg) + " --out " + path(out);
    }
    void expect_same(const std::string& a, const std::string& b) const {
        for (const char* f : {"traces.csv", "runs.csv", "curves.csv", "ecdf.csv"})
            EXPECT_EQ(without_wall_columns(file(a, f)), without_wall_columns(file(b, f))) << f;
        EXPECT_EQ(json_file(a, "summary.json"), json_file(b, "summary.json"));
        EXPECT_EQ(checkpoint_records(file(a, "checkpoint.jsonl")),
                  checkpoint_records(file(b, "checkpoint.jsonl")));
    }
};

TEST_F(MpiCompare, ThreeRanksGiveTheOutputsOfOneProcess) {
    ASSERT_EQ(run(compare("one")).code, 0);
    const CliRun three = run_mpi(3, "--threads 1 " + compare("three"));
    ASSERT_EQ(three.code, 0) << three.err;
    expect_same("three", "one");
}

TEST_F(MpiCompare, KilledRankThenThreeRanksResumeTwo) {
    ASSERT_EQ(run(compare("one", "long.json")).code, 0);
    const std::string ckpt = path("k/checkpoint.jsonl");
    // Header line + 2 runs checkpointed, then rank 1 dies.
    const CliRun killed = run_mpi_killing_rank(2, "--threads 1 " + compare("k", "long.json"), 1,
                                               [&] { return lines_in(ckpt) >= 3; });
    EXPECT_NE(killed.err.find("rank 1"), std::string::npos) << killed.err;
    EXPECT_NE(killed.code, 0);
    ASSERT_FALSE(fs::exists(path("k/summary.json"))) << "the comparison finished before the kill";
    const CliRun resumed = run_mpi(3, "--threads 1 compare --quiet --resume --out " + path("k"));
    ASSERT_EQ(resumed.code, 0) << resumed.err;
    expect_same("k", "one");
}

class MpiSearch : public MpiCli {
  protected:
    void SetUp() override {
        MpiCli::SetUp();
        ASSERT_EQ(run("generate --porosity 0.8 --seed 2 --out " + path("m.json")).code, 0);
        // Batches of 3 candidates, 3 starts each; a multi-start NLopt run calls the evaluator
        // from two threads at once.
        write("ls.json", R"({"optimizer": "local-search", "optimizer_settings": {"batch": 3},
                             "objective": {"kind": "robust", "starts": 3, "inlet_starts": 0}, "robustness": {"starts": 4}})");
        // 8 starts: fewer than kBatchMinStarts (4) run on the scalar kernel, which records
        // nothing to resume from.
        write("pg.json", R"({"optimizer": "path-guided", "optimizer_settings": {"batch": 4},
                             "objective": {"kind": "robust", "starts": 8, "inlet_starts": 0}, "robustness": {"starts": 4}})");
        write("ms.json", R"({"optimizer": "nlopt:LN_SBPLX", "optimizer_settings": {"starts": 2},
                             "objective": {"kind": "single"}, "robustness": {"starts": 4}})");
    }
    std::string search(const std::string& cfg, const std::string& out, long evaluations) const {
        return "search --quiet --medium " + path("m.json") + " --config " + path(cfg) +
               " --evaluations " + std::to_string(evaluations) + " --out " + path(out);
    }
    void expect_same(const std::string& a, const std::string& b) const {
        EXPECT_EQ(without_wall_columns(file(a, "trace.csv")),
                  without_wall_columns(file(b, "trace.csv")));
        EXPECT_EQ(json_file(a, "best.json"), json_file(b, "best.json"));
        EXPECT_EQ(checkpoint_records(file(a, "checkpoint.jsonl")),
                  checkpoint_records(file(b, "checkpoint.jsonl")));
    }
};

TEST_F(MpiSearch, TwoAndThreeRanksGiveTheSearchOfOneProcess) {
    ASSERT_EQ(run(search("ls.json", "one", 16)).code, 0);
    const CliRun three = run_mpi(3, "--threads 1 " + search("ls.json", "three", 16));
    ASSERT_EQ(three.code, 0) << three.err;
    expect_same("three", "one");
    ASSERT_EQ(run(search("ms.json", "ms1", 40)).code, 0);
    const CliRun two = run_mpi(2, search("ms.json", "ms2", 40));
    ASSERT_EQ(two.code, 0) << two.err;
    expect_same("ms2", "ms1");
}

// Path-guided moves over ranks: each rank resumes the moved layout's droplets from its own
// recording of it (simulated once more where another rank evaluated it), and the candidates'
// paths come back with their evaluations, for the moves that follow.
TEST_F(MpiSearch, RanksResumeTheDropletsOfPathGuidedMovesAndGiveTheSearchOfOneProcess) {
    ASSERT_EQ(run(search("pg.json", "one", 24)).code, 0);
    std::string args = search("pg.json", "two", 24);
    args.erase(args.find("--quiet "), 8);  // for the line that counts the steps resumed
    const CliRun two = run_mpi(2, "--threads 1 " + args);
    ASSERT_EQ(two.code, 0) << two.err;
    expect_same("two", "one");
    EXPECT_NE(two.err.find("resumed droplets left"), std::string::npos) << two.err;
}

TEST_F(MpiSearch, CheckpointOfThreeRanksResumesWithTwo) {
    ASSERT_EQ(run(search("ls.json", "one", 16)).code, 0);
    ASSERT_EQ(run_mpi(3, "--threads 1 " + search("ls.json", "part", 7)).code, 0);
    const CliRun r = run_mpi(
        2, "--threads 1 search --quiet --out " + path("part") + " --resume --evaluations 16");
    ASSERT_EQ(r.code, 0) << r.err;
    expect_same("part", "one");
}

class MpiAtlas : public MpiCli {
  protected:
    void SetUp() override {
        MpiCli::SetUp();
        write("atlas.json", R"({"cells": [{"porosity": 0.85, "radius": 0.08, "seeds": [1, 2]},
                                           {"porosity": 0.9, "radius": 0.08, "boundary": "walls"}],
                                "budget": {"evaluations": 12},
                                "search": {"objective": {"starts": 2, "inlet_starts": 2},
                                           "optimizer_settings": {"samples": 6, "elites": 1, "refine": 6, "batch": 2}},
                                "held_out": {"starts": 3}, "reference": {"media": 2, "droplets": 3}})");
    }
    std::string atlas(const std::string& out) const {
        return "atlas --quiet --config " + path("atlas.json") + " --out " + path(out);
    }
};

// Runs are deterministic units: one, two and three ranks write the same atlas.
TEST_F(MpiAtlas, OneTwoAndThreeRanksGiveTheSameAtlas) {
    ASSERT_EQ(run(atlas("one")).code, 0) << slurp(path("stderr"));
    for (int ranks : {2, 3}) {
        const std::string out = "ranks" + std::to_string(ranks);
        const CliRun r = run_mpi(ranks, "--threads 1 " + atlas(out));
        ASSERT_EQ(r.code, 0) << r.err;
        EXPECT_EQ(without_wall_columns(file(out, "atlas.csv")), without_wall_columns(file("one", "atlas.csv"))) << ranks;
        EXPECT_EQ(json_file(out, "summary.json"), json_file("one", "summary.json")) << ranks;
        EXPECT_EQ(json_file(out, "cells/phi0.85-r0.080-periodic/seed-2/best.json"),
                  json_file("one", "cells/phi0.85-r0.080-periodic/seed-2/best.json"));
    }
}

}  // namespace
}  // namespace droptort
