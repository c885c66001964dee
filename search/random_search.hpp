#pragma once
// Baseline: random layouts of the same grains, every coordinate uniform in its bounds.
#include "search/optimizer.hpp"
#include "search/registry.hpp"

namespace droptort {

struct RandomSearchSettings {
    int batch = 8;  // layouts drawn and evaluated in parallel per round
};

const SettingsTable<RandomSearchSettings>& random_search_table();
OptimizerSpec random_search_spec();

class RandomSearch final : public Optimizer {
public:
    explicit RandomSearch(RandomSearchSettings s) : s_(s) {}
    void run(Evaluator& evaluator, std::uint64_t seed) override;
    std::string name() const override { return "random-search"; }
    nlohmann::json settings() const override { return random_search_table().to_json(s_); }

private:
    RandomSearchSettings s_;
};

}  // namespace droptort
