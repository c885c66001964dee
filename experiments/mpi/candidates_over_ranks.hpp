#pragma once
// A search's batches over MPI ranks: every rank builds the same objective from the same
// config; rank 0's evaluator hands each batch to the farm as one unit of consecutive candidates
// per slot, whichever rank is free simulates a unit, and its Evaluations come back bit for bit
// (doubles travel as bytes).
#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/droplet_recording.hpp"
#include "experiments/mpi/work_farm.hpp"
#include "objectives/objective.hpp"
#include "search/candidate_farm.hpp"

namespace droptort {

// A rank's recorded droplets, for the grain-wise moves of a search (Evaluator::moves_of): the
// layouts moved and the candidates it simulated while moves were declared, the most recently
// used first, at most kept of them. A candidate evaluated on this rank that becomes the layout
// moved is found here; one evaluated elsewhere is simulated once more, recorded, on this rank,
// its droplets resumed from the layout moved before.
class RankRecordings {
  public:
    explicit RankRecordings(std::size_t kept) : kept_(kept) {}
    // The recording of layout x (simulated with 'shortcuts' if this rank has none; null when
    // none of its droplets was recorded). Thread-safe: one thread simulates, the others wait.
    std::shared_ptr<const MediumRecording> of(const Objective& objective, const std::vector<double>& x,
                                              const EvaluationShortcuts& shortcuts);
    void keep(const std::vector<double>& x, std::shared_ptr<const MediumRecording> r);

  private:
    std::shared_ptr<const MediumRecording> find(const std::vector<double>& x);  // with mu_ held
    struct Kept {
        std::vector<double> x;
        std::shared_ptr<const MediumRecording> r;
    };
    std::size_t kept_;
    std::mutex make_mu_, mu_;
    std::vector<Kept> list_;  // most recently used first
    std::shared_ptr<const MediumRecording> last_;  // the last layout moved
};

class CandidatesOverRanks : public CandidateFarm {
  public:
    // Collective: every rank constructs it; ranks other than 0 then call serve().
    explicit CandidatesOverRanks(const Objective& objective);
    // Each rank evaluates its candidates with the shortcuts (Objective::evaluate_batch), its
    // paths recorded when shortcuts.path_every > 0, resuming from its RankRecordings.
    std::vector<FarmEvaluation> evaluate(std::span<const std::vector<double>* const> candidates,
                                         const EvaluationShortcuts& shortcuts,
                                         const std::vector<double>* moves_of) override;
    void serve() { farm_.serve(); }
    FarmTraffic traffic() const { return farm_.traffic(); }
    long resumed_steps() const { return resumed_steps_.load(); }  // rank 0: every rank's, so far

  private:
    std::string evaluate_unit(const std::string& unit);
    const Objective& objective_;
    RankRecordings recordings_;
    std::atomic<long> resumed_steps_{0};
    WorkFarm farm_;
};

}  // namespace droptort
