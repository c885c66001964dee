#pragma once
// Where a batch's simulations run when not in this process's TBB threads: a farm evaluates
// candidates elsewhere (experiments/mpi/ spreads them over MPI ranks) and returns one
// Evaluation per candidate, in order. The evaluator still accounts for them in candidate
// order, so a search's trace and best do not depend on which farm (or rank) evaluated what.
#include <span>
#include <vector>

#include "objectives/evaluation.hpp"
#include "objectives/objective.hpp"

namespace droptort {

class CandidateFarm {
  public:
    virtual ~CandidateFarm() = default;
    // Evaluates every candidate with the search's objective; called from several threads at
    // once by multi-start runs, so it must be thread-safe. Throws if an evaluation failed.
    virtual std::vector<Evaluation> evaluate(
        std::span<const std::vector<double>* const> candidates) = 0;
    // The same with the shortcuts the search's optimizer declared: each candidate's Evaluation
    // must then be what Objective::evaluate_batch gives it with them (a candidate's does not
    // depend on the batch it is in), so that the trace is the one of this process's threads.
    // The default evaluates in full: the same decisions, but the rows of candidates that
    // would have taken a shortcut differ from a run without the farm. Paths are not recorded
    // (the optimizers then probe them).
    virtual std::vector<Evaluation> evaluate(std::span<const std::vector<double>* const> candidates,
                                             const EvaluationShortcuts& shortcuts) {
        (void)shortcuts;
        return evaluate(candidates);
    }
};

}  // namespace droptort
