#pragma once
/// \file
/// An optimizer: pluggable (pagmo's user-defined algorithm, NLopt's one object over many
/// algorithms), run against the one Evaluator, which owns budgets, counting, parallel
/// evaluation, the trace and resume. The registry (search/registry.hpp) makes them by name
/// from their settings tables; a plug-in (C++ or Python) is any class with these methods.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "search/evaluator.hpp"

namespace droptort {

/// The interface every optimizer implements; the evaluator does the rest.
class Optimizer {
public:
    virtual ~Optimizer() = default;
    /// Maximises the evaluator's objective (Evaluation::fitness) until the evaluator stops.
    /// Same seed, same evaluations: never depend on threads or time except through the budget.
    /// Evaluation 1 of every search is the start layout (Evaluator::evaluate_start).
    virtual void run(Evaluator& evaluator, std::uint64_t seed) = 0;
    /// Continues from a layout already evaluated as 'e': a later phase of a composite search
    /// (the ramp search's and the beam search's polish). An optimizer that cannot start from a
    /// given layout runs as run() does.
    virtual void run_from(Evaluator& evaluator, std::uint64_t seed, const std::vector<double>& layout,
                          const Evaluation& e) {
        (void)layout;
        (void)e;
        run(evaluator, seed);
    }
    virtual std::string name() const = 0;
    /// Every setting, resolved (defaults filled in): what best.json records and make_optimizer
    /// reads back to the same optimizer.
    virtual nlohmann::json settings() const = 0;
    /// A quality-diversity optimizer's archive after run(): {"axes": [...], "elites": [{...,
    /// "layout": [...]}]} with layouts in the objective's coordinates; null for the others.
    virtual nlohmann::json archive() const { return nullptr; }
};

}  // namespace droptort
