#pragma once
/// \file
/// The one evaluator every optimizer uses (pagmo's bfe lesson): it evaluates batches of
/// candidates in parallel (TBB), counts them, keeps the best so far, records the trace and
/// enforces the budget. Results never depend on thread count or scheduling: a batch is
/// simulated in parallel but accounted for in candidate order.
#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "objectives/objective.hpp"
#include "search/budget.hpp"
#include "search/candidate_farm.hpp"
#include "search/eval_record.hpp"

namespace droptort {

/// A rise of the best so far: the evaluation and its layout.
struct Improvement {
    long index = 0;              ///< evaluation number
    std::vector<double> layout;  ///< in the objective's coordinates
    Evaluation e;
};

/// Evaluates candidates for an optimizer under a budget, and keeps the best, the trace and the checkpoint.
class Evaluator {
public:
    using Sink = std::function<void(const EvalRecord&)>;

    Evaluator(const Objective& objective, Budget budget, double wall_offset = 0.0);

    const Objective& objective() const { return objective_; }
    const SearchSpace& space() const { return objective_.space(); }

    /// One result per candidate, in order; nullopt for candidates past the budget (or after
    /// a stop), which are not evaluated. Each candidate is evaluated as given.
    std::vector<std::optional<Evaluation>> evaluate(const std::vector<std::vector<double>>& batch);
    std::optional<Evaluation> evaluate(const std::vector<double>& x);
    /// The starting layout's evaluation: evaluated once (as evaluation 1 of a search, so every
    /// optimizer has the same reference and a best), then returned without a new evaluation.
    std::optional<Evaluation> evaluate_start();
    /// The start layout's evaluation if evaluate_start() made it (never evaluates).
    const std::optional<Evaluation>& start_evaluation() const { return start_; }

    bool stopped() const;           ///< no further evaluation will be served
    std::string stop_reason() const;
    long count() const { return count_; }
    /// Evaluations whose simulation failed (a droplet's state not finite, or a blow-up): they
    /// are infeasible (fitness 0), counted here, and the search goes on.
    long failed() const { return failed_; }
    long remaining() const { return budget_.max_evaluations - count_; }
    double elapsed() const;         ///< seconds since the search started (with the offset)
    const Budget& budget() const { return budget_; }

    const std::optional<Improvement>& best() const { return best_; }
    const std::vector<Improvement>& improvements() const { return improvements_; }

    /// The trace: every evaluation in search order (a child's when it is absorbed).
    void set_sink(Sink sink) { sink_ = std::move(sink); }
    /// The checkpoint: every new (not replayed) evaluation as soon as it is made, from any
    /// thread (multi-start runs call it concurrently; their records carry stream and local
    /// number, which is all a replay needs). Children inherit it.
    void set_checkpoint(Sink sink) { checkpoint_ = std::move(sink); }
    /// Records of an earlier run of the same search: served in place of simulations, each
    /// checked against the candidate's hash. Records of other streams go to children.
    void set_replay(std::vector<EvalRecord> records);
    /// Batches are simulated by 'farm' (not owned; children inherit it) instead of this
    /// process's threads; nullptr (the default): TBB threads here.
    void set_farm(CandidateFarm* farm) { farm_ = farm; }
    CandidateFarm* farm() const { return farm_; }

    /// An evaluator for multi-start run 'stream' (>= 1) with its own share of evaluations,
    /// sharing the objective, clock and cancellation. Its records stay with it until absorb().
    Evaluator child(int stream, long max_evaluations) const;
    /// Appends a finished child's evaluations in its order (deterministic when children are
    /// absorbed in stream order), updating count, best and trace.
    void absorb(Evaluator& child);

private:
    void account(const std::vector<double>& x, const Evaluation& e, std::uint64_t hash, double wall,
                 bool replayed);
    /// A child's records wait in an anonymous temporary file until absorb(), so a long
    /// multi-start run keeps no per-evaluation memory.
    void spill(const EvalRecord& r);
    struct FileCloser {
        void operator()(std::FILE* f) const { std::fclose(f); }
    };
    bool over_time() const;

    const Objective& objective_;
    Budget budget_;
    std::chrono::steady_clock::time_point t0_;
    double wall_offset_;
    int stream_ = 0;
    long count_ = 0;
    long failed_ = 0;
    std::optional<Improvement> best_;
    std::vector<Improvement> improvements_;
    Sink sink_;
    Sink checkpoint_;
    std::vector<EvalRecord> replay_;        ///< this stream's records, in local order
    std::size_t replay_pos_ = 0;
    std::vector<EvalRecord> child_replay_;  ///< other streams' records
    std::unique_ptr<std::FILE, FileCloser> spilled_;  ///< a child's records until absorbed
    long spilled_count_ = 0;
    std::optional<Evaluation> start_;
    CandidateFarm* farm_ = nullptr;
};

}  // namespace droptort
