#pragma once
// Where a batch's simulations run when not in this process's TBB threads: a farm evaluates
// candidates elsewhere (experiments/mpi/ spreads them over MPI ranks) and returns one
// Evaluation per candidate, in order. The evaluator still accounts for them in candidate
// order, so a search's trace and best do not depend on which farm (or rank) evaluated what.
#include <span>
#include <vector>

#include "objectives/evaluation.hpp"

namespace droptort {

class CandidateFarm {
  public:
    virtual ~CandidateFarm() = default;
    // Evaluates every candidate with the search's objective; called from several threads at
    // once by multi-start runs, so it must be thread-safe. Throws if an evaluation failed.
    virtual std::vector<Evaluation> evaluate(
        std::span<const std::vector<double>* const> candidates) = 0;
};

}  // namespace droptort
