#pragma once
// Every derivative-free NLopt algorithm behind one wrapper, `nlopt:<NAME>`, with parallel
// multi-start (independent runs on TBB threads, each with its own nlopt::opt and an equal
// share of the budget). Handles the packaged NLopt 2.7.1's traps: the evaluator keeps the
// best so far (COBYLA may return its last point), callback exceptions are captured and
// rethrown as ours, NLopt's per-thread generator is seeded inside each run, and no
// nlopt::opt is ever shared between threads.
#include <string>
#include <vector>

#include "search/optimizer.hpp"
#include "search/registry.hpp"

namespace droptort {

struct NloptSettings {
    std::string algorithm;                 // e.g. "LN_COBYLA"
    int starts = 1;                        // independent runs in parallel
    double initial_step = 0.02;            // local methods' first step per coordinate
    double start_spread = 0.02;            // runs after the first start at start + U(-spread, spread)
    std::string local_algorithm = "LN_BOBYQA";  // subsidiary of MLSL and AUGLAG
    long local_evaluations = 0;            // subsidiary budget per local run (0: 10 * dimension)
    int population = 0;                    // 0: NLopt's default (CRS2, ISRES, ESCH, MLSL)
};

struct NloptAlgorithmInfo {
    std::string name;         // NLopt's name without the NLOPT_ prefix
    std::string description;
    bool native_constraint;   // takes the porosity constraint natively
    bool needs_local;         // needs a subsidiary local algorithm
    bool population;          // takes a population size
    std::string reference;    // the algorithm's paper
};

const std::vector<NloptAlgorithmInfo>& nlopt_algorithms();
// The settings of every nlopt:<NAME> (which of them apply depends on the algorithm).
const SettingsTable<NloptSettings>& nlopt_table();
// One spec per algorithm, "nlopt:<NAME>".
std::vector<OptimizerSpec> nlopt_specs();

class NloptOptimizer final : public Optimizer {
public:
    explicit NloptOptimizer(NloptSettings s);  // throws InputError for an unknown algorithm
    void run(Evaluator& evaluator, std::uint64_t seed) override;
    std::string name() const override { return "nlopt:" + s_.algorithm; }
    nlohmann::json settings() const override { return nlopt_table().to_json(s_); }

private:
    NloptSettings s_;
    const NloptAlgorithmInfo* info_;
};

}  // namespace droptort
