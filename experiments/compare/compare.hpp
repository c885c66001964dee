#pragma once
// The comparison's computation (no files): the grid of runs, one run (search + held-out
// judgement of its best layout), its checkpoint record, and the summary over runs (ERT, ECDF,
// Mann-Whitney against the reference, ranking). The command adds files, progress, resume.
#include <atomic>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/medium.hpp"
#include "experiments/compare/compare_config.hpp"
#include "objectives/robustness.hpp"
#include "search/budget.hpp"

namespace droptort {

// Run ids count objectives slowest, then optimizers, instances and seeds.
struct RunKey {
    int run = 0, objective = 0, optimizer = 0, instance = 0, seed_index = 0;
};
std::vector<RunKey> compare_runs(const CompareConfig& c);
std::vector<Medium> compare_instances(const CompareConfig& c);
// The seed a run searches with (objective offsets, optimizer, held-out starts): mixed from
// the config's seed and the instance, so that no two runs of an optimizer share a random
// stream (random search draws layouts that do not depend on the instance's start), while
// every optimizer sees the same streams (common random numbers).
std::uint64_t search_seed(const CompareConfig& c, const RunKey& k);

// A trace row kept: evaluation 1, every evaluation that raised the best so far, the last.
struct TracePoint {
    long evaluation = 0;
    double wall = 0, value = 0, best = 0;  // best: NaN before the first feasible evaluation
    bool feasible = false;
    std::string status;
};

struct RunResult {
    int run = 0;
    long evaluations = 0;
    std::string stop_reason;
    double start_value = 0, best_value = 0, best_tortuosity = 0, best_porosity = 0,
           best_stuck_fraction = 0;
    long best_evaluation = 0;
    std::vector<double> best_layout;  // the grain layout (an encoded run's decoded)
    std::vector<RobustnessLevel> held_out;
    double headline = 0;      // held-out mean T (stuck as 0) at the headline epsilon
    double wall_seconds = 0;  // the search; held-out judging excluded
    std::vector<TracePoint> trace;
};

// One run: the search exactly as `droptort search --medium <instance> --optimizer <name>
// --seed <search seed>` with the objective's settings would do it, then held-out robustness of its
// best layout with the same seed. 'progress' (optional) counts evaluations.
RunResult run_compare_one(const CompareConfig& c, const std::vector<Medium>& instances,
                          const RunKey& k, Progress* progress);

nlohmann::json run_to_json(const CompareConfig& c, const RunKey& k, const RunResult& r);
RunResult run_from_json(const nlohmann::json& j, const std::string& where);

// Outputs over every run (results indexed by run id). Wall times appear only in fields and
// columns named wall_*.
struct CompareOutputs {
    nlohmann::json summary;
    std::string markdown, traces_csv, runs_csv, curves_csv, ecdf_csv;
};
CompareOutputs compare_outputs(const CompareConfig& c, const std::vector<RunResult>& results);

}  // namespace droptort
