#pragma once
/// \file
/// A search session: the library's one search driver, used alike by `droptort search`, `droptort
/// compare`, the Python module and C++ programs. A config (search/search_config.hpp) and a start
/// medium go in; out comes the outcome: the best layout, its held-out report (the judgement of a
/// layout: fresh starts the search never saw), the middle start's path through it, and the
/// search's counts. Files are not its business: hooks hand every evaluation to whoever keeps a
/// trace or a checkpoint, resume() serves a killed run's checkpoint records instead of simulating
/// them again (each checked against the candidate's hash), and progress() and request_stop() may
/// be called from any thread while run() runs.
/// \code
///   SearchSession s(SearchConfig{}, default_medium());    // the default search
///   SearchOutcome o = s.run();
///   o.level("1e-3")->mean, o.level("inlet")->stuck_fraction ...
/// \endcode
/// The same config and seed give the same outcome bit for bit, whatever the thread count, and a
/// resumed run the outcome of an uninterrupted one.
#include <atomic>
#include <exception>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/droplet_result.hpp"
#include "core/medium.hpp"
#include "objectives/robustness.hpp"
#include "objectives/search_objective.hpp"
#include "search/budget.hpp"
#include "search/candidate_farm.hpp"
#include "search/eval_record.hpp"
#include "search/evaluator.hpp"
#include "search/optimizer.hpp"
#include "search/search_config.hpp"

namespace droptort {

/// Where a session hands its evaluations: the trace and the checkpoint (either may be empty).
struct SearchHooks {
    /// Every evaluation in search order (a multi-start run's when that run ends), called on the
    /// thread that runs the search: the trace.
    std::function<void(const EvalRecord&)> trace;
    /// Every evaluation not served by resume(), as soon as it is made, possibly from several
    /// threads at once: the checkpoint.
    std::function<void(const EvalRecord&)> checkpoint;
};

/// A running search's counters, safe to read from any thread.
struct SearchProgress {
    long evaluations = 0;      ///< so far, served ones included
    long failed = 0;           ///< whose simulation failed (NaN, blow-up)
    long resumed = 0;          ///< records resume() was given
    double best = NAN;         ///< best feasible value so far (NaN before any)
    double seconds = 0.0;      ///< since the search started (a resumed one: since the first run)
    long max_evaluations = 0;  ///< the budget
    double max_seconds = 0.0;  ///< 0: no time limit
    double cpu_seconds = 0.0;  ///< the process's CPU seconds since the search started (likewise)
    double max_cpu_seconds = 0.0;  ///< 0: no CPU-time limit
};

/// What a search found: the best layout, its held-out report and the search's counts.
struct SearchOutcome {
    std::optional<Improvement> best;    ///< the best feasible evaluation (layout in the space's coordinates)
    std::optional<Evaluation> start;    ///< evaluation 1: the start layout
    std::vector<double> best_layout;    ///< the best's grain layout as the optimizer left it (the start's if none)
    Medium best_medium;                 ///< that layout in the medium (x wrapped, y reflected), porosity measured
    DropletResult middle;               ///< the middle start through best_medium, with its path
    std::vector<RobustnessLevel> held_out;  ///< best_medium judged on fresh starts (config.robustness)
    std::vector<Improvement> improvements;  ///< every rise of the best, in order
    long evaluations = 0, failed = 0;
    std::string stop_reason;            ///< evaluations | time | target | interrupted | error
    double wall_seconds = 0.0;          ///< the search itself (judging excluded)
    double cpu_seconds = 0.0;           ///< the process's CPU seconds in the search (likewise)
    double start_porosity = 0.0;
    nlohmann::json archive;             ///< a quality-diversity optimizer's (null otherwise)
    std::exception_ptr error;           ///< what the optimizer threw, if it did (the rest still holds)

    /// A held-out level by name: "1e-3" (an epsilon, as written or as a number), "inlet";
    /// nullptr when the report has none.
    const RobustnessLevel* level(const std::string& name) const;
};

/// One search, run once: a config and a start medium in, a SearchOutcome out.
class SearchSession {
public:
    /// The search of 'config' from 'start' (config.medium is not read: the caller resolves it).
    /// 'optimizer' (optional) replaces the registry's config.optimizer: a plug-in, whose name and
    /// settings the config then records. Throws InputError naming a bad setting.
    SearchSession(SearchConfig config, Medium start, std::unique_ptr<Optimizer> optimizer = nullptr);
    SearchSession(const SearchSession&) = delete;
    SearchSession& operator=(const SearchSession&) = delete;

    /// The resolved config (optimizer settings filled in), as config.json saves it.
    const SearchConfig& config() const { return config_; }
    const Medium& start() const { return start_; }
    /// What optimizers search: the full layout, a subspace or an encoding's parameters.
    const Objective& objective() const { return space_->objective(); }
    const SearchObjective& search_objective() const { return *space_; }
    const Optimizer& optimizer() const { return *optimizer_; }

    void set_hooks(SearchHooks hooks) { hooks_ = std::move(hooks); }
    /// Records of an earlier run of the same search (its checkpoint), served in place of
    /// simulations; the search then continues where that run stopped.
    void resume(std::vector<EvalRecord> records) { resume_ = std::move(records); }
    /// Batches go to 'farm' (MPI ranks, say; not owned) instead of this process's threads.
    void set_farm(CandidateFarm* farm) { farm_ = farm; }
    /// Counts into 'p' instead of its own counters (a display over several sessions at once;
    /// progress() then reads 'p'); not owned.
    void count_into(Progress* p) { shared_progress_ = p; }

    /// Thread-safe: stops after the batch in flight; run() returns the best so far.
    void request_stop() { stop_.store(true); }
    SearchProgress progress() const;

    /// Runs the search (once) and judges its best layout.
    SearchOutcome run();

    /// droptort.best/1 of an outcome of this session (the best's, or the start's if none).
    nlohmann::json best_json(const SearchOutcome& o) const;

private:
    SearchConfig config_;
    Medium start_;
    std::unique_ptr<SearchObjective> space_;
    std::unique_ptr<Optimizer> optimizer_;
    SearchHooks hooks_;
    std::vector<EvalRecord> resume_;
    CandidateFarm* farm_ = nullptr;
    Progress* shared_progress_ = nullptr;
    std::atomic<bool> stop_{false};
    Progress progress_;
    std::atomic<const Evaluator*> running_{nullptr};
    std::atomic<double> seconds_{0.0};  ///< the search's wall time once it ended
    std::atomic<double> cpu_seconds_{0.0};  ///< ... and its CPU time
    std::atomic<long> resumed_{0};
    bool ran_ = false;
};

}  // namespace droptort
