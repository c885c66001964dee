#pragma once
// The pagmo user-defined problem that stands for droptort's objective: pagmo minimises the
// negated fitness, and every evaluation, single or batch, goes through droptort's Evaluator,
// so counting, the best so far, the trace, budgets and determinism stay in one place.
#include <stdexcept>
#include <string>
#include <utility>

#include <pagmo/types.hpp>

#include "search/evaluator.hpp"

namespace droptort {

// Thrown from inside pagmo's evolve() when the evaluator serves no more evaluations (budget,
// time, target or Ctrl-C): the only way to stop a pagmo algorithm mid-generation.
struct PagmoBudgetReached : std::runtime_error {
    PagmoBudgetReached() : std::runtime_error("evaluation budget reached") {}
};

class PagmoProblem {
public:
    PagmoProblem() = default;  // pagmo requires default construction
    explicit PagmoProblem(Evaluator* ev) : ev_(ev) {}

    pagmo::vector_double fitness(const pagmo::vector_double& x) const;
    // Decision vectors concatenated (pagmo's batch layout); evaluated in parallel by the evaluator.
    pagmo::vector_double batch_fitness(const pagmo::vector_double& xs) const;
    bool has_batch_fitness() const { return true; }
    std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const;
    std::string get_name() const { return "droptort layout"; }

    // pagmo's minimised value of a droptort evaluation.
    static double minimised(const Evaluation& e);

private:
    Evaluator* ev_ = nullptr;
};

}  // namespace droptort
