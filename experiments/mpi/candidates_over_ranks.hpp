#pragma once
// A search's batches over MPI ranks: every rank builds the same objective from the same
// config; rank 0's evaluator hands each candidate layout to the farm, whichever rank is free
// simulates it, and its Evaluation comes back bit for bit (doubles travel as bytes).
#include <memory>

#include "experiments/mpi/work_farm.hpp"
#include "objectives/objective.hpp"
#include "search/candidate_farm.hpp"

namespace droptort {

class CandidatesOverRanks : public CandidateFarm {
  public:
    // Collective: every rank constructs it; ranks other than 0 then call serve().
    explicit CandidatesOverRanks(const Objective& objective);
    std::vector<Evaluation> evaluate(
        std::span<const std::vector<double>* const> candidates) override;
    // Each rank evaluates its candidates with the shortcuts (Objective::evaluate_batch).
    std::vector<Evaluation> evaluate(std::span<const std::vector<double>* const> candidates,
                                     const EvaluationShortcuts& shortcuts) override;
    void serve() { farm_.serve(); }
    FarmTraffic traffic() const { return farm_.traffic(); }

  private:
    const Objective& objective_;
    WorkFarm farm_;
};

// The wire form of an evaluation and of a layout (exact: doubles as their bytes); a unit is
// the shortcuts' flags, then the layout.
std::string evaluation_bytes(const Evaluation& e);
Evaluation evaluation_from_bytes(const std::string& b);
std::string layout_bytes(const std::vector<double>& x);
std::vector<double> layout_from_bytes(const std::string& b);

}  // namespace droptort
