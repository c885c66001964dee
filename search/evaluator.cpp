#include "search/evaluator.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <stdexcept>

namespace droptort {

namespace {
// Every thread's CPU time of this process, in seconds.
double process_cpu_seconds() {
#ifdef CLOCK_PROCESS_CPUTIME_ID
    timespec t{};
    if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t) == 0) return static_cast<double>(t.tv_sec) + 1e-9 * t.tv_nsec;
#endif
    return static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
}
}  // namespace

Evaluator::Evaluator(const Objective& objective, Budget budget, double wall_offset, double cpu_offset)
    : objective_(objective),
      budget_(budget),
      t0_(std::chrono::steady_clock::now()),
      wall_offset_(wall_offset),
      cpu0_(process_cpu_seconds()),
      cpu_offset_(cpu_offset),
      stamped_wall_(wall_offset),
      stamped_cpu_(cpu_offset) {}

double Evaluator::elapsed() const {
    return wall_offset_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

double Evaluator::elapsed_cpu() const { return cpu_offset_ + (process_cpu_seconds() - cpu0_); }

bool Evaluator::over_time() const {
    return (budget_.max_seconds > 0.0 && stamped_wall_ >= budget_.max_seconds) ||
           (budget_.max_cpu_seconds > 0.0 && stamped_cpu_ >= budget_.max_cpu_seconds);
}

bool Evaluator::stopped() const { return !stop_reason().empty(); }

std::string Evaluator::stop_reason() const {
    if (count_ >= budget_.max_evaluations) return "evaluations";
    if (budget_.cancel && budget_.cancel->load()) return "interrupted";
    if (budget_.has_target && best_ && best_->e.value >= budget_.target) return "target";
    // A replay re-serves what an earlier run did within its time, so time is not checked
    // while records remain.
    if (replay_pos_ >= replay_.size() && over_time()) return "time";
    return "";
}

void Evaluator::set_replay(std::vector<EvalRecord> records) {
    replay_.clear();
    child_replay_.clear();
    for (EvalRecord& r : records) (r.stream == stream_ ? replay_ : child_replay_).push_back(std::move(r));
    std::stable_sort(replay_.begin(), replay_.end(),
                     [](const EvalRecord& a, const EvalRecord& b) { return a.local < b.local; });
    replay_pos_ = 0;
}

Evaluator Evaluator::child(int stream, long max_evaluations) const {
    Budget b = budget_;
    b.max_evaluations = max_evaluations;
    Evaluator c(objective_, b, 0.0);
    c.t0_ = t0_;
    c.wall_offset_ = wall_offset_;
    c.cpu0_ = cpu0_;
    c.cpu_offset_ = cpu_offset_;
    c.stamped_wall_ = stamped_wall_;
    c.stamped_cpu_ = stamped_cpu_;
    c.stream_ = stream;
    std::vector<EvalRecord> mine;
    for (const EvalRecord& r : child_replay_)
        if (r.stream == stream) mine.push_back(r);
    c.set_replay(std::move(mine));
    c.checkpoint_ = checkpoint_;
    c.farm_ = farm_;
    c.shortcuts_ = shortcuts_;
    c.savings_ = savings_;
    return c;
}

void Evaluator::spill(const EvalRecord& r) {
    if (!spilled_) spilled_.reset(std::tmpfile());
    if (!spilled_) throw std::runtime_error("cannot create a temporary file for a multi-start run's trace");
    write_record(spilled_.get(), r);
    ++spilled_count_;
}

void Evaluator::absorb(Evaluator& c) {
    std::size_t imp = 0;
    if (c.spilled_) std::rewind(c.spilled_.get());
    for (long n = 0; n < c.spilled_count_; ++n) {
        EvalRecord r;
        if (!read_record(c.spilled_.get(), r)) throw std::runtime_error("cannot read a multi-start run's trace back");
        ++count_;
        failed_ += r.e.failed > 0;
        EvalRecord out = r;
        out.index = count_;
        while (imp < c.improvements_.size() && c.improvements_[imp].index < r.local) ++imp;
        const bool better = r.e.feasible && (!best_ || r.e.value > best_->e.value);
        if (better) {
            // A record that beats the search's best also beat its own run's earlier ones.
            Improvement i = c.improvements_.at(imp);
            i.index = count_;
            best_ = i;
            improvements_.push_back(std::move(i));
        }
        out.best = best_ ? best_->e.value : NAN;
        if (sink_) sink_(out);
    }
    c.spilled_.reset();
    c.spilled_count_ = 0;
    // The run's clocks go on from its children's.
    stamped_wall_ = std::max(stamped_wall_, c.stamped_wall_);
    stamped_cpu_ = std::max(stamped_cpu_, c.stamped_cpu_);
}

void Evaluator::account(const std::vector<double>& x, const Evaluation& e, std::uint64_t hash, double wall,
                        double cpu, bool replayed) {
    ++count_;
    failed_ += e.failed > 0;
    if (Progress* p = budget_.progress) {
        p->evaluations.fetch_add(1);
        if (e.failed > 0) p->failed.fetch_add(1);
        double b = p->best.load();
        while (e.feasible && e.value > b && !p->best.compare_exchange_weak(b, e.value)) {
        }
    }
    if (e.feasible && (!best_ || e.value > best_->e.value)) {
        best_ = Improvement{count_, x, e};
        improvements_.push_back(*best_);
    }
    EvalRecord r;
    r.index = count_;
    r.stream = stream_;
    r.local = count_;
    r.wall = wall;
    r.cpu = cpu;
    r.hash = hash;
    r.best = best_ ? best_->e.value : NAN;
    r.replayed = replayed;
    r.e = e;
    if (checkpoint_ && !replayed) checkpoint_(r);
    if (stream_ > 0) spill(r);  // a child's trace goes through absorb()
    else if (sink_) sink_(r);
}

std::vector<std::optional<Evaluation>> Evaluator::evaluate(const std::vector<std::vector<double>>& batch) {
    std::vector<std::optional<Evaluation>> out(batch.size());
    if (stopped()) return out;
    const std::size_t n = std::min<std::size_t>(batch.size(), static_cast<std::size_t>(remaining()));
    // Candidates the checkpoint already holds are served from it, in order.
    std::vector<std::uint64_t> hashes(n);
    std::vector<const EvalRecord*> served(n, nullptr);
    for (std::size_t i = 0; i < n; ++i) {
        hashes[i] = hash_candidate(batch[i]);
        if (replay_pos_ + i < replay_.size()) {
            const EvalRecord& r = replay_[replay_pos_ + i];
            if (r.hash != hashes[i])
                throw std::runtime_error("resume: evaluation " + std::to_string(count_ + 1 + static_cast<long>(i)) +
                                         " differs from the checkpoint (not the same search or build)");
            served[i] = &r;
        }
    }
    std::vector<Evaluation> fresh(n);
    recorded_.clear();
    recorded_every_ = 0;
    batch_droplets_.clear();
    // The shortcuts the optimizer declared, less the savings switched off (they ride on the
    // pooled path).
    EvaluationShortcuts sc = savings_.pooled ? shortcuts_ : EvaluationShortcuts{};
    // Racing is a decision of the optimizer's, not a saving: it holds whatever the savings, and
    // runs on the pooled path.
    sc.race_starts = shortcuts_.race_starts;
    sc.race_below = shortcuts_.race_below;
    const bool pooled = savings_.pooled || sc.race_starts > 0;
    if (!savings_.stop_decided) sc.stop_at_failure = sc.stop_at_stuck = false;
    if (!savings_.skip_decided) sc.skip_below_band = sc.skip_above_band = false;
    if (!savings_.recorded_paths) sc.path_every = 0;
    // The candidates to simulate (not served), and where each stands in the batch.
    std::vector<const std::vector<double>*> todo;
    std::vector<std::size_t> at;
    for (std::size_t i = 0; i < n; ++i)
        if (!served[i]) {
            todo.push_back(&batch[i]);
            at.push_back(i);
        }
    if (farm_) {
        // The farm's ranks keep their own recordings of the layout moved (a farm cannot see
        // this process's); the candidates' paths come back with their evaluations.
        const std::vector<double>* moved = moves_ && savings_.resumed ? &parent_.x : nullptr;
        std::vector<FarmEvaluation> done =
            todo.empty() ? std::vector<FarmEvaluation>{} : farm_->evaluate(todo, sc, moved);
        if (done.size() != todo.size()) throw std::runtime_error("the candidate farm returned a wrong number of evaluations");
        for (std::size_t j = 0; j < at.size(); ++j) {
            resumed_steps_ += done[j].resumed_steps;
            if (sc.path_every > 0 && !done[j].paths.empty())
                recorded_.push_back({at[j], batch[at[j]], done[j].e.steps, std::move(done[j].paths)});
            fresh[at[j]] = std::move(done[j].e);
        }
        recorded_every_ = sc.path_every;
    } else if (pooled) {
        std::vector<std::vector<std::vector<PathPoint>>> paths;
        BatchRecordings droplets;
        const bool resume = moves_ && savings_.resumed;
        droplets.parent = parent_.recording;
        droplets.record = resume;
        std::vector<Evaluation> done =
            todo.empty() ? std::vector<Evaluation>{}
                         : objective_.evaluate_batch(todo, sc, sc.path_every > 0 ? &paths : nullptr, resume ? &droplets : nullptr);
        if (done.size() != todo.size()) throw std::runtime_error("the objective returned a wrong number of evaluations");
        for (std::size_t j = 0; resume && j < droplets.recorded.size() && j < at.size(); ++j) {
            resumed_steps_ += j < droplets.resumed_steps.size() ? droplets.resumed_steps[j] : 0;
            if (droplets.recorded[j]) batch_droplets_.push_back({batch[at[j]], std::move(droplets.recorded[j])});
        }
        for (std::size_t j = 0; j < at.size(); ++j) {
            if (sc.path_every > 0 && j < paths.size() && !paths[j].empty())
                recorded_.push_back({at[j], batch[at[j]], done[j].steps, std::move(paths[j])});
            fresh[at[j]] = std::move(done[j]);
        }
        recorded_every_ = sc.path_every;
    } else {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1), [&](const tbb::blocked_range<std::size_t>& r) {
            for (std::size_t i = r.begin(); i != r.end(); ++i)
                if (!served[i]) fresh[i] = objective_.evaluate(batch[i]);
        });
    }
    const double wall = elapsed(), cpu = elapsed_cpu();
    stamped_wall_ = wall;
    stamped_cpu_ = cpu;
    for (std::size_t i = 0; i < n; ++i) {
        const Evaluation& e = served[i] ? served[i]->e : fresh[i];
        account(batch[i], e, hashes[i], served[i] ? served[i]->wall : wall, served[i] ? served[i]->cpu : cpu,
                served[i] != nullptr);
        out[i] = e;
    }
    replay_pos_ = std::min(replay_.size(), replay_pos_ + n);
    return out;
}

EvaluationShortcuts Evaluator::fitness_only(int path_every) {
    EvaluationShortcuts s;
    s.stop_at_failure = s.stop_at_stuck = true;
    s.skip_below_band = s.skip_above_band = true;
    s.path_every = path_every;
    return s;
}

void Evaluator::moves_of(const std::vector<double>& x) {
    moves_ = true;
    if (parent_.recording && same_candidate(parent_.x, x)) return;
    parent_ = {x, nullptr};
    for (Droplets& d : batch_droplets_)
        if (same_candidate(d.x, x)) parent_.recording = d.recording;
}

void Evaluator::end_moves() {
    moves_ = false;
    parent_ = {};
    batch_droplets_.clear();
}

const std::vector<std::vector<PathPoint>>* Evaluator::recorded_paths(std::size_t k, int every) const {
    if (every != recorded_every_) return nullptr;
    for (const Recording& r : recorded_)
        if (r.k == k) return &r.paths;
    return nullptr;
}

std::vector<std::vector<PathPoint>> Evaluator::probe_paths(const std::vector<double>& x, int every) {
    ++probes_;
    if (every == recorded_every_) {
        for (const Recording& r : recorded_) {
            if (!same_candidate(r.x, x)) continue;
            ++probes_served_;
            probe_steps_saved_ += r.steps;
            return r.paths;
        }
    }
    return objective_.probe_paths(x, every);
}

std::optional<Evaluation> Evaluator::evaluate_start() {
    if (!start_) start_ = evaluate(space().start);
    return start_;
}

std::optional<Evaluation> Evaluator::evaluate(const std::vector<double>& x) {
    return evaluate(std::vector<std::vector<double>>{x}).front();
}

}  // namespace droptort
