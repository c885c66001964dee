#pragma once
// pagmo2's population-based algorithms behind one wrapper, `pagmo:<name>`. pagmo counts in
// generations; droptort in evaluations: each evolve() call gets the generations that the
// remaining budget pays for, the evaluator refuses anything past it (PagmoProblem stops the
// generation in flight), and an algorithm that stops on its own tolerances is restarted
// around the best layout, so every optimizer spends the same budget. Traps handled here:
// CMA-ES/xNES/DE tolerances default to 0 (a flat population, all droplets stuck say, would
// otherwise end the run at generation 1), sigma0 and velocities are fractions of the box
// width, simulated annealing's fixed evaluations per call are sized to the budget.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/json_object.hpp"
#include "search/optimizer.hpp"
#include "search/registry.hpp"

namespace droptort {

struct PagmoParam {
    std::string name;
    double value;     // default
    double lo, hi;    // allowed range, inclusive
    bool integer;
    std::string help;
};

struct PagmoChoice {
    std::string name;
    std::string value;  // default
    std::vector<std::string> allowed;
    std::string help;
};

struct PagmoAlgorithmInfo {
    std::string name;  // pagmo's class name
    std::string description;
    int population;      // default population size (~100 dimensions, ~1000 evaluations)
    int min_population;  // pagmo's own minimum
    int evals_per_individual_per_generation;
    bool batch;          // pagmo evaluates its generations through batch_fitness (bfe)
    std::vector<PagmoParam> params;
    std::vector<PagmoChoice> choices;
    std::string reference;  // the algorithm's paper
};

const std::vector<PagmoAlgorithmInfo>& pagmo_algorithms();

struct PagmoSettings {
    std::string algorithm;
    int population = 0;            // 0: the algorithm's default
    std::string init = "start";    // "start": the start layout and perturbations of it; "uniform": in the box
    double init_spread = 0.01;     // "start": each coordinate + U(-s, s) x box width
    int islands = 1;               // independent populations in parallel, each an equal share of the budget
    std::map<std::string, double> params;
    std::map<std::string, std::string> choices;
};

// The settings of pagmo:<algorithm>: droptort's own (population, init, init_spread, islands)
// and the algorithm's parameters. InputError("optimizer", ...) for an unknown algorithm.
const SettingsTable<PagmoSettings>& pagmo_table(const std::string& algorithm);
// One spec per algorithm, "pagmo:<name>".
std::vector<OptimizerSpec> pagmo_specs();

class PagmoOptimizer final : public Optimizer {
public:
    explicit PagmoOptimizer(PagmoSettings s);  // throws InputError naming the setting
    void run(Evaluator& evaluator, std::uint64_t seed) override;
    std::string name() const override { return "pagmo:" + s_.algorithm; }
    nlohmann::json settings() const override { return pagmo_table(s_.algorithm).to_json(s_); }

private:
    void run_island(Evaluator& ev, std::uint64_t seed, int island) const;

    PagmoSettings s_;
    const PagmoAlgorithmInfo* info_;
};


}  // namespace droptort
