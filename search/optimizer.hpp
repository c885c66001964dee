#pragma once
// An optimizer: pluggable, constructed by name from the registry with its settings, run
// against the one Evaluator (which owns budgets, counting and parallelism).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "search/evaluator.hpp"

namespace droptort {

class Optimizer {
public:
    virtual ~Optimizer() = default;
    // Maximises the evaluator's objective (Evaluation::fitness) until the evaluator stops.
    // Same seed, same evaluations: never depend on threads or time except through the budget.
    virtual void run(Evaluator& evaluator, std::uint64_t seed) = 0;
    virtual std::string name() const = 0;
    virtual nlohmann::json settings() const = 0;
    // A quality-diversity optimizer's archive after run(): {"axes": [...], "elites": [{...,
    // "layout": [...]}]} with layouts in the objective's coordinates; null for the others.
    virtual nlohmann::json archive() const { return nullptr; }
};

struct OptimizerInfo {
    std::string name;
    std::string description;
};

// Every registered name with a one-line description, in listing order.
std::vector<OptimizerInfo> optimizer_list();
// Throws InputError for an unknown name or a bad setting (the setting's path named).
std::unique_ptr<Optimizer> make_optimizer(const std::string& name, const nlohmann::json& settings = nlohmann::json::object());

}  // namespace droptort
