#pragma once
// Where a batch's simulations run when not in this process's TBB threads: a farm evaluates
// candidates elsewhere (experiments/mpi/ spreads them over MPI ranks) and returns one
// Evaluation per candidate, in order. The evaluator still accounts for them in candidate
// order, so a search's trace and best do not depend on which farm (or rank) evaluated what.
#include <span>
#include <vector>

#include "core/droplet_result.hpp"
#include "objectives/evaluation.hpp"
#include "objectives/objective.hpp"

namespace droptort {

/// One candidate's evaluation by a farm, and what it recorded on the way.
struct FarmEvaluation {
    Evaluation e;
    /// With shortcuts.path_every > 0: what probe_paths(candidate, path_every) returns, or empty
    /// where nothing was recorded (as Objective::evaluate_batch's paths).
    std::vector<std::vector<PathPoint>> paths;
    long resumed_steps = 0;  ///< steps its droplets did not simulate because they resumed
};

class CandidateFarm {
  public:
    virtual ~CandidateFarm() = default;
    // Evaluates every candidate with the search's objective and the shortcuts the search's
    // optimizer declared: each candidate's Evaluation must be what Objective::evaluate_batch
    // gives it with them (a candidate's does not depend on the batch it is in), so that the
    // trace is the one of this process's threads. moves_of, if not null, is the layout the
    // candidates are grain-wise moves of (Evaluator::moves_of): their droplets may resume from
    // its recorded ones, which changes no bit of an Evaluation. Called from several threads at
    // once by multi-start runs, so it must be thread-safe. Throws if an evaluation failed.
    virtual std::vector<FarmEvaluation> evaluate(std::span<const std::vector<double>* const> candidates,
                                                 const EvaluationShortcuts& shortcuts,
                                                 const std::vector<double>* moves_of) = 0;
};

}  // namespace droptort
