#pragma once
// Baseline: random layouts of the same grains, every coordinate uniform in its bounds.
#include "search/optimizer.hpp"

namespace droptort {

struct RandomSearchSettings {
    int batch = 8;  // layouts drawn and evaluated in parallel per round
};

class RandomSearch final : public Optimizer {
public:
    explicit RandomSearch(RandomSearchSettings s) : s_(s) {}
    void run(Evaluator& evaluator, std::uint64_t seed) override;
    std::string name() const override { return "random-search"; }
    nlohmann::json settings() const override { return {{"batch", s_.batch}}; }

private:
    RandomSearchSettings s_;
};

}  // namespace droptort
