#pragma once
/// \file
/// The one evaluator every optimizer uses (pagmo's bfe lesson): it evaluates batches of
/// candidates in parallel (TBB), counts them, keeps the best so far, records the trace and
/// enforces the budget. Results never depend on thread count or scheduling: a batch is
/// simulated in parallel but accounted for in candidate order.
///
/// Exact savings (docs/contributing.md, Exact savings). A batch's droplets are pooled over
/// every thread (Objective::evaluate_batch, simulate_droplet_groups): blocks of every
/// candidate side by side, a thread that runs out of work taking half of a running block, so
/// that a batch does not wait for its slowest candidate on one thread. An optimizer declares
/// what its decisions read (set_shortcuts; none by default), and the evaluation leaves undone
/// only what cannot change them: the rest of a candidate once its failed or stuck starts made
/// it infeasible with fitness 0, the simulation of one whose porosity did, and the second
/// simulation of a probe_paths of a candidate it has just evaluated (the paths recorded during
/// the evaluation). Those candidates say so (Evaluation::shortcut); every other candidate,
/// every decision and the best are what they would be without, bit for bit.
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

/// The exact savings of the evaluation path (docs/contributing.md, Exact savings), every one on
/// by default. None changes a decision or best.json; tests and the bench turn them off one by
/// one to show it, and to measure what each saves.
struct ExactSavings {
    bool pooled = true;          ///< a batch's droplets pooled over every thread (simulate_droplet_groups)
    bool stop_decided = true;    ///< the optimizer's stop_at_failure and stop_at_stuck shortcuts
    bool skip_decided = true;    ///< the optimizer's porosity skips
    bool recorded_paths = true;  ///< probe_paths() served from the evaluation's recording
    bool parallel_decode = true; ///< the ramp search decodes a batch's candidates in parallel
    bool resumed = true;         ///< grain-wise moves resume the droplets of the layout moved (moves_of)
};

/// Evaluates candidates for an optimizer under a budget, and keeps the best, the trace and the checkpoint.
class Evaluator {
public:
    using Sink = std::function<void(const EvalRecord&)>;

    /// The offsets: the wall and CPU seconds of an earlier run that this one continues.
    Evaluator(const Objective& objective, Budget budget, double wall_offset = 0.0, double cpu_offset = 0.0);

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
    double elapsed_cpu() const;     ///< the process's CPU seconds since then (with the offset)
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

    /// What the running optimizer's decisions allow an evaluation to leave undone (none by
    /// default: an optimizer that reads more of an evaluation than its feasibility and fitness,
    /// a Python one say, sees every candidate evaluated in full). An optimizer declares them
    /// for itself (Shortcuts below); the savings switched off are not taken.
    void set_shortcuts(const EvaluationShortcuts& s) { shortcuts_ = s; }
    const EvaluationShortcuts& shortcuts() const { return shortcuts_; }
    /// Declares 'shortcuts' for as long as it lives, then restores the ones before (so that a
    /// composite search's phases each declare their own).
    class Shortcuts {
    public:
        Shortcuts(Evaluator& ev, const EvaluationShortcuts& s) : ev_(ev), saved_(ev.shortcuts_) { ev.shortcuts_ = s; }
        ~Shortcuts() { ev_.shortcuts_ = saved_; }
        Shortcuts(const Shortcuts&) = delete;
        Shortcuts& operator=(const Shortcuts&) = delete;

    private:
        Evaluator& ev_;
        EvaluationShortcuts saved_;
    };
    /// The shortcuts of an optimizer that reads nothing of an infeasible candidate but its
    /// feasibility and fitness (best_improvement, an archive of feasible ones), recording paths
    /// every 'path_every' steps (0: none).
    static EvaluationShortcuts fitness_only(int path_every = 0);
    void set_savings(const ExactSavings& s) { savings_ = s; }
    const ExactSavings& savings() const { return savings_; }

    /// objective().probe_paths(x, every), served from the last batch's recording when x was one
    /// of its candidates and its paths were recorded at 'every' (the same bits, no simulation).
    std::vector<std::vector<PathPoint>> probe_paths(const std::vector<double>& x, int every);
    /// The recorded paths of candidate k of the last batch, if recorded at 'every'.
    const std::vector<std::vector<PathPoint>>* recorded_paths(std::size_t k, int every) const;
    /// Grain-wise moves (ExactSavings::resumed): the optimizer's next candidates are small moves
    /// of layout x, a candidate it evaluated before. While moves are declared, every simulated
    /// candidate's droplets are recorded, and the candidates' droplets resume from x's
    /// recorded ones where their grains leave them unchanged (core/droplet_recording.hpp): the
    /// same evaluations bit for bit, fewer steps. x's recording is found among the last
    /// batch's candidates or is the one declared before; without one the next batch runs
    /// afresh (and is recorded). With a farm, its ranks resume from their own recordings of x
    /// (CandidateFarm::evaluate).
    void moves_of(const std::vector<double>& x);
    /// Ends the declaration (and drops the recordings).
    void end_moves();
    /// Declares moves for as long as it lives (of(x) names the layout moved).
    class Moves {
    public:
        explicit Moves(Evaluator& ev) : ev_(ev) {}
        ~Moves() { ev_.end_moves(); }
        void of(const std::vector<double>& x) { ev_.moves_of(x); }
        Moves(const Moves&) = delete;
        Moves& operator=(const Moves&) = delete;

    private:
        Evaluator& ev_;
    };
    long resumed_steps() const { return resumed_steps_; }  ///< steps resumed droplets did not simulate
    long probes() const { return probes_; }                  ///< probe_paths() calls
    long probes_served() const { return probes_served_; }    ///< ... served from a recording
    long probe_steps_saved() const { return probe_steps_saved_; }  ///< steps those probes did not simulate

    /// An evaluator for multi-start run 'stream' (>= 1) with its own share of evaluations,
    /// sharing the objective, clock and cancellation. Its records stay with it until absorb().
    Evaluator child(int stream, long max_evaluations) const;
    /// Appends a finished child's evaluations in its order (deterministic when children are
    /// absorbed in stream order), updating count, best and trace.
    void absorb(Evaluator& child);

private:
    void account(const std::vector<double>& x, const Evaluation& e, std::uint64_t hash, double wall, double cpu,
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
    double cpu0_;  ///< process_cpu_seconds() at t0_
    double cpu_offset_;
    /// elapsed() and elapsed_cpu() as stamped on the last batch's records: the time budgets'
    /// clocks, so that a search stops on time only once a saved record shows the budget spent
    /// (and a resume of it, replaying that record, stops there too).
    double stamped_wall_;
    double stamped_cpu_;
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
    EvaluationShortcuts shortcuts_;
    ExactSavings savings_;
    // The last batch's recorded paths: candidate, its coordinates, its steps and its paths.
    struct Recording {
        std::size_t k = 0;
        std::vector<double> x;
        long steps = 0;
        std::vector<std::vector<PathPoint>> paths;
    };
    std::vector<Recording> recorded_;
    int recorded_every_ = 0;
    // Grain-wise moves (moves_of): the layout moved and its droplets' recording, and the last
    // batch's candidates' recordings.
    struct Droplets {
        std::vector<double> x;
        std::shared_ptr<const MediumRecording> recording;
    };
    bool moves_ = false;
    Droplets parent_;
    std::vector<Droplets> batch_droplets_;
    long resumed_steps_ = 0;
    long probes_ = 0, probes_served_ = 0, probe_steps_saved_ = 0;
};

}  // namespace droptort
