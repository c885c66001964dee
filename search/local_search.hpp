#pragma once
// The paper's local search (Section 4, docs/model.md#objectives-and-search): perturb all grains by a small random step;
// every period-th iteration instead move one grain the droplet touched in the current best
// layout; accept only an increase. With a batch of K candidates per iteration (evaluated in
// parallel) the best improving one is accepted; K = 1 is exactly the paper's algorithm.
#include "search/optimizer.hpp"
#include "search/registry.hpp"

namespace droptort {

struct LocalSearchSettings {
    double step = 0.01;          // all-grain perturbation: uniform in [-step, step] per coordinate
    double touched_step = 0.05;  // the touched-grain move, uniform in [-touched_step, touched_step]
    int period = 10;             // every period-th iteration moves one touched grain
    int batch = 1;               // K candidates per iteration
};

const SettingsTable<LocalSearchSettings>& local_search_table();
OptimizerSpec local_search_spec();

class LocalSearch final : public Optimizer {
public:
    explicit LocalSearch(LocalSearchSettings s) : s_(s) {}
    void run(Evaluator& evaluator, std::uint64_t seed) override;
    std::string name() const override { return "local-search"; }
    nlohmann::json settings() const override { return local_search_table().to_json(s_); }

private:
    LocalSearchSettings s_;
};

}  // namespace droptort
